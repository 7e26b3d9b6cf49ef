// The JSON the tools write (summary.json, decisions.jsonl, run.json, stats.json, ...) and read
// back: nlohmann::ordered_json values (members in insertion order), written in the project's
// layout with its number format.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace rbpf::mapper {

using Json = nlohmann::ordered_json;

struct JsonFormat {
  // < 0: all on one line, items separated by ", " and keys by ": ". >= 0: the members of the top
  // object one a line, indented by this many spaces (nested values stay on their line).
  int indent = -1;
  // Floating-point numbers with this many significant digits as printf's %g writes them, or
  // with this many decimals (%f) if `fixed`. Integers as integers; not finite: null.
  int digits = 6;
  bool fixed = false;
};

// `value` as text, without a trailing newline. Strings are escaped as nlohmann writes them,
// bytes that are not UTF-8 replaced by U+FFFD.
std::string WriteJson(const Json& value, const JsonFormat& format = {});

// Parses a JSON text read from `what` (a file name, for the message). Throws InputError
// "<what>:<line>: malformed JSON: ..." on bad input, and "<what>: not a JSON object" when
// `want_object` and it is something else.
Json ParseJson(const std::string& text, const std::string& what, bool want_object = true);
// ReadTextFile, then ParseJson.
Json ReadJsonFile(const std::string& path, bool want_object = true);

// A scalar as the text of a table cell: a string as it is, an integer in decimal, a floating
// number in the fewest significant digits from 6 up that give it back exactly (so a value
// written with 6 digits reads back as it was written), null as "", true/false.
std::string ScalarText(const Json& value);

}  // namespace rbpf::mapper
