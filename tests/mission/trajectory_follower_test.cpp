#include "airhunt/mission/trajectory_follower.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace airhunt::mission {
namespace {

using planning::KinematicState;
using planning::PlannedTrajectory;
using planning::TrajectoryRequest;

// A straight 2.5 s trajectory from `from` along +x (degree 3, knot span 0.5 s).
PlannedTrajectory Straight(const Vec3d& from, double length_m = 5.0) {
  std::vector<Vec3d> q;
  for (int i = 0; i < 8; ++i) q.push_back(from + Vec3d(length_m * i / 7.0, 0.0, 0.0));
  PlannedTrajectory t;
  t.status = planning::PlanStatus::kOk;
  t.position = planning::UniformBspline(std::move(q), 3, 0.5);
  return t;
}

PlannedTrajectory Failed() {
  PlannedTrajectory t;
  t.status = planning::PlanStatus::kNoPath;
  t.message = "no path";
  return t;
}

struct FakePlanner {
  std::vector<TrajectoryRequest> requests;
  bool fail = false;
  TrajectoryFollower::PlanFn Fn() {
    return [this](const TrajectoryRequest& r) {
      requests.push_back(r);
      return fail ? Failed() : Straight(r.start.p_W);
    };
  }
};

const PoseYaw kGoal{Vec3d(20.0, 0.0, 5.0), 0.0};

TEST(TrajectoryFollower, AnOnwardViewpointIsPlannedThroughTheGoalAndFallsBackToTheGoal) {
  const PoseYaw onward{Vec3d(25.0, 3.0, 5.0), 1.2};
  const KinematicState drone{Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()};
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{Vec3d(0, 0, 5), 0.0});
  ASSERT_TRUE(dut.PlanTo(0.0, drone, 0.0, kGoal, false, onward).ok);
  ASSERT_EQ(planner.requests.size(), 1u);
  EXPECT_EQ(planner.requests[0].goal_W, onward.p_W);
  EXPECT_EQ(planner.requests[0].goal_yaw_rad, onward.yaw_rad);
  ASSERT_EQ(planner.requests[0].via_W.size(), 1u);
  EXPECT_EQ(planner.requests[0].via_W[0], kGoal.p_W);
  EXPECT_TRUE(dut.passes_through());
  // A plan without an onward viewpoint stops at the goal.
  ASSERT_TRUE(dut.PlanTo(1.0, drone, 0.0, kGoal, false).ok);
  EXPECT_EQ(planner.requests.back().goal_W, kGoal.p_W);
  EXPECT_TRUE(planner.requests.back().via_W.empty());
  EXPECT_FALSE(dut.passes_through());
  // Navigation (goal-directed) never passes through.
  ASSERT_TRUE(dut.PlanTo(2.0, drone, 0.0, kGoal, true, onward).ok);
  EXPECT_EQ(planner.requests.back().goal_W, kGoal.p_W);
  EXPECT_TRUE(planner.requests.back().via_W.empty());
  EXPECT_FALSE(dut.passes_through());

  // When the plan through the goal fails, the goal itself is planned in the same call.
  std::vector<TrajectoryRequest> seen;
  TrajectoryFollower fallback(
      {},
      [&seen](const TrajectoryRequest& r) {
        seen.push_back(r);
        return r.via_W.empty() ? Straight(r.start.p_W) : Failed();
      },
      PoseYaw{Vec3d(0, 0, 5), 0.0});
  const PlanOutcome out = fallback.PlanTo(0.0, drone, 0.0, kGoal, false, onward);
  EXPECT_TRUE(out.ok);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1].goal_W, kGoal.p_W);
  EXPECT_TRUE(seen[1].via_W.empty());
  EXPECT_FALSE(fallback.passes_through());
  EXPECT_EQ(fallback.monitor().consecutive_failures, 0);
}

TEST(TrajectoryFollower, HoldsWithoutATrajectoryAndFollowsOneAfterAPlan) {
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{Vec3d(1, 2, 3), 0.5});
  EXPECT_EQ(dut.Track(0.0, 0.0).p_W, Vec3d(1, 2, 3));
  ASSERT_TRUE(dut.PlanTo(1.0, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false).ok);
  EXPECT_TRUE(dut.has_trajectory());
  const planning::UniformBspline& flown = dut.trajectory().position;
  EXPECT_EQ(dut.Track(1.0, 0.0).p_W, flown.Position(0.0));  // trajectory time 0 at the plan
  EXPECT_EQ(dut.Track(2.0, 0.0).v_W, flown.Velocity(1.0));
  EXPECT_FALSE(dut.TrajectoryFinished(3.0));
  EXPECT_EQ(dut.hold().p_W, Vec3d(1, 2, 3));
  // Once it has ended, its end is the hold pose.
  EXPECT_EQ(dut.Track(10.0, 0.0).p_W, flown.Position(flown.Duration()));
  EXPECT_TRUE(dut.TrajectoryFinished(10.0));
  EXPECT_EQ(dut.hold().p_W, flown.Position(flown.Duration()));
}

// The controller may overshoot the planner's limits; a start beyond them makes every plan
// infeasible, so the request's start is clipped to 0.98 v_max and 0.9 a_max.
TEST(TrajectoryFollower, ClipsTheStartStateToJustInsideThePlannersLimits) {
  FakePlanner planner;
  TrajectoryFollowerOptions o;
  o.max_velocity_m_s = 2.0;
  o.max_acceleration_m_s2 = 1.5;
  TrajectoryFollower dut(o, planner.Fn(), PoseYaw{});
  (void)dut.PlanTo(0.0, {Vec3d::Zero(), Vec3d(3.0, 0.0, 0.0), Vec3d(0.0, 2.0, 0.0)}, 0.0, kGoal, false);
  ASSERT_EQ(planner.requests.size(), 1u);
  EXPECT_NEAR(planner.requests[0].start.v_W.norm(), 0.98 * 2.0, 1e-12);
  EXPECT_NEAR(planner.requests[0].start.a_W.norm(), 0.9 * 1.5, 1e-12);
  EXPECT_EQ(planner.requests[0].previous, nullptr);
}

TEST(TrajectoryFollower, ReplansFromTheFlownTrajectoryWhenTheDroneIsOnIt) {
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{});
  (void)dut.PlanTo(0.0, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false);
  const Vec3d on_it = dut.trajectory().position.Position(1.0);
  (void)dut.PlanTo(1.0, {on_it + Vec3d(0.0, 0.2, 0.0), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false);
  ASSERT_EQ(planner.requests.size(), 2u);
  EXPECT_NE(planner.requests[1].previous, nullptr);  // warm start from the flown trajectory
  EXPECT_NEAR((planner.requests[1].start.p_W - on_it).norm(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(planner.requests[1].previous_time_s, 1.0);
  // Off it (1 m away): from the drone's own state.
  const Vec3d off = dut.trajectory().position.Position(0.5) + Vec3d(0.0, 1.0, 0.0);
  (void)dut.PlanTo(1.5, {off, Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false);
  EXPECT_EQ(planner.requests[2].previous, nullptr);
  EXPECT_EQ(planner.requests[2].start.p_W, off);
}

// A failed plan never leaves the drone flying the old trajectory blind: it brakes and holds
// where it is; max_retries failures in a row give up (the caller picks another goal).
TEST(TrajectoryFollower, AFailedPlanBrakesHoldsAndGivesUpAfterMaxRetries) {
  FakePlanner planner;
  planner.fail = true;
  TrajectoryFollowerOptions o;
  o.replan.max_retries = 2;
  TrajectoryFollower dut(o, planner.Fn(), PoseYaw{});
  const KinematicState moving{Vec3d(4, 0, 5), Vec3d(1.5, 0, 0), Vec3d::Zero()};
  PlanOutcome out = dut.PlanTo(0.0, moving, 0.3, kGoal, false);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.message, "no path");
  EXPECT_FALSE(out.gave_up);
  EXPECT_TRUE(dut.has_trajectory());  // the braking trajectory
  EXPECT_EQ(dut.hold().p_W, moving.p_W);
  EXPECT_EQ(dut.hold().yaw_rad, 0.3);
  EXPECT_NEAR(dut.trajectory().position.Velocity(0.0).x(), 1.5, 1e-6);
  EXPECT_LT(dut.trajectory().position.Velocity(dut.trajectory().position.Duration()).norm(), 1e-6);
  out = dut.PlanTo(1.0, moving, 0.3, kGoal, false);
  EXPECT_FALSE(dut.gave_up());
  out = dut.PlanTo(2.0, moving, 0.3, kGoal, false);  // the third failure in a row: beyond max_retries
  EXPECT_TRUE(out.gave_up);
  EXPECT_TRUE(dut.gave_up());
  dut.ResetReplanMonitor();
  EXPECT_FALSE(dut.gave_up());
}

TEST(TrajectoryFollower, ANewGoalReplansAtOnceUnlessBackingOffAfterAFailure) {
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{});
  ASSERT_TRUE(dut.PlanTo(0.0, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false).ok);
  EXPECT_TRUE(dut.ShouldReplan(0.1, Vec3d(0, 0, 5), kGoal.p_W, /*goal_changed=*/true, false, nullptr));
  planner.fail = true;
  (void)dut.PlanTo(0.2, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false);
  ASSERT_EQ(dut.monitor().mode, planning::MonitorMode::kBackingOff);
  EXPECT_FALSE(dut.ShouldReplan(0.25, Vec3d(0, 0, 5), kGoal.p_W, /*goal_changed=*/true, false, nullptr));
}

// While a trajectory runs and nothing happened, the drone keeps flying it; once it has ended
// with the goal still pending, it is planned again at once (planning::DecideReplan's
// kNoTrajectory: goal_pending is always true while the mission has a goal).
TEST(TrajectoryFollower, NoReplanWhileFollowingAndOneAsSoonAsTheTrajectoryEnded) {
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{});
  ASSERT_TRUE(dut.PlanTo(0.0, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false).ok);
  const double end = dut.trajectory().position.Duration();  // 2.5 s
  EXPECT_FALSE(dut.ShouldReplan(1.0, dut.trajectory().position.Position(1.0), kGoal.p_W, false, false, nullptr));
  EXPECT_TRUE(dut.ShouldReplan(end + 0.1, dut.trajectory().position.Position(end), kGoal.p_W, false, false, nullptr));
}

TEST(TrajectoryFollower, PauseMakesTheTrajectoryWaitWithTheDrone) {
  FakePlanner planner;
  TrajectoryFollower dut({}, planner.Fn(), PoseYaw{});
  ASSERT_TRUE(dut.PlanTo(0.0, {Vec3d(0, 0, 5), Vec3d::Zero(), Vec3d::Zero()}, 0.0, kGoal, false).ok);
  const Vec3d at_1s = dut.Track(1.0, 0.0).p_W;
  dut.Pause(0.5);
  EXPECT_EQ(dut.Track(1.5, 0.0).p_W, at_1s);
  EXPECT_DOUBLE_EQ(dut.TrajectoryTime(1.5), 1.0);
}

TEST(TrajectoryFollowerOptions, ValidateNamesTheBadField) {
  TrajectoryFollowerOptions o;
  o.start_velocity_fraction = 1.5;
  EXPECT_NE(o.Validate().find("start_velocity_fraction = 1.5"), std::string::npos) << o.Validate();
  EXPECT_THROW(TrajectoryFollower(o, [](const TrajectoryRequest&) { return Failed(); }, PoseYaw{}), std::invalid_argument);
  EXPECT_THROW(TrajectoryFollower({}, nullptr, PoseYaw{}), std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::mission
