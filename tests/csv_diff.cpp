// csv-diff A B [--ignore COL,COL...]: exit 0 when two CSV files (RFC 4180: quoted fields,
// doubled quotes) have the same columns in the same order and the same rows, cell for cell,
// leaving out the ignored columns; 1 otherwise, naming the first row and column that differ; 2
// when a file cannot be read. The study tests compare a cluster's merged runs.csv with a local
// run's with it, leaving out the timing and machine columns.
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "csv.h"

namespace {

using Row = std::vector<std::string>;

bool ReadCsv(const std::string& path, std::vector<Row>* rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  *rows = rbpf::testing::ParseCsv(ss.str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::set<std::string> ignore;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ignore" && i + 1 < argc) {
      std::stringstream cols(argv[++i]);
      std::string c;
      while (std::getline(cols, c, ',')) ignore.insert(c);
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) {
    std::fprintf(stderr, "usage: csv-diff A B [--ignore COL,COL...]\n");
    return 2;
  }
  std::vector<Row> t[2];
  for (int f = 0; f < 2; ++f)
    if (!ReadCsv(files[f], &t[f]) || t[f].empty()) {
      std::fprintf(stderr, "csv-diff: %s: cannot read, or empty\n", files[f].c_str());
      return 2;
    }
  // The kept columns of each file, by header.
  std::vector<size_t> keep[2];
  std::vector<std::string> names[2];
  for (int f = 0; f < 2; ++f)
    for (size_t c = 0; c < t[f][0].size(); ++c)
      if (!ignore.count(t[f][0][c])) {
        keep[f].push_back(c);
        names[f].push_back(t[f][0][c]);
      }
  if (names[0] != names[1]) {
    std::string a, b;
    for (const auto& n : names[0]) a += n + ",";
    for (const auto& n : names[1]) b += n + ",";
    std::fprintf(stderr, "csv-diff: the columns differ:\n  %s\n  %s\n", a.c_str(), b.c_str());
    return 1;
  }
  if (t[0].size() != t[1].size()) {
    std::fprintf(stderr, "csv-diff: %zu rows in %s, %zu in %s\n", t[0].size() - 1, files[0].c_str(),
                 t[1].size() - 1, files[1].c_str());
    return 1;
  }
  for (size_t r = 1; r < t[0].size(); ++r)
    for (size_t i = 0; i < keep[0].size(); ++i) {
      const auto cell = [&](int f) {
        return keep[f][i] < t[f][r].size() ? t[f][r][keep[f][i]] : std::string("<missing>");
      };
      if (cell(0) != cell(1)) {
        std::fprintf(stderr, "csv-diff: row %zu (%s), column %s: '%s' in %s, '%s' in %s\n", r,
                     t[0][r].empty() ? "" : t[0][r][0].c_str(), names[0][i].c_str(),
                     cell(0).c_str(), files[0].c_str(), cell(1).c_str(), files[1].c_str());
        return 1;
      }
    }
  std::printf("csv-diff: %zu rows, %zu columns equal (%zu ignored)\n", t[0].size() - 1,
              names[0].size(), t[0][0].size() - names[0].size());
  return 0;
}
