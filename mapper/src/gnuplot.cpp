#include "mapper/gnuplot.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rbpf::mapper {

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("''") : c == '\n' || c == '\r' ? " " : std::string(1, c);
  return out + "'";
}

bool HaveGnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

std::string RunGnuplot(const std::string& script, const std::string& tmp, const std::string& png,
                       bool show_messages) {
  FILE* gp = popen(show_messages ? "gnuplot 2>&1" : "gnuplot 2> /dev/null", "w");
  if (!gp) return "cannot start gnuplot";
  std::fputs(script.c_str(), gp);
  if (pclose(gp) != 0) return "gnuplot failed on " + png;
  if (std::rename(tmp.c_str(), png.c_str()) != 0)
    return "cannot write " + png + ": " + std::strerror(errno);
  return "";
}

}  // namespace rbpf::mapper
