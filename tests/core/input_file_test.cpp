// CheckInputFile (input_file.hpp): the check before a reader opens an outside file.
#include "airhunt/core/input_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace airhunt {
namespace {

using ::testing::HasSubstr;

TEST(CheckInputFile, RegularFileAndDevicesPass) {
  const std::string path = ::testing::TempDir() + "/airhunt_input_file_test.txt";
  std::ofstream(path) << "x";
  EXPECT_TRUE(CheckInputFile(path, "config").ok());
  EXPECT_TRUE(CheckInputFile("/dev/null", "config").ok());
  std::filesystem::remove(path);
}

TEST(CheckInputFile, MissingFileIsNotFoundNamingIt) {
  const Status s = CheckInputFile("/nonexistent/x.sop", "sop file");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "sop file '/nonexistent/x.sop' does not exist");
}

TEST(CheckInputFile, DirectoryIsNamedAsADirectory) {
  const Status s = CheckInputFile("/tmp", "sop file");
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "sop file '/tmp' is a directory, not a file");
}

// Regression (issue 23): config YAML, scene.json and OBJ files had no size cap.
TEST(CheckInputFile, FileBeyondTheCapIsRefusedBeforeReading) {
  const std::string path = ::testing::TempDir() + "/airhunt_input_file_cap.txt";
  std::ofstream(path) << "0123456789";
  EXPECT_TRUE(CheckInputFile(path, "config", 10).ok());
  const Status s = CheckInputFile(path, "config", 9);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("is 10 bytes, more than the 9 this reader accepts"));
  EXPECT_TRUE(CheckInputFile("/dev/zero", "config", 9).ok());  // devices and pipes are not measured
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace airhunt
