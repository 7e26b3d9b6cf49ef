#pragma once
// Running gnuplot (Debian's gnuplot-nox) for the tools' plots: the explorer's final.png and
// entropy.png, the study report's curves.

#include <string>

namespace rbpf::mapper {

// `text` as a gnuplot string literal: single-quoted, a quote doubled (gnuplot's own escape), so
// that any file name or title can be handed to a script (line breaks become spaces).
std::string GnuplotString(const std::string& text);

// Whether gnuplot is on the PATH.
bool HaveGnuplot();

// Pipes `script` into gnuplot; the script writes `tmp`, which is then renamed to `png`, so that
// `png` is whole or absent. gnuplot's own messages go to this process's stdout when
// `show_messages`, else nowhere. Returns "" on success, else why it failed.
std::string RunGnuplot(const std::string& script, const std::string& tmp, const std::string& png,
                       bool show_messages);

}  // namespace rbpf::mapper
