#include "cli.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "mapper/error.h"

namespace rbpf::apps {

using mapper::InputError;

const char* Version() { return RBPF_VERSION; }

namespace {

// Breaks each line of `text` longer than `width` characters at spaces (shorter lines, such as
// the aligned rows of a list, stay as they are).
std::string Wrap(const std::string& text, size_t width = 96) {
  std::string out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    while (line.size() > width) {
      size_t cut = line.rfind(' ', width);
      if (cut == std::string::npos || cut == 0) break;
      out += line.substr(0, cut) + "\n";
      line = line.substr(cut + 1);
    }
    out += line;
    if (end < text.size()) out += "\n";
    start = end + 1;
  }
  return out;
}

}  // namespace

std::unique_ptr<CLI::App> NewApp(const std::string& name, const std::string& description,
                                 const std::string& footer) {
  auto app = std::make_unique<CLI::App>(description, name);
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  if (!footer.empty()) app->footer(footer);
  return app;
}

bool ParseCommandLine(CLI::App& app, int argc, char** argv) {
  app.set_version_flag("--version", std::string(app.get_name()) + " " + Version());
  app.description(Wrap(app.get_description()));
  app.footer(Wrap(app.get_footer()));
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->description(Wrap(sub->get_description()));
  app.get_formatter()->column_width(28);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return false;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return false;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return false;
  } catch (const CLI::ParseError& e) {
    throw InputError("usage: " + std::string(e.what()) + " (see --help)");
  }
  return true;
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
