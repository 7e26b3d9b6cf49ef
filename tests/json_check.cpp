// json-check FILE...: exit 0 when every file is valid JSON (a JSON Lines file: every line), 1
// otherwise, naming the first bad file and line. The reliability tests check every JSON output
// the tools write with it.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string path = argv[i];
    std::ifstream in(path);
    if (!in) {
      std::fprintf(stderr, "json-check: %s: cannot open\n", path.c_str());
      return 1;
    }
    const bool lines = path.size() > 6 && path.compare(path.size() - 6, 6, ".jsonl") == 0;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t start = 0, no = 1;
    while (start < text.size()) {
      const size_t end = lines ? text.find('\n', start) : std::string::npos;
      const std::string doc = text.substr(start, end == std::string::npos ? end : end - start);
      if (!nlohmann::json::accept(doc)) {
        std::fprintf(stderr, "json-check: %s%s: not valid JSON\n", path.c_str(),
                     lines ? (":" + std::to_string(no)).c_str() : "");
        return 1;
      }
      if (end == std::string::npos) break;
      start = end + 1;
      ++no;
    }
  }
  return 0;
}
