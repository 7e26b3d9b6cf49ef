#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace rbpf::study::testing {

// A fresh temporary folder per test.
inline std::filesystem::path TempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("rbpf_study_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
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
