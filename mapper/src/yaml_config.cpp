#include "mapper/yaml_config.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "mapper/error.h"
#include "mapper/settings.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

enum class Kind { kBool, kInt, kDouble, kString };

bool ParseLong(const std::string& s, long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool IsBool(const std::string& s) { return s == "true" || s == "false"; }

Kind KindOf(const std::string& default_scalar) {
  long l;
  double d;
  if (IsBool(default_scalar)) return Kind::kBool;
  if (ParseLong(default_scalar, &l)) return Kind::kInt;
  if (ParseDouble(default_scalar, &d)) return Kind::kDouble;
  return Kind::kString;
}

const char* KindName(Kind k) {
  switch (k) {
    case Kind::kBool:
      return "true or false";
    case Kind::kInt:
      return "an integer";
    case Kind::kDouble:
      return "a finite number";
    case Kind::kString:
      return "a string";
  }
  return "?";
}

bool Matches(Kind k, const std::string& v) {
  long l;
  double d;
  switch (k) {
    case Kind::kBool:
      return IsBool(v);
    case Kind::kInt:
      return ParseLong(v, &l);
    case Kind::kDouble:
      return ParseDouble(v, &d);
    case Kind::kString:
      return true;
  }
  return false;
}

std::string LineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? ":" + std::to_string(m.line + 1) : std::string();
}

}  // namespace

StrictConfig::StrictConfig(const std::string& defaults_yaml, const std::string& defaults_name) {
  try {
    defaults_ = YAML::Load(defaults_yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(defaults_name + ": " + e.what());
  }
  merged_ = YAML::Clone(defaults_);
}

void StrictConfig::MergeFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a YAML file");
  MergeText(ReadTextFile(path, what), path);
}

void StrictConfig::MergeText(const std::string& yaml, const std::string& source) {
  YAML::Node user;
  try {
    user = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!user || user.IsNull()) return;  // an empty file overrides nothing
  if (!user.IsMap()) throw InputError(source + LineOf(user) + ": top level must be a mapping");
  MergeNode(user, merged_, "", source);
}

void StrictConfig::MergeNode(const YAML::Node& user, YAML::Node target, const std::string& prefix,
                             const std::string& source) {
  std::vector<std::string> seen;
  for (const auto& kv : user) {
    if (!kv.first.IsScalar())
      throw InputError(source + LineOf(kv.first) + ": a key must be a name");
    const std::string key = kv.first.Scalar();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (key.empty() || key.find('.') != std::string::npos)
      throw InputError(source + LineOf(kv.first) + ": invalid key '" + path + "'");
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw InputError(source + LineOf(kv.first) + ": key '" + path + "' is given twice");
    seen.push_back(key);
    const YAML::Node def = Lookup(path);
    if (!def)
      throw InputError(source + LineOf(kv.first) + ": unknown key '" + path + "'" +
                       Suggestion(path, ""));
    if (def.IsMap()) {
      if (!kv.second.IsMap())
        throw InputError(source + LineOf(kv.second) + ": key '" + path + "' must be a mapping");
      MergeNode(kv.second, target[key], path, source);
      continue;
    }
    if (def.IsSequence()) {  // a list replaces the default list; its caller checks the items
      if (!kv.second.IsSequence())
        throw InputError(source + LineOf(kv.second) + ": key '" + path + "' must be a list");
      target[key] = kv.second;
      origin_.push_back({path, source + LineOf(kv.second), path});
      continue;
    }
    if (!kv.second.IsScalar())
      throw InputError(source + LineOf(kv.second) + ": key '" + path + "' must be a scalar");
    const Kind kind = KindOf(def.Scalar());
    if (!Matches(kind, kv.second.Scalar()))
      throw InputError(source + LineOf(kv.second) + ": key '" + path + "' must be " +
                       KindName(kind) + ", got '" + kv.second.Scalar() + "'");
    target[key] = kv.second.Scalar();
    origin_.push_back({path, source + LineOf(kv.second), path});
  }
}

void StrictConfig::Set(const std::string& assignment) {
  const std::string set = "--set " + set_prefix_ + assignment;  // as the user wrote it
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(set + ": expected KEY=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string shown = set_prefix_ + path;
  const std::string value = assignment.substr(eq + 1);
  const YAML::Node def = Lookup(path);
  if (!def) throw InputError(set + ": unknown key '" + shown + "'" + Suggestion(path, set_prefix_));
  std::vector<std::string> parts;
  {
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '.')) parts.push_back(part);
  }
  YAML::Node node = merged_;
  for (size_t i = 0; i + 1 < parts.size(); ++i) node.reset(node[parts[i]]);
  if (def.IsSequence()) {  // --set landmarks=[{x: 1, y: 2, radius: 0.1}]
    YAML::Node list;
    try {
      list = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw InputError(set + ": malformed YAML list: " + e.msg);
    }
    if (!list.IsSequence()) throw InputError(set + ": key '" + shown + "' must be a list");
    node[parts.back()] = list;
    origin_.push_back({path, set, shown});
    return;
  }
  if (!def.IsScalar()) throw InputError(set + ": key '" + shown + "' is a mapping, not a value");
  const Kind kind = KindOf(def.Scalar());
  if (!Matches(kind, value))
    throw InputError(set + ": key '" + shown + "' must be " + KindName(kind) + ", got '" + value +
                     "'");
  node[parts.back()] = value;
  origin_.push_back({path, set, shown});
}

YAML::Node StrictConfig::Lookup(const std::string& path) const {
  YAML::Node node = YAML::Clone(defaults_);
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (!node.IsMap() || part.empty()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node child = node[part];
    if (!child.IsDefined() || child.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(child);
  }
  return node;
}

std::string StrictConfig::Yaml() const {
  YAML::Emitter out;
  out << merged_;
  return std::string(out.c_str()) + "\n";
}

std::string StrictConfig::Where(const std::string& path) const {
  for (auto it = origin_.rbegin(); it != origin_.rend(); ++it)
    if (it->path == path) return it->where + ": key '" + it->shown_key + "'";
  return "defaults: key '" + path + "'";
}

namespace {

// Levenshtein distance (insertions, deletions, substitutions), case-insensitive.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

void LeafPaths(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  for (const auto& kv : node) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap())
      LeafPaths(kv.second, path, out);
    else
      out->push_back(path);
  }
}

}  // namespace

std::string StrictConfig::Suggestion(const std::string& path,
                                     const std::string& shown_prefix) const {
  std::vector<std::string> known;
  if (defaults_.IsMap()) LeafPaths(defaults_, "", &known);
  std::string best;
  size_t best_d = std::max<size_t>(2, path.size() / 4) + 1;  // farther is no suggestion
  for (const auto& k : known) {
    const size_t d = EditDistance(path, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best.empty() ? "" : " (did you mean '" + shown_prefix + best + "'?)";
}

namespace {
// Read-only descent (no clone, so list items keep their source marks for messages).
YAML::Node Descend(const YAML::Node& root, const std::string& path) {
  YAML::Node node = root;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    const YAML::Node& current = node;
    node.reset(current[part]);
  }
  return node;
}
}  // namespace

double StrictConfig::GetDouble(const std::string& path) const {
  double v = 0;
  if (!ParseDouble(Descend(merged_, path).Scalar(), &v))
    throw InputError(Where(path) + " must be a finite number");
  return v;
}
int StrictConfig::GetInt(const std::string& path) const {
  return GetInt(path, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
}

namespace {
std::string Text(double v) { return Significant(v, 10); }
}  // namespace

int StrictConfig::GetInt(const std::string& path, long lo, long hi) const {
  long v = 0;
  const std::string text = Descend(merged_, path).Scalar();
  if (!ParseLong(text, &v)) {
    if (Matches(Kind::kInt, text) || !text.empty())  // out of long's range, or not an integer
      throw InputError(Where(path) + " must be an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got '" + text + "'");
  }
  lo = std::max<long>(lo, std::numeric_limits<int>::min());
  hi = std::min<long>(hi, std::numeric_limits<int>::max());
  if (v < lo || v > hi)
    throw InputError(Where(path) + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + text);
  return static_cast<int>(v);
}

double StrictConfig::GetDouble(const std::string& path, double lo, double hi) const {
  const double v = GetDouble(path);
  if (!(v >= lo && v <= hi))
    throw InputError(Where(path) + " must be in [" + Text(lo) + ", " + Text(hi) + "], got " +
                     Descend(merged_, path).Scalar());
  return v;
}

std::uint64_t StrictConfig::GetSeed(const std::string& path) const {
  const std::string text = Descend(merged_, path).Scalar();
  long v = 0;
  if (!ParseLong(text, &v) || v < 0)
    throw InputError(Where(path) + " must be an integer in [0, 9223372036854775807], got '" + text +
                     "'");
  return static_cast<std::uint64_t>(v);
}
bool StrictConfig::GetBool(const std::string& path) const {
  return Descend(merged_, path).Scalar() == "true";
}
std::string StrictConfig::GetString(const std::string& path) const {
  return Descend(merged_, path).Scalar();
}
YAML::Node StrictConfig::GetNode(const std::string& path) const { return Descend(merged_, path); }

}  // namespace rbpf::mapper

namespace rbpf::mapper {
namespace {

void CollectLeafKeys(const YAML::Node& node, const std::string& prefix,
                     std::vector<std::string>* keys) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsMap())
      CollectLeafKeys(kv.second, key + ".", keys);
    else
      keys->push_back(key);
  }
}

}  // namespace

std::vector<std::string> YamlLeafKeys(const YAML::Node& node) {
  std::vector<std::string> keys;
  if (node.IsMap()) CollectLeafKeys(node, "", &keys);
  return keys;
}

}  // namespace rbpf::mapper
