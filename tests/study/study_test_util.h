#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace rbpf::study::testing {

// The folders TempDir made in this process, removed when it exits (set RBPF_KEEP_TEST_DIRS to
// keep them for a look after a failure).
class TempDirs {
 public:
  ~TempDirs() {
    if (std::getenv("RBPF_KEEP_TEST_DIRS")) return;
    std::error_code ignored;
    for (const auto& d : dirs_) std::filesystem::remove_all(d, ignored);
  }
  void Add(const std::filesystem::path& d) { dirs_.push_back(d); }

 private:
  std::vector<std::filesystem::path> dirs_;
};

// A fresh temporary folder per test, removed at the process's exit.
inline std::filesystem::path TempDir(const std::string& name) {
  static TempDirs made;
  const auto d = std::filesystem::temp_directory_path() /
                 ("rbpf_study_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  made.Add(d);
  return d;
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A study file in `dir` whose world names resolve to the project's worlds/.
inline std::string StudyFile(const std::filesystem::path& dir, const std::string& body) {
  const auto p = dir / "study.yaml";
  WriteText(p, "worldsDir: " + std::string(RBPF_SOURCE_DIR) + "/worlds\n" + body);
  return p.string();
}

}  // namespace rbpf::study::testing
