#include "cli.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "mapper/error.h"

namespace rbpf::apps {

using mapper::InputError;

Args::Args(int argc, char** argv, const std::vector<std::string>& value_flags,
           const std::vector<std::string>& switch_flags, bool positionals, int first) {
  auto is = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (positionals && (a.empty() || a[0] != '-')) {
      positional_.push_back(a);
      continue;
    }
    std::string value;
    bool has_value = false;
    const auto eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
    if (is(switch_flags, a)) {
      if (has_value) throw InputError("usage: " + a + " takes no value");
      values_.emplace_back(a, "");
    } else if (is(value_flags, a)) {
      if (!has_value) {
        if (i + 1 >= argc) throw InputError("usage: " + a + " needs a value");
        value = argv[++i];
      }
      values_.emplace_back(a, value);
    } else {
      throw InputError("usage: unknown argument '" + a + "' (see --help)");
    }
  }
}

bool Args::Has(const std::string& flag) const {
  return std::any_of(values_.begin(), values_.end(),
                     [&](const auto& p) { return p.first == flag; });
}

std::string Args::Get(const std::string& flag, const std::string& fallback) const {
  for (auto it = values_.rbegin(); it != values_.rend(); ++it)
    if (it->first == flag) return it->second;
  return fallback;
}

std::vector<std::string> Args::GetAll(const std::string& flag) const {
  std::vector<std::string> out;
  for (const auto& p : values_)
    if (p.first == flag) out.push_back(p.second);
  return out;
}

Progress::Progress(std::string label, std::string remaining)
    : label_(std::move(label)),
      remaining_(std::move(remaining)),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::Update(double fraction, const std::string& detail, double eta_s) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < (tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(10000)))
    return;
  last_ = now;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = eta_s >= 0.0      ? eta_s
                     : fraction > 1e-3 ? elapsed * (1.0 - fraction) / fraction
                                       : 0.0;
  if (!tty_) {  // a log: one plain line every 10 s
    std::fprintf(stderr, "%s: %3.0f%%  %s  wall %.0f s, %s %.0f s\n", label_.c_str(),
                 100.0 * fraction, detail.c_str(), elapsed, remaining_.c_str(), eta);
    std::fflush(stderr);
    return;
  }
  const int width = 30, filled = static_cast<int>(fraction * width);
  std::fprintf(stderr, "\r%s [%s%s] %3.0f%%  %s  wall %.0f s, %s %.0f s   ", label_.c_str(),
               std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), 100.0 * fraction,
               detail.c_str(), elapsed, remaining_.c_str(), eta);
  std::fflush(stderr);
}

void Progress::Line(const std::string& text) {
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  std::printf("%s\n", text.c_str());
  std::fflush(stdout);
  last_ = start_;  // redraw at the next Update
}

void Progress::Finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::uint64_t ParseSeed(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < 0 || text[0] == '+' || text[0] == ' ')
    throw InputError("--seed " + text + ": must be an integer in [0, 9223372036854775807]");
  return static_cast<std::uint64_t>(v);
}

void MakeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir + ": cannot create output directory" + (ec ? ": " + ec.message() : ""));
}

int RunMain(const char* name, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const mapper::InputError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace rbpf::apps
