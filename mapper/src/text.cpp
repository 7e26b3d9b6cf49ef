// JSON pieces and bounded readers of outside text.
#include "mapper/text.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mapper/error.h"

namespace rbpf::mapper {

std::string JsonString(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string Significant(double v, int digits) { return fmt::format("{:.{}g}", v, digits); }

std::string JsonNumber(double v, int digits) {
  return std::isfinite(v) ? Significant(v, digits) : "null";
}

bool ReadBoundedLine(std::istream& in, std::string* line, const std::string& what,
                     std::size_t line_no, std::size_t max_bytes) {
  line->clear();
  std::streambuf* buf = in.rdbuf();
  bool any = false;
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      if (!any) in.setstate(std::ios::eofbit);
      return any;
    }
    any = true;
    if (c == '\n') return true;
    if (line->size() >= max_bytes)
      throw InputError(what + ":" + std::to_string(line_no) + ": line longer than " +
                       std::to_string(max_bytes) + " bytes");
    line->push_back(static_cast<char>(c));
  }
}

std::string ReadTextFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a folder, not a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what);
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw InputError(path + ": " + what + " of " + std::to_string(size) + " bytes, more than " +
                     std::to_string(max_bytes));
  std::string text;
  char chunk[65536];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)  // a pipe or a device has no size to check first
      throw InputError(path + ": " + what + " longer than " + std::to_string(max_bytes) + " bytes");
  }
  return text;
}

}  // namespace rbpf::mapper
