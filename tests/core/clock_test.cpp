#include "airhunt/core/clock.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace airhunt {
namespace {

TEST(SimClock, MovesOnlyWhenTold) {
  SimClock dut(10.0);
  EXPECT_EQ(dut.NowSeconds(), 10.0);
  dut.Advance(0.25);
  EXPECT_DOUBLE_EQ(dut.NowSeconds(), 10.25);
  dut.SetSeconds(12.0);
  EXPECT_EQ(dut.NowSeconds(), 12.0);
}

TEST(SimClock, RejectsGoingBackwards) {
  SimClock dut(5.0);
  EXPECT_THROW(dut.SetSeconds(4.0), std::invalid_argument);
  EXPECT_THROW(dut.Advance(-0.1), std::invalid_argument);
  EXPECT_EQ(dut.NowSeconds(), 5.0);
}

TEST(Deadline, ExpiresOnItsClock) {
  SimClock clock;
  const Deadline dut(clock, 2.0);
  EXPECT_TRUE(dut.IsSet());
  EXPECT_FALSE(dut.Expired());
  EXPECT_DOUBLE_EQ(dut.RemainingSeconds(), 2.0);
  clock.Advance(1.5);
  EXPECT_FALSE(dut.Expired());
  clock.Advance(0.5);
  EXPECT_TRUE(dut.Expired());
}

TEST(Deadline, UnsetNeverExpires) {
  const Deadline dut;
  EXPECT_FALSE(dut.IsSet());
  EXPECT_FALSE(dut.Expired());
}

TEST(Stopwatch, MeasuresOnInjectedClock) {
  SimClock clock(3.0);
  const Stopwatch dut(clock);
  clock.Advance(0.75);
  EXPECT_DOUBLE_EQ(dut.ElapsedSeconds(), 0.75);
}

TEST(SteadyClock, IsMonotonic) {
  const SteadyClock dut;
  const double a = dut.NowSeconds();
  const double b = dut.NowSeconds();
  EXPECT_GE(a, 0.0);
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace airhunt
