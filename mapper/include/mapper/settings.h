// A settings struct declared once: every key of its YAML defaults with its type (from the
// struct's member), its range and where it lives in the struct. Loading, range checks of a
// struct a program filled itself (as Ceres' Solver::Options::IsValid), and the test that the
// struct's own defaults are the YAML file's all come from the one table (OMPL's declareParam
// with a range is the model). The key, its default and its line of documentation are the YAML
// file's.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mapper/error.h"
#include "mapper/text.h"
#include "mapper/yaml_config.h"

namespace rbpf::mapper {

template <class Options>
class SettingsTable {
 public:
  // How a range's lower end counts: [lo, hi] or (lo, hi] (a setting that must be > 0).
  enum class Low { kClosed, kOpen };

  // A number in [lo, hi] (or (lo, hi]) at `get(options)` (a generic lambda returning a
  // reference to the member: a floating-point or integer type). `convert` (increasing) takes the
  // YAML unit to the struct's (degrees in the file, radians in the struct); the range is in the
  // file's unit.
  template <class Get>
  SettingsTable& Number(std::string key, double lo, double hi, Get get,
                        double (*convert)(double) = nullptr, Low low = Low::kClosed) {
    using V = std::remove_reference_t<decltype(get(std::declval<Options&>()))>;
    static_assert(std::is_arithmetic_v<V>, "a number");
    const bool open = low == Low::kOpen;
    const std::string range = (open ? "(" : "[") + Significant(lo) + ", " + Significant(hi) + "]";
    const auto inside = [=](double v, double a, double b) {
      return (open ? v > a : v >= a) && v <= b;
    };
    Entry e;
    e.key = key;
    e.range = range;
    e.load = [=](const StrictConfig& cfg, Options& o) {
      if constexpr (std::is_floating_point_v<V>) {
        // A closed range is StrictConfig's own check; an open one is checked here.
        const double v = open ? cfg.GetDouble(key) : cfg.GetDouble(key, lo, hi);
        if (open && !inside(v, lo, hi))
          throw InputError(cfg.Where(key) + " must be in " + range + ", got " + Significant(v));
        get(o) = static_cast<V>(convert ? convert(v) : v);
      } else {
        get(o) = static_cast<V>(
            cfg.GetInt(key, static_cast<long>(open ? lo + 1 : lo), static_cast<long>(hi)));
      }
    };
    e.same = [=](const Options& a, const Options& b) { return Same(get(a), get(b)); };
    e.check = [=](const Options& o) -> std::string {
      // In the struct's unit.
      const double v = static_cast<double>(get(o));
      const double a = convert ? convert(lo) : lo, b = convert ? convert(hi) : hi;
      if (inside(v, a, b)) return "";
      return Significant(v) + " is outside " + (open ? "(" : "[") + Significant(a) + ", " +
             Significant(b) + "]";
    };
    entries_.push_back(std::move(e));
    return *this;
  }
  // The same, (lo, hi]: a setting that must be > lo.
  template <class Get>
  SettingsTable& Positive(std::string key, double hi, Get get) {
    return Number(std::move(key), 0.0, hi, get, nullptr, Low::kOpen);
  }
  // A number without a range of its own (a Validate() of the struct checks it).
  template <class Get>
  SettingsTable& Number(std::string key, Get get) {
    using V = std::remove_reference_t<decltype(get(std::declval<Options&>()))>;
    static_assert(std::is_arithmetic_v<V>, "a number");
    return Custom(
        key,
        [=](const StrictConfig& cfg, Options& o) {
          if constexpr (std::is_floating_point_v<V>)
            get(o) = static_cast<V>(cfg.GetDouble(key));
          else
            get(o) = static_cast<V>(cfg.GetInt(key));
        },
        [=](const Options& a, const Options& b) { return Same(get(a), get(b)); });
  }
  // A boolean, and a 64-bit seed.
  template <class Get>
  SettingsTable& Flag(std::string key, Get get) {
    return Custom(
        key, [=](const StrictConfig& cfg, Options& o) { get(o) = cfg.GetBool(key); },
        [=](const Options& a, const Options& b) { return get(a) == get(b); });
  }
  template <class Get>
  SettingsTable& Seed(std::string key, Get get) {
    return Custom(
        key, [=](const StrictConfig& cfg, Options& o) { get(o) = cfg.GetSeed(key); },
        [=](const Options& a, const Options& b) { return get(a) == get(b); });
  }
  // One of the named values of an enum: InputError naming the key and the names otherwise.
  template <class Get, class E>
  SettingsTable& Choice(std::string key, Get get, std::vector<std::pair<std::string, E>> names) {
    return Custom(
        key,
        [=](const StrictConfig& cfg, Options& o) {
          const std::string v = cfg.GetString(key);
          std::string list;
          for (const auto& [name, value] : names) {
            if (name == v) {
              get(o) = value;
              return;
            }
            list += (list.empty() ? "'" : " or '") + name + "'";
          }
          throw InputError(cfg.Where(key) + " must be " + list + ", got '" + v + "'");
        },
        [=](const Options& a, const Options& b) { return get(a) == get(b); });
  }
  // Any other kind: how to load it, whether two structs agree on it, and (optionally) what is
  // wrong with a struct's value ("" when nothing).
  SettingsTable& Custom(std::string key, std::function<void(const StrictConfig&, Options&)> load,
                        std::function<bool(const Options&, const Options&)> same,
                        std::function<std::string(const Options&)> check = nullptr) {
    Entry e;
    e.key = std::move(key);
    e.load = std::move(load);
    e.same = std::move(same);
    e.check = check ? std::move(check) : [](const Options&) { return std::string(); };
    entries_.push_back(std::move(e));
    return *this;
  }
  // A string at `get(options)`; `valid(value)` returns "" or what is wrong with it.
  template <class Get>
  SettingsTable& Text(std::string key, Get get,
                      std::function<std::string(const std::string&)> valid = nullptr) {
    Entry e;
    e.key = key;
    e.load = [=](const StrictConfig& cfg, Options& o) {
      get(o) = cfg.GetString(key);
      if (valid) {
        const std::string why = valid(get(o));
        if (!why.empty()) throw InputError(cfg.Where(key) + ": " + why);
      }
    };
    e.same = [=](const Options& a, const Options& b) { return get(a) == get(b); };
    e.check = [=](const Options& o) -> std::string {
      return valid ? valid(get(o)) : std::string();
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // Every key's value from the merged configuration, range-checked (InputError naming where the
  // key was set).
  void Load(const StrictConfig& cfg, Options* o) const {
    for (const Entry& e : entries_) e.load(cfg, *o);
  }
  // "" when every setting of `o` is within its range, else "KEY: VALUE is outside [LO, HI]"
  // for the first that is not.
  std::string Check(const Options& o) const {
    for (const Entry& e : entries_) {
      const std::string why = e.check(o);
      if (!why.empty()) return e.key + ": " + why;
    }
    return "";
  }
  // The keys whose values differ between `a` and `b`.
  std::vector<std::string> Differences(const Options& a, const Options& b) const {
    std::vector<std::string> keys;
    for (const Entry& e : entries_)
      if (!e.same(a, b)) keys.push_back(e.key);
    return keys;
  }
  std::vector<std::string> Keys() const {
    std::vector<std::string> keys;
    for (const Entry& e : entries_) keys.push_back(e.key);
    return keys;
  }
  // The range of `key` as "[lo, hi]" ("" for a string or an unknown key).
  std::string Range(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.key == key) return e.range;
    return "";
  }

 private:
  // Equal, or as near as two computations of one value in floating point (30 * pi / 180).
  template <class V>
  static bool Same(V x, V y) {
    if constexpr (std::is_floating_point_v<V>)
      return x == y || std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
    else
      return x == y;
  }
  struct Entry {
    std::string key, range;
    std::function<void(const StrictConfig&, Options&)> load;
    std::function<bool(const Options&, const Options&)> same;
    std::function<std::string(const Options&)> check;
  };
  std::vector<Entry> entries_;
};

// The leaf keys of a YAML document, dotted ("ig.alpha"), in document order.
std::vector<std::string> YamlLeafKeys(const YAML::Node& node);

}  // namespace rbpf::mapper
