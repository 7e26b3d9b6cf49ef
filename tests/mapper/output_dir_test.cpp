#include "mapper/output_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mapper/error.h"
#include "mapper/map_io.h"
#include "mapper/text.h"

namespace rbpf::mapper {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("output_dir_" + name);
  fs::remove_all(p);
  return p;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(OutputDir, NothingMovesUntilTheCommitAndTheManifestComesLast) {
  const fs::path dir = Fresh("commit");
  {
    OutputDir out(dir.string());
    WriteFileAtomic(out.Path("a.txt"), "new a");
    EXPECT_FALSE(fs::exists(dir / "a.txt"));
    out.Commit();
  }
  EXPECT_EQ(Read(dir / "a.txt"), "new a");
  EXPECT_EQ(VerifyOutputs(dir.string()), "");
  // Only the manifest and the outputs are left: no staging folder, no temporary file.
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u);
}

TEST(OutputDir, AFailedRunLeavesTheEarlierOutputsWhole) {
  const fs::path dir = Fresh("failed");
  {
    OutputDir out(dir.string());
    WriteFileAtomic(out.Path("a.txt"), "old a");
    WriteFileAtomic(out.Path("b.txt"), "old b");
    out.Commit();
  }
  try {
    OutputDir out(dir.string());
    WriteFileAtomic(out.Path("a.txt"), "new a");
    throw InputError("b.txt: write failed: No space left on device");  // as a full disk would
  } catch (const InputError&) {
  }
  EXPECT_EQ(Read(dir / "a.txt"), "old a");
  EXPECT_EQ(Read(dir / "b.txt"), "old b");
  EXPECT_EQ(VerifyOutputs(dir.string()), "");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos);
}

TEST(OutputDir, OutputsOfAnEarlierRunThatThisOneDidNotWriteAreRemoved) {
  const fs::path dir = Fresh("stale");
  {
    OutputDir out(dir.string());
    WriteFileAtomic(out.Path("a.txt"), "a");
    fs::create_directories(out.Path("frames"));
    WriteFileAtomic(out.Path("frames/f1.png"), "f1");
    out.Commit();
  }
  EXPECT_EQ(VerifyOutputs(dir.string()), "");
  WriteFileAtomic((dir / "old_tool_output.txt").string(), "from before manifests");
  WriteFileAtomic((dir / "users_notes.txt").string(), "not ours");
  {
    OutputDir out(dir.string(), {"old_tool_output.txt"});
    WriteFileAtomic(out.Path("a.txt"), "a2");
    out.Commit();
  }
  EXPECT_FALSE(fs::exists(dir / "frames"));               // listed in the manifest
  EXPECT_FALSE(fs::exists(dir / "old_tool_output.txt"));  // owned by the tool
  EXPECT_TRUE(fs::exists(dir / "users_notes.txt"));       // neither: left alone
  EXPECT_EQ(Read(dir / "a.txt"), "a2");
}

TEST(OutputDir, VerifyFindsMissingTruncatedAndChangedFiles) {
  const fs::path dir = Fresh("verify");
  EXPECT_NE(VerifyOutputs(dir.string()), "");  // no folder, no manifest
  {
    OutputDir out(dir.string());
    WriteFileAtomic(out.Path("summary.json"), "{\"coverage\": 0.99}\n");
    WriteFileAtomic(out.Path("map.pgm"), "P5 1 1 255 x");
    out.Commit();
  }
  EXPECT_EQ(VerifyOutputs(dir.string()), "");
  WriteFileAtomic((dir / "summary.json").string(), "{\"coverage\": 0.98}\n");  // same size
  EXPECT_EQ(VerifyOutputs(dir.string()), "summary.json: content differs from the manifest");
  WriteFileAtomic((dir / "summary.json").string(), "{\"cov");
  EXPECT_EQ(VerifyOutputs(dir.string()), "summary.json: size 5, manifest says 19");
  fs::remove(dir / "map.pgm");
  WriteFileAtomic((dir / "summary.json").string(), "{\"coverage\": 0.99}\n");
  EXPECT_EQ(VerifyOutputs(dir.string()), "map.pgm: missing");
  fs::remove(dir / kManifestName);
  EXPECT_EQ(VerifyOutputs(dir.string()), "no manifest.txt");
}

TEST(OutputDir, AFileWhereTheFolderShouldBeIsAnInputError) {
  const fs::path file = Fresh("file");
  WriteFileAtomic(file.string(), "x");
  EXPECT_THROW(OutputDir(file.string()), InputError);
}

TEST(WriteFileAtomic, APlantedLinkIsNeverFollowed) {
  const fs::path dir = Fresh("link");
  fs::create_directories(dir);
  const fs::path target = dir / "precious.txt";
  WriteFileAtomic(target.string(), "precious");
  fs::create_symlink(target, dir / "stats.json.tmp");
  WriteFileAtomic((dir / "stats.json").string(), "{}");
  EXPECT_EQ(Read(target), "precious");
  EXPECT_EQ(Read(dir / "stats.json"), "{}");
  // A link at the output's own name is replaced, not written through.
  fs::create_symlink(target, dir / "map.yaml");
  WriteFileAtomic((dir / "map.yaml").string(), "image: map.pgm");
  EXPECT_EQ(Read(target), "precious");
  EXPECT_FALSE(fs::is_symlink(dir / "map.yaml"));
}

TEST(WriteFileAtomic, AFailureSaysWhy) {
  try {
    WriteFileAtomic("/nonexistent_dir_for_test/x.json", "{}");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos);
  }
}

TEST(Json, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  EXPECT_EQ(JsonString("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
  EXPECT_EQ(JsonString(std::string("\x01", 1)), "\"\\u0001\"");
  EXPECT_EQ(JsonString("\xff"), "\"\xef\xbf\xbd\"");  // not UTF-8: U+FFFD
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(std::nan("")), "null");
  EXPECT_EQ(JsonNumber(0.25), "0.25");
  EXPECT_EQ(JsonNumber(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(Significant(1e-05), "1e-05");
  EXPECT_EQ(Significant(2500.0), "2500");
  EXPECT_EQ(Significant(0.1 + 0.2, 15), "0.3");
}

TEST(ReadTextFile, BoundedBeforeItReads) {
  const fs::path p = Fresh("big.yaml");
  WriteFileAtomic(p.string(), std::string(100, 'x'));
  EXPECT_EQ(ReadTextFile(p.string(), "config file").size(), 100u);
  EXPECT_THROW(ReadTextFile(p.string(), "config file", 99), InputError);
  EXPECT_THROW(ReadTextFile("/dev/zero", "config file", 1 << 16), InputError);
  EXPECT_THROW(ReadTextFile(::testing::TempDir(), "config file"), InputError);
}

}  // namespace
}  // namespace rbpf::mapper
