#include "airhunt/core/geometry.hpp"

#include <gtest/gtest.h>

namespace airhunt {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-0.5 - 4.0 * kPi), -0.5, 1e-12);
}

TEST(AngleDistance, TakesTheShortWayRound) {
  EXPECT_NEAR(AngleDistance(0.1, 2.0 * kPi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDistance(kPi / 2, -kPi / 2), kPi, 1e-12);
}

TEST(Aabb, EmptyUntilExtended) {
  Aabb dut;
  EXPECT_TRUE(dut.IsEmpty());
  dut.Extend(Vec3d(1, 2, 3));
  EXPECT_FALSE(dut.IsEmpty());
  dut.Extend(Vec3d(-1, 0, 5));
  EXPECT_TRUE(dut.Contains(Vec3d(0, 1, 4)));
  EXPECT_FALSE(dut.Contains(Vec3d(0, 3, 4)));
  EXPECT_EQ(dut.Center(), Vec3d(0, 1, 4));
  EXPECT_TRUE(dut.Intersects(Aabb(Vec3d(0.5, 1.5, 4.5), Vec3d(9, 9, 9))));
  EXPECT_FALSE(dut.Intersects(Aabb(Vec3d(2, 0, 0), Vec3d(3, 1, 1))));
}

}  // namespace
}  // namespace airhunt
