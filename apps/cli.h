#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace rbpf::apps {

// The project's version, "0.1.0+g<commit>" (the commit the build was configured at).
const char* Version();

// A tool's command line (CLI11): its name, what it does, and a footer (settings, exit codes).
// A repeated option takes its last value.
std::unique_ptr<CLI::App> NewApp(const std::string& name, const std::string& description,
                                 const std::string& footer = "");

// A tool's command line, parsed by CLI11: --help prints the usage with every option's default
// and --version the version (both: returns false, the tool exits 0); a usage error (an unknown
// option, a missing value or required option) is an InputError "usage: ... (see --help)", exit
// code 2. Otherwise returns true.
bool ParseCommandLine(CLI::App& app, int argc, char** argv);

// A progress bar on stderr when it is a terminal (at most ~10 redraws/s), else one plain line
// every 10 s, so that a log shows progress. Both give the wall time so far and the time left:
// `remaining` names it ("ETA"; "at most" where the fraction is of a budget the run may not use
// up, such as an exploration's distance and time).
class Progress {
 public:
  explicit Progress(std::string label, std::string remaining = "ETA");
  // eta_s < 0: estimated from the elapsed time and the fraction done.
  void Update(double fraction, const std::string& detail, double eta_s = -1.0);
  // Prints one line on stdout above the bar (the bar is redrawn by the next Update).
  void Line(const std::string& text);
  void Finish();

 private:
  std::string label_, remaining_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

// A bounded FIFO between one producer and one consumer thread. Push blocks while full; Pop
// blocks while empty and returns nullopt once the queue is closed and drained.
template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : capacity_(capacity) {}
  void Push(T item) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return items_.size() < capacity_; });
    items_.push_back(std::move(item));
    not_empty_.notify_one();
  }
  void Close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
  }
  std::optional<T> Pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return !items_.empty() || closed_; });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return item;
  }

 private:
  const size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<T> items_;
  bool closed_ = false;
};

// Runs a tool's main body: bad input (mapper::InputError) is one line "NAME: message" on stderr
// and exit code 2; any other exception "NAME: internal error: ..." and exit code 1.
int RunMain(const char* name, int (*run)(int, char**), int argc, char** argv);

// Peak resident set size of this process in MB.
double PeakRssMb();
// CPU time (user + system, all threads) of this process so far, in seconds.
double CpuSeconds();

// The value of --seed: an integer in [0, 2^63 - 1]; InputError "--seed TEXT: ..." otherwise
// (never wrapped or saturated).
std::uint64_t ParseSeed(const std::string& text);

// Creates the directory (and parents); throws InputError naming it on failure.
void MakeDirs(const std::string& dir);

}  // namespace rbpf::apps
