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

}  // namespace
}  // namespace airhunt
