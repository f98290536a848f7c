#include "airhunt/core/data_path.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace airhunt {
namespace {

// A test executable is not installed: the search ends at the source tree's data/.
TEST(DataPathTest, FindsTheSourceTreeDataFromABuildTree) {
  SetDataDirectory("");
  EXPECT_TRUE(std::filesystem::exists(DataFilePath("affinity/affinity.yaml"))) << DataDirectory();
  EXPECT_TRUE(std::filesystem::is_directory(DataFilePath("prompts"))) << DataDirectory();
}

TEST(DataPathTest, OverrideWinsAndCanBeCleared) {
  SetDataDirectory("/opt/elsewhere/share/airhunt/");
  EXPECT_EQ(DataDirectory(), "/opt/elsewhere/share/airhunt");
  EXPECT_EQ(DataFilePath("prompts"), "/opt/elsewhere/share/airhunt/prompts");
  SetDataDirectory("");
  EXPECT_NE(DataDirectory(), "/opt/elsewhere/share/airhunt");
}

}  // namespace
}  // namespace airhunt
