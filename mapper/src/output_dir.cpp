// Output folders written as one transaction: staging folder, commit by rename, manifest last.
#include "mapper/output_dir.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mapper/error.h"
#include "mapper/map_io.h"

namespace rbpf::mapper {
namespace {

namespace fs = std::filesystem;
constexpr const char* kStagingPrefix = ".staging-";

std::string ReadAll(const fs::path& p, bool* ok) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  *ok = static_cast<bool>(in) || in.eof();
  return ss.str();
}

// The top-level entry of a manifest path ("frames/decision_0001.png" -> "frames").
std::string TopLevel(const std::string& rel) { return rel.substr(0, rel.find('/')); }

// The paths (relative to dir) the manifest of `dir` lists; empty if it has none.
std::vector<std::string> ManifestPaths(const fs::path& dir) {
  std::vector<std::string> out;
  std::ifstream in(dir / kManifestName);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string size, hash, rel;
    if (!(ls >> size >> hash)) continue;
    std::getline(ls >> std::ws, rel);
    if (!rel.empty()) out.push_back(rel);
  }
  return out;
}

// Staging folders of processes that are gone (killed before their commit).
void RemoveStaleStaging(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + std::strlen(kStagingPrefix), nullptr, 10);
    if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}

}  // namespace

unsigned long long Fnv1a64(const std::string& bytes) {
  unsigned long long h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

OutputDir::OutputDir(std::string dir, std::vector<std::string> owned)
    : dir_(std::move(dir)), owned_(std::move(owned)) {
  std::error_code ec;
  if (dir_.empty()) throw InputError("output folder: empty path");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(dir_ + ": cannot write outputs: exists and is not a folder");
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw InputError(dir_ + ": cannot create output folder" + (ec ? ": " + ec.message() : ""));
  RemoveStaleStaging(dir_);
  std::string templ = dir_ + "/" + kStagingPrefix + std::to_string(getpid()) + "-XXXXXX";
  if (mkdtemp(templ.data()) == nullptr)
    throw InputError(dir_ + ": cannot write outputs: " + std::strerror(errno));
  staging_ = templ;
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDir::Commit() {
  const fs::path dir(dir_), staging(staging_);
  std::error_code ec;
  std::set<std::string> staged;
  for (const auto& e : fs::directory_iterator(staging, ec)) staged.insert(e.path().filename());
  if (ec) throw InputError(staging_ + ": cannot list staged outputs: " + ec.message());
  // The earlier run's outputs: those its manifest lists, and the ones this tool owns.
  std::set<std::string> earlier;
  for (const auto& rel : ManifestPaths(dir)) earlier.insert(TopLevel(rel));
  earlier.insert(owned_.begin(), owned_.end());
  // From here until the new manifest is written the folder is not a finished run.
  fs::remove(dir / kManifestName, ec);
  for (const auto& name : staged) {
    const fs::path target = dir / name;
    if (fs::is_directory(staging / name) || fs::is_directory(fs::symlink_status(target)))
      fs::remove_all(target, ec);  // a folder is replaced whole
    if (std::rename((staging / name).c_str(), target.c_str()) != 0)
      throw InputError(target.string() +
                       ": cannot move the output into place: " + std::strerror(errno));
  }
  for (const auto& name : earlier)
    if (!staged.count(name) && name != kManifestName && name.rfind(kStagingPrefix, 0) != 0)
      fs::remove_all(dir / name, ec);
  fs::remove(staging, ec);

  std::vector<std::string> files;
  for (const auto& name : staged) {
    const fs::path p = dir / name;
    if (fs::is_directory(fs::symlink_status(p))) {
      for (const auto& e : fs::recursive_directory_iterator(p, ec))
        if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir).string());
    } else if (fs::is_regular_file(fs::symlink_status(p))) {
      files.push_back(name);
    }
  }
  std::sort(files.begin(), files.end());
  std::string manifest = "# outputs of this run: size fnv1a64 path (written last)\n";
  for (const auto& rel : files) {
    bool ok = false;
    const std::string bytes = ReadAll(dir / rel, &ok);
    if (!ok) throw InputError((dir / rel).string() + ": cannot read back the output");
    char line[64];
    std::snprintf(line, sizeof line, "%zu %016llx ", bytes.size(), Fnv1a64(bytes));
    manifest += line + rel + "\n";
  }
  WriteFileAtomic((dir / kManifestName).string(), manifest);
  committed_ = true;
}

std::string VerifyOutputs(const std::string& dir_s) {
  const fs::path dir(dir_s);
  std::ifstream in(dir / kManifestName);
  if (!in) return "no " + std::string(kManifestName);
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    size_t size = 0;
    std::string hash, rel;
    if (!(ls >> size >> hash))
      return std::string(kManifestName) + ": malformed line '" + line + "'";
    std::getline(ls >> std::ws, rel);
    if (rel.empty() || rel.find("..") != std::string::npos)
      return std::string(kManifestName) + ": malformed line '" + line + "'";
    std::error_code ec;
    if (!fs::is_regular_file(dir / rel, ec)) return rel + ": missing";
    bool ok = false;
    const std::string bytes = ReadAll(dir / rel, &ok);
    if (bytes.size() != size)
      return rel + ": size " + std::to_string(bytes.size()) + ", manifest says " +
             std::to_string(size);
    char h[20];
    std::snprintf(h, sizeof h, "%016llx", Fnv1a64(bytes));
    if (hash != h) return rel + ": content differs from the manifest";
    ++n;
  }
  if (n == 0) return std::string(kManifestName) + ": lists no file";
  return "";
}

}  // namespace rbpf::mapper
