#include "airhunt/ros/seed_param.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace airhunt::ros1 {
namespace {

using ::testing::HasSubstr;

TEST(ParseSeedParam, EmptyIsNotGiven) {
  const Result<std::optional<std::uint64_t>> dut = ParseSeedParam("~suite_seed", "");
  ASSERT_TRUE(dut.ok());
  EXPECT_FALSE(dut->has_value());
}

TEST(ParseSeedParam, ReadsDecimalSeedsUpTo64Bits) {
  EXPECT_EQ(ParseSeedParam("~suite_seed", "11")->value(), 11u);
  EXPECT_EQ(ParseSeedParam("~suite_seed", "0")->value(), 0u);
  // Beyond an XML-RPC int: why seeds travel as strings.
  EXPECT_EQ(ParseSeedParam("~suite_seed", "18446744073709551615")->value(), 18446744073709551615ull);
}

TEST(ParseSeedParam, RefusesAnythingButDigitsNamingParameterAndValue) {
  for (const char* bad : {"abc", "12abc", "-1", "+3", " 7", "7 ", "1.5", "0x10", "18446744073709551616"}) {
    const Result<std::optional<std::uint64_t>> dut = ParseSeedParam("~suite_seed", bad);
    ASSERT_FALSE(dut.ok()) << bad;
    EXPECT_EQ(dut.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(dut.status().message(), HasSubstr(std::string("~suite_seed '") + bad + "': not a seed")) << bad;
  }
}

}  // namespace
}  // namespace airhunt::ros1
