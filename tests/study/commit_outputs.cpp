// commit-outputs DIR FILE...: commits files already in DIR as one OutputDir transaction (moves
// them through the staging folder and writes the manifest), as the tools do. The stand-in
// explorer of the runner tests calls it, so that its runs pass the runner's manifest check.
#include <cstdio>
#include <exception>
#include <string>

#include "mapper/output_dir.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: commit-outputs DIR FILE...\n");
    return 2;
  }
  try {
    rbpf::mapper::OutputDir out(argv[1]);
    for (int i = 2; i < argc; ++i) {
      const std::string from = std::string(argv[1]) + "/" + argv[i];
      if (std::rename(from.c_str(), out.Path(argv[i]).c_str()) != 0) {
        std::perror(from.c_str());
        return 1;
      }
    }
    out.Commit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "commit-outputs: %s\n", e.what());
    return 1;
  }
  return 0;
}
