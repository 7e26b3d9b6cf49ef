#pragma once

#include <string>
#include <vector>

namespace rbpf::mapper {

// The name of the manifest an OutputDir writes last into its folder.
inline constexpr const char* kManifestName = "manifest.txt";

// A tool's output folder, written as one transaction (after the way Git and Bazel stage what
// they commit): every output is written into a staging folder inside DIR (created exclusively,
// mode 0700, so no planted link can redirect a write), and Commit() moves the outputs into DIR,
// removes the outputs of an earlier run there that this run did not write, and writes
// DIR/manifest.txt last, one line per file: "size fnv1a64 path". Until Commit() DIR holds the
// earlier run's outputs untouched; a failed write (a full disk) leaves them so. A folder whose
// manifest is missing or disagrees with its files is not a finished run (VerifyOutputs).
class OutputDir {
 public:
  // Creates DIR (and its parents) and the staging folder in it. `owned` names outputs this tool
  // may write (files or folders): those not written by this run are removed at the commit even
  // when no manifest lists them (folders written before manifests existed). Throws InputError
  // naming DIR and the reason (read-only, not a folder, ...), so a tool can check its output
  // folder before it works.
  explicit OutputDir(std::string dir, std::vector<std::string> owned = {});
  ~OutputDir();  // an uncommitted staging folder is removed with everything in it
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::string& dir() const { return dir_; }
  // The folder the outputs are written into before the commit.
  const std::string& staging() const { return staging_; }
  // staging() + "/" + name.
  std::string Path(const std::string& name) const { return staging_ + "/" + name; }

  // Moves every entry of the staging folder into DIR (replacing same-named ones), removes the
  // earlier run's other outputs and writes the manifest. Throws InputError on failure.
  void Commit();

 private:
  std::string dir_, staging_;
  std::vector<std::string> owned_;
  bool committed_ = false;
};

// "" when DIR/manifest.txt exists and every file it lists has its size and hash; otherwise
// what is wrong ("no manifest", "map.pgm: missing", "summary.json: size 12, manifest says 40").
std::string VerifyOutputs(const std::string& dir);

// The 64-bit FNV-1a hash of a byte string (the manifest's checksum).
unsigned long long Fnv1a64(const std::string& bytes);

}  // namespace rbpf::mapper
