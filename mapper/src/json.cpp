#include "mapper/json.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "mapper/error.h"
#include "mapper/text.h"

namespace rbpf::mapper {

namespace {

std::string Number(double v, const JsonFormat& f) {
  if (!f.fixed) return JsonNumber(v, f.digits);
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, f.digits) : "null";
}

void Write(const Json& v, const JsonFormat& f, int depth, std::string* out) {
  switch (v.type()) {
    case Json::value_t::null:
    case Json::value_t::discarded:
      *out += "null";
      return;
    case Json::value_t::boolean:
      *out += v.get<bool>() ? "true" : "false";
      return;
    case Json::value_t::number_integer:
      *out += std::to_string(v.get<std::int64_t>());
      return;
    case Json::value_t::number_unsigned:
      *out += std::to_string(v.get<std::uint64_t>());
      return;
    case Json::value_t::number_float:
      *out += Number(v.get<double>(), f);
      return;
    case Json::value_t::string:
      *out += JsonString(v.get_ref<const std::string&>());
      return;
    case Json::value_t::binary:
      *out += "null";
      return;
    case Json::value_t::array: {
      *out += '[';
      bool first = true;
      for (const Json& e : v) {
        if (!first) *out += ", ";
        first = false;
        Write(e, f, depth + 1, out);
      }
      *out += ']';
      return;
    }
    case Json::value_t::object: {
      const bool lines = f.indent >= 0 && depth == 0 && !v.empty();
      const std::string pad(lines ? static_cast<size_t>(f.indent) : 0, ' ');
      *out += lines ? "{\n" : "{";
      bool first = true;
      for (const auto& [key, e] : v.items()) {
        if (!first) *out += lines ? ",\n" : ", ";
        first = false;
        *out += pad + JsonString(key) + ": ";
        Write(e, f, depth + 1, out);
      }
      *out += lines ? "\n}" : "}";
      return;
    }
  }
}

}  // namespace

std::string WriteJson(const Json& value, const JsonFormat& format) {
  std::string out;
  Write(value, format, 0, &out);
  return out;
}

Json ParseJson(const std::string& text, const std::string& what, bool want_object) {
  Json v;
  try {
    v = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // The line of the byte where parsing stopped.
    const size_t at = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const size_t line =
        1 + static_cast<size_t>(
                std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    std::string msg = e.what();
    // nlohmann's message: "[json.exception.parse_error.101] parse error at line 1, column 2: ..."
    const size_t colon = msg.find(": ");
    if (colon != std::string::npos) msg = msg.substr(colon + 2);
    throw InputError(what + ":" + std::to_string(line) + ": malformed JSON: " + msg);
  }
  if (want_object && !v.is_object()) throw InputError(what + ": not a JSON object");
  return v;
}

Json ReadJsonFile(const std::string& path, bool want_object) {
  return ParseJson(ReadTextFile(path, "JSON file"), path, want_object);
}

std::string ScalarText(const Json& v) {
  switch (v.type()) {
    case Json::value_t::string:
      return v.get<std::string>();
    case Json::value_t::number_integer:
      return std::to_string(v.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return std::to_string(v.get<std::uint64_t>());
    case Json::value_t::number_float: {
      const double x = v.get<double>();
      for (int digits = 6; digits < 17; ++digits) {
        const std::string s = Significant(x, digits);
        if (std::strtod(s.c_str(), nullptr) == x) return s;
      }
      return Significant(x, 17);
    }
    case Json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    default:
      return "";
  }
}

}  // namespace rbpf::mapper
