#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rbpf::mapper {

// Strict layered configuration: a defaults document (which lists every key there is) overlaid
// with a user file and with `--set key.path=value` overrides. Unknown keys, type mismatches and
// malformed YAML are InputErrors naming the file, line and key path. Used by every component
// whose options come from YAML (the Cartographer pattern: fail on keys nobody reads). A key
// whose default is a list takes a whole list (in a file, or `--set key=[...]` as YAML flow);
// its items are checked by the caller.
class StrictConfig {
 public:
  // `defaults_yaml` is trusted text; `defaults_name` names it in messages.
  StrictConfig(const std::string& defaults_yaml, const std::string& defaults_name);

  // Overlays a user YAML file. Throws InputError (missing file, bad YAML, unknown key, bad type);
  // `what` names the file's role in messages ("cannot open world file ...").
  void MergeFile(const std::string& path, const std::string& what = "config file");
  // Overlays YAML text, `source` names it in messages.
  void MergeText(const std::string& yaml, const std::string& source);
  // Applies one "key.path=value" override (value parsed as a YAML scalar).
  void Set(const std::string& assignment);
  // How the tool's users write this layer's --set keys ("explore." for rbpf-explore's loop
  // keys): messages about a --set name the key as they wrote it.
  void SetPrefix(const std::string& prefix) { set_prefix_ = prefix; }

  // Typed access by dotted path into the merged document. The path must exist in the defaults.
  double GetDouble(const std::string& path) const;
  // An integer that fits an int (a larger one is an InputError, never wrapped).
  int GetInt(const std::string& path) const;
  // The same within [lo, hi]: InputError "<where>: key 'path' must be in [lo, hi], got v".
  // Every numeric setting is read through these, so a value that would make a computation
  // unbounded (a search box of 1e300 m, a noise of 1e10) is refused at load time.
  double GetDouble(const std::string& path, double lo, double hi) const;
  int GetInt(const std::string& path, long lo, long hi) const;
  // A seed: an integer in [0, 2^63 - 1].
  std::uint64_t GetSeed(const std::string& path) const;
  bool GetBool(const std::string& path) const;
  std::string GetString(const std::string& path) const;
  // The merged node at `path` (for lists, whose items the caller validates).
  YAML::Node GetNode(const std::string& path) const;

  // Names a key in an error about its value: "<source of its last write>: key 'path'".
  std::string Where(const std::string& path) const;

  const YAML::Node& merged() const { return merged_; }
  // The merged document as YAML text (every key, with the value it has now).
  std::string Yaml() const;

 private:
  void MergeNode(const YAML::Node& user, YAML::Node target, const std::string& prefix,
                 const std::string& source);
  YAML::Node Lookup(const std::string& path) const;
  // " (did you mean 'K'?)" for the known key nearest to `path`, or "".
  std::string Suggestion(const std::string& path, const std::string& shown_prefix) const;

  YAML::Node defaults_;
  YAML::Node merged_;
  struct Origin {
    std::string path, where, shown_key;  // the key, where it was set, and as written there
  };
  std::vector<Origin> origin_;
  std::string set_prefix_;
};

}  // namespace rbpf::mapper
