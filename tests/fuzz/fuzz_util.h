#pragma once
// Helpers of the fuzz targets: every input is a file some reader of outside data is given.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace rbpf::fuzz {

// A folder of this process for the files an input becomes (made once, reused by every input).
inline const std::string& WorkDir() {
  static const std::string dir = [] {
    std::string t = "/tmp/rbpf-fuzz-" + std::to_string(getpid()) + "-XXXXXX";
    if (mkdtemp(t.data()) == nullptr) std::abort();
    return t;
  }();
  return dir;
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
