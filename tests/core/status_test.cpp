#include "airhunt/core/status.hpp"

#include <gtest/gtest.h>

namespace airhunt {
namespace {

TEST(Status, DefaultIsOk) {
  const Status dut;
  EXPECT_TRUE(dut.ok());
  EXPECT_EQ(dut.ToString(), "ok");
}

TEST(Status, ToStringNamesCodeAndMessage) {
  const Status dut = ParseError("line 7: expected an integer, got 'abc'");
  EXPECT_FALSE(dut.ok());
  EXPECT_EQ(dut.code(), StatusCode::kParseError);
  EXPECT_EQ(dut.ToString(), "parse_error: line 7: expected an integer, got 'abc'");
}

TEST(Status, WithContextPrefixesMessageAndKeepsCode) {
  const Status dut = NotFound("no such key").WithContext("config.yaml");
  EXPECT_EQ(dut.code(), StatusCode::kNotFound);
  EXPECT_EQ(dut.message(), "config.yaml: no such key");
  EXPECT_TRUE(Status::Ok().WithContext("x").ok());
}

Status FailsWhenNegative(int x) {
  if (x < 0) return InvalidArgument("x = " + std::to_string(x) + " is negative");
  return Status::Ok();
}

Status Chain(int x) {
  AIRHUNT_RETURN_IF_ERROR(FailsWhenNegative(x));
  return Internal("reached the end");
}

TEST(Status, ReturnIfErrorStopsAtFirstError) {
  EXPECT_EQ(Chain(-3).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Chain(-3).message(), "x = -3 is negative");
  EXPECT_EQ(Chain(1).code(), StatusCode::kInternal);
}

TEST(Result, HoldsValueOrError) {
  Result<int> good = 42;
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 42);
  Result<int> bad = Timeout("budget of 1 s spent");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kTimeout);
  EXPECT_THROW((void)bad.value(), BadResultAccess);
}

TEST(Result, OkStatusWithoutValueBecomesInternalError) {
  Result<int> dut = Status::Ok();
  EXPECT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInternal);
}

TEST(StatusDeathTest, CheckAbortsWithCondition) {
  EXPECT_DEATH(AIRHUNT_CHECK(1 + 1 == 3), "invariant failed: 1 \\+ 1 == 3");
}

}  // namespace
}  // namespace airhunt
