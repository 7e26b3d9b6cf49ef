#pragma once
// Helpers of the fuzz targets: every input is a file some reader of outside data is given.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace rbpf::fuzz {

// A folder of this process for the files an input becomes (made once, reused by every input,
// removed when the fuzzer exits normally; after a crash it stays, beside the crash's input).
inline const std::string& WorkDir() {
  struct Dir {
    std::string path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      path = std::string(tmp && *tmp ? tmp : "/tmp") + "/rbpf-fuzz-" + std::to_string(getpid()) +
             "-XXXXXX";
      if (mkdtemp(path.data()) == nullptr) std::abort();
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// Writes bytes to WorkDir()/name and returns the path.
inline std::string WriteInput(const std::string& name, const std::string& bytes) {
  const std::string path = WorkDir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The part of `text` before the first `sep`, and the rest after it ("" if there is none).
inline std::pair<std::string, std::string> Split(const std::string& text, const std::string& sep) {
  const auto at = text.find(sep);
  if (at == std::string::npos) return {text, ""};
  return {text.substr(0, at), text.substr(at + sep.size())};
}

}  // namespace rbpf::fuzz
