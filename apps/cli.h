#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace rbpf::apps {

// Minimal flag parser for the thin mains: --name value, --name=value, repeated flags, switches.
// Unknown flags and missing values are usage errors (exit code 2).
class Args {
 public:
  Args(int argc, char** argv, const std::vector<std::string>& value_flags,
       const std::vector<std::string>& switch_flags);
  bool Has(const std::string& flag) const;
  std::string Get(const std::string& flag, const std::string& fallback = "") const;
  std::vector<std::string> GetAll(const std::string& flag) const;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

// A progress bar on stderr, drawn only when stderr is a terminal; at most ~10 redraws/s.
class Progress {
 public:
  explicit Progress(std::string label);
  void Update(double fraction, const std::string& detail);
  void Finish();

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

// Peak resident set size of this process in MB.
double PeakRssMb();
// CPU time (user + system, all threads) of this process so far, in seconds.
double CpuSeconds();

// Creates the directory (and parents); throws InputError naming it on failure.
void MakeDirs(const std::string& dir);

}  // namespace rbpf::apps
