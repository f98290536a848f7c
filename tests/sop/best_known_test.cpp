#include "airhunt/sop/best_known.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace airhunt::sop {
namespace {

TEST(BestKnownTableTest, ReadsTheSharedTable) {
  const auto table = ReadBestKnownTable(testing::DataDir() + "/BEST_KNOWN.tsv").value();
  EXPECT_EQ(table.size(), 41u);
  EXPECT_EQ(table.at("ESC07").cost, 2125);
  EXPECT_EQ(table.at("rbg378a").n, 380);
  EXPECT_FALSE(table.at("rbg378a").optimal);
  EXPECT_TRUE(table.at("ft53.1").optimal);
}

TEST(BestKnownTableTest, RejectsBadRowsWithLine) {
  const std::string header = "instance\tn\tbest_known_cost\toptimal\n";
  const auto bad_cost = ParseBestKnownTable(header + "a\t5\tten\tyes\n", "t.tsv");
  EXPECT_THAT(bad_cost.status().message(), ::testing::HasSubstr("'t.tsv' line 2"));
  const auto bad_flag = ParseBestKnownTable(header + "a\t5\t10\tmaybe\n", "t.tsv");
  EXPECT_THAT(bad_flag.status().message(), ::testing::HasSubstr("'maybe'"));
  const auto no_header = ParseBestKnownTable("x\ty\n", "t.tsv");
  EXPECT_FALSE(no_header.ok());
}

}  // namespace
}  // namespace airhunt::sop
