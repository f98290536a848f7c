#include "airhunt/planning/yaw_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airhunt::planning {
namespace {

UniformBspline StraightLine(const Vec3d& from, const Vec3d& to, int spans, double dt) {
  std::vector<Vec3d> q{from, from, from};
  for (int i = 1; i < spans - 2; ++i) q.push_back(from + (to - from) * (static_cast<double>(i) / (spans - 2)));
  q.insert(q.end(), {to, to, to});
  return UniformBspline(q, 3, dt);
}

void ExpectRateLimited(const YawTrajectory& yaw, double limit) {
  for (double t = 0; t < yaw.Duration(); t += 0.01) {
    EXPECT_LE(std::abs(yaw.YawRate(t)), limit + 1e-9) << "t " << t;
    const double dy = yaw.UnwrappedYaw(t + 0.01) - yaw.UnwrappedYaw(t);
    EXPECT_LE(std::abs(dy), limit * 0.01 + 1e-9);
  }
}

TEST(YawPlannerTest, TurnInPlaceRespectsTheRateLimit) {
  YawPlannerOptions o;
  o.mode = YawMode::kTowardsGoal;
  const YawPlanResult dut = PlanYaw(0.0, 2.0, UniformBspline(), o);
  ASSERT_TRUE(dut.ok);
  ExpectRateLimited(dut.yaw, 0.9);
  EXPECT_NEAR(dut.yaw.Yaw(dut.yaw.Duration()), 2.0, 1e-9);
  // 2 rad at 0.9 rad/s takes 2.22 s; the sampled profile may round up by one step.
  EXPECT_NEAR(dut.goal_reached_time_s, 2.0 / 0.9, o.sample_step_s + 1e-9);
}

TEST(YawPlannerTest, WrapsAroundTheShortWay) {
  YawPlannerOptions o;
  o.mode = YawMode::kTowardsGoal;
  const double start = kPi - 0.2;  // 169 deg
  const double goal = -kPi + 0.2;  // -169 deg: 0.4 rad away through +-180, not 5.9 rad
  const YawPlanResult dut = PlanYaw(start, goal, UniformBspline(), o);
  ASSERT_TRUE(dut.ok);
  EXPECT_LT(dut.goal_reached_time_s, 0.4 / 0.9 + 0.06);
  EXPECT_NEAR(dut.yaw.UnwrappedYaw(dut.yaw.Duration()), start + 0.4, 1e-9);  // increasing yaw, no long way round
  EXPECT_NEAR(AngleDistance(dut.yaw.Yaw(dut.yaw.Duration()), goal), 0.0, 1e-9);
  for (double t = 0; t <= dut.yaw.Duration(); t += 0.05) {
    EXPECT_GT(std::abs(dut.yaw.Yaw(t)), kPi - 0.21);  // never swings through 0
  }
  ExpectRateLimited(dut.yaw, 0.9);
}

TEST(YawPlannerTest, AlongPathLooksAheadThenTurnsToTheGoalYawBeforeArrival) {
  // 20 m along +y in 20 s: heading +pi/2; goal yaw 0.
  const UniformBspline path = StraightLine(Vec3d(0, 0, 1), Vec3d(0, 20, 1), 20, 1.0);
  YawPlannerOptions o;
  o.mode = YawMode::kAlongPath;
  const YawPlanResult dut = PlanYaw(0.0, 0.0, path, o);
  ASSERT_TRUE(dut.ok);
  ExpectRateLimited(dut.yaw, 0.9);
  EXPECT_NEAR(dut.yaw.Yaw(path.Duration() / 2), kPi / 2, 1e-6);  // mid-flight: facing the travel direction
  EXPECT_NEAR(dut.yaw.Yaw(path.Duration()), 0.0, 1e-9);          // arrives with the goal yaw
  EXPECT_LE(dut.goal_reached_time_s, path.Duration() + 1e-9);
  EXPECT_NEAR(dut.yaw.Duration(), path.Duration(), o.sample_step_s);
}

TEST(YawPlannerTest, TowardsGoalIgnoresTheTravelDirection) {
  const UniformBspline path = StraightLine(Vec3d(0, 0, 1), Vec3d(0, 20, 1), 20, 1.0);
  YawPlannerOptions o;
  o.mode = YawMode::kTowardsGoal;
  const YawPlanResult dut = PlanYaw(0.5, -0.5, path, o);
  ASSERT_TRUE(dut.ok);
  EXPECT_NEAR(dut.yaw.Yaw(path.Duration() / 2), -0.5, 1e-9);
}

TEST(YawPlannerTest, RejectsBadOptionsAndAngles) {
  YawPlannerOptions o;
  o.max_yaw_rate_rad_s = 0.0;
  YawPlanResult dut = PlanYaw(0, 1, UniformBspline(), o);
  EXPECT_FALSE(dut.ok);
  EXPECT_NE(dut.message.find("max_yaw_rate_rad_s"), std::string::npos);
  dut = PlanYaw(std::nan(""), 1, UniformBspline(), YawPlannerOptions());
  EXPECT_FALSE(dut.ok);
}

}  // namespace
}  // namespace airhunt::planning
