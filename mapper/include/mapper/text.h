#pragma once

#include <cstddef>
#include <istream>
#include <string>

namespace rbpf::mapper {

// A JSON string literal of `s`: quoted and escaped (nlohmann::json's dump), bytes that are not
// UTF-8 replaced by U+FFFD, so any input (a log token, a path) gives valid JSON.
std::string JsonString(const std::string& s);

// `v` with `digits` significant digits, as printf's %.<digits>g writes it (libfmt); "inf",
// "-inf" and "nan" for the numbers that are not finite.
std::string Significant(double v, int digits = 6);
// `v` as a JSON number, `digits` significant digits; null when it is not finite (JSON has no
// infinity or NaN).
std::string JsonNumber(double v, int digits = 6);

// The longest line a reader of outside text accepts (a CARMEN line of 10,000 beams is ~100 KB).
inline constexpr std::size_t kMaxLineBytes = std::size_t{4} << 20;

// The largest text file (YAML, map header) read whole.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{64} << 20;

// std::getline with a bound: reads the next line into `line` (without its '\n'). Returns false
// at end of input. Throws InputError "<what>:<line_no>: line longer than N bytes" when a line
// exceeds `max_bytes`, after reading at most max_bytes + 1 bytes of it.
bool ReadBoundedLine(std::istream& in, std::string* line, const std::string& what,
                     std::size_t line_no, std::size_t max_bytes = kMaxLineBytes);

// The whole file as text; InputError naming it when it cannot be read, is a folder, or is larger
// than `max_bytes` (checked before reading).
std::string ReadTextFile(const std::string& path, const std::string& what,
                         std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace rbpf::mapper
