#include "airhunt/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace airhunt::sim {
namespace {

// A 2 m × 2 m × 2 m box whose footprint is centred at the origin: x, y in [-1, 1], z in [0, 2].
world::SceneObject Target() {
  world::SceneObject t;
  t.instance_id = 7;
  t.p_W = Vec3d(0, 0, 0);
  t.size_m = Vec3d(2, 2, 2);
  return t;
}

MetricsInput Straight(double start_x, double stop_x, Termination how) {
  MetricsInput in;
  in.trajectory_W = {Vec3d(start_x, 0, 1), Vec3d(0.5 * (start_x + stop_x), 0, 1), Vec3d(stop_x, 0, 1)};
  in.termination = how;
  in.flight_time_s = 42.0;
  in.shortest_path_m = start_x - 1.0 - 5.0;  // to x = 6, i.e. 5 m from the face at x = 1
  return in;
}

TEST(MetricsTest, StopWithinThresholdOfTheTargetIsSuccessWithSplFromLengths) {
  // 100 m start, stops at x = 4 (3 m from the face): p = 96, l = 94.
  const auto m = ComputeMetrics(Straight(101, 4, Termination::kStopped), Target());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_TRUE(m->success);
  EXPECT_TRUE(m->oracle_success);
  EXPECT_EQ(m->failure, FailureReason::kSuccess);
  EXPECT_NEAR(m->path_length_m, 97.0, 1e-9);
  EXPECT_NEAR(m->dtg_m, 3.0, 1e-9);
  EXPECT_NEAR(m->spl, 95.0 / 97.0, 1e-9);
  EXPECT_DOUBLE_EQ(m->ft_s, 42.0);
}

TEST(MetricsTest, SplUsesTheLongerOfPathAndShortestPath) {
  // A shortest path longer than the flown one (a coarse estimate) caps SPL at 1.
  MetricsInput in = Straight(101, 4, Termination::kStopped);
  in.shortest_path_m = 200.0;
  const auto m = ComputeMetrics(in, Target());
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->spl, 1.0);
}

TEST(MetricsTest, PassingCloseThenStoppingFarIsOracleSuccessOnlyAndWrongObject) {
  // Flies from x = 50 through the target's neighbourhood (x = 3, 2 m away) back out to x = 30.
  MetricsInput in;
  in.trajectory_W = {Vec3d(50, 0, 1), Vec3d(3, 0, 1), Vec3d(30, 0, 1)};
  in.termination = Termination::kStopped;
  in.shortest_path_m = 44.0;
  const auto m = ComputeMetrics(in, Target());
  ASSERT_TRUE(m.ok());
  EXPECT_FALSE(m->success);
  EXPECT_TRUE(m->oracle_success);
  EXPECT_EQ(m->failure, FailureReason::kWrongObject);
  EXPECT_DOUBLE_EQ(m->spl, 0.0);
  EXPECT_NEAR(m->dtg_m, 29.0, 1e-9);
  EXPECT_NEAR(m->min_distance_m, 2.0, 1e-9);
}

TEST(MetricsTest, OracleSuccessSeesCloseApproachBetweenLoggedSamples) {
  // Samples at y = ±40 only; the segment between them crosses 3 m from the box.
  MetricsInput in;
  in.trajectory_W = {Vec3d(4, -40, 1), Vec3d(4, 40, 1)};
  in.termination = Termination::kTimeLimit;
  const auto m = ComputeMetrics(in, Target());
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->oracle_success);
  EXPECT_NEAR(m->min_distance_m, 3.0, 1e-9);
  EXPECT_EQ(m->failure, FailureReason::kTimeout);
}

TEST(MetricsTest, EndingNearTheTargetWithoutAStopIsNotSuccess) {
  for (const auto& [how, reason] : {std::pair{Termination::kCollision, FailureReason::kCollision},
                                   std::pair{Termination::kQueryBudget, FailureReason::kMaxSteps},
                                   std::pair{Termination::kTimeLimit, FailureReason::kTimeout}}) {
    const auto m = ComputeMetrics(Straight(101, 4, how), Target());
    ASSERT_TRUE(m.ok());
    EXPECT_FALSE(m->success) << FailureReasonName(reason);
    EXPECT_TRUE(m->oracle_success);
    EXPECT_EQ(m->failure, reason);
    EXPECT_DOUBLE_EQ(m->spl, 0.0);
  }
}

TEST(MetricsTest, DtgIsMeasuredToTheBoxAboveAndAtACorner) {
  MetricsInput in;
  in.trajectory_W = {Vec3d(4, 5, 2)};  // corner (1, 1): sqrt(9 + 16) = 5
  in.termination = Termination::kStopped;
  const auto m = ComputeMetrics(in, Target());
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->dtg_m, 5.0, 1e-9);
  EXPECT_TRUE(m->success);  // exactly on the threshold counts
  EXPECT_DOUBLE_EQ(m->spl, 1.0);  // l = p = 0
}

TEST(MetricsTest, BadInputIsRejectedWithTheFieldName) {
  MetricsInput empty;
  auto m = ComputeMetrics(empty, Target());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("trajectory is empty"), std::string::npos);
  MetricsInput in = Straight(101, 4, Termination::kStopped);
  in.shortest_path_m = -1.0;
  m = ComputeMetrics(in, Target());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("shortest_path_m = -1"), std::string::npos);
  MetricsOptions o;
  o.success_radius_m = 0.0;
  m = ComputeMetrics(Straight(101, 4, Termination::kStopped), Target(), o);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("success_radius_m = 0"), std::string::npos);
}

TEST(MetricsTest, FailureReasonNamesRoundTrip) {
  for (int i = 0; i < kFailureReasonCount; ++i) {
    const auto r = static_cast<FailureReason>(i);
    EXPECT_EQ(FailureReasonFromName(FailureReasonName(r)), r);
  }
  EXPECT_STREQ(FailureReasonName(FailureReason::kMaxSteps), "max_steps");
  EXPECT_FALSE(FailureReasonFromName("crash").has_value());
}

}  // namespace
}  // namespace airhunt::sim
