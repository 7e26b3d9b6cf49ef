#pragma once
// CSV text (RFC 4180: quoted fields, doubled quotes, LF or CRLF line ends) as rows of cells, for
// the tests that read the reports' tables.

#include <string>
#include <vector>

namespace rbpf::testing {

inline std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(cur);
      cur.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      rows.back().push_back(cur);
      cur.clear();
      rows.emplace_back();
    } else {
      cur += c;
    }
  }
  if (!cur.empty() || !rows.back().empty()) rows.back().push_back(cur);
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

}  // namespace rbpf::testing
