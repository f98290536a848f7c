#include "airhunt/core/output_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace airhunt {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("airhunt_output_file_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OutputFileTest, WritesUnderATemporaryNameAndRenamesWhenComplete) {
  const fs::path dir = FreshDir("rename");
  const std::string path = (dir / "result.json").string();
  EXPECT_EQ(TemporaryPathFor(path), path + ".tmp");
  Result<std::unique_ptr<OutputFile>> dut = OutputFile::Open(path);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_TRUE((*dut)->Write("{\"a\": 1}\n"));
  EXPECT_FALSE(fs::exists(path));  // not under its final name until complete
  EXPECT_TRUE(fs::exists(path + ".tmp"));
  ASSERT_TRUE((*dut)->Commit().ok());
  EXPECT_EQ(ReadAll(path), "{\"a\": 1}\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(OutputFileTest, AbandonedFileLeavesNothingBehind) {
  const fs::path dir = FreshDir("abandon");
  const std::string path = (dir / "events.jsonl").string();
  {
    Result<std::unique_ptr<OutputFile>> dut = OutputFile::Open(path);
    ASSERT_TRUE(dut.ok());
    (*dut)->Write("half");
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// Regression (issue 23): `--events /dev/full`, `world render --out /dev/full` exited 0.
TEST(OutputFileTest, FullDeviceIsAnErrorNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_EQ(TemporaryPathFor("/dev/full"), "/dev/full");  // a device is written in place
  const Status s = WriteFileAtomically("/dev/full", std::string(100000, 'x'));
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(s.message(), HasSubstr("cannot write '/dev/full'"));
  Result<std::unique_ptr<OutputFile>> dut = OutputFile::Open("/dev/full");
  ASSERT_TRUE(dut.ok());
  (*dut)->Write("one line\n");  // buffered: the error shows at the flush
  EXPECT_EQ((*dut)->Commit().code(), StatusCode::kIoError);
}

TEST(OutputFileTest, DirectoryAndMissingFolderAreRefused) {
  const fs::path dir = FreshDir("refuse");
  const Status as_dir = WriteFileAtomically(dir.string(), "x");
  EXPECT_EQ(as_dir.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(as_dir.message(), HasSubstr("is a directory, not a file"));
  const Status missing = WriteFileAtomically((dir / "no" / "such" / "file").string(), "x");
  EXPECT_EQ(missing.code(), StatusCode::kIoError);
  EXPECT_THAT(missing.message(), HasSubstr("cannot open"));
}

TEST(OutputFileTest, ReplacesAnExistingFileOnlyWhenComplete) {
  const fs::path dir = FreshDir("replace");
  const std::string path = (dir / "config.yaml").string();
  ASSERT_TRUE(WriteFileAtomically(path, "old\n").ok());
  ASSERT_TRUE(WriteFileAtomically(path, "new\n").ok());
  EXPECT_EQ(ReadAll(path), "new\n");
}

}  // namespace
}  // namespace airhunt
