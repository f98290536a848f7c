#include "airhunt/planning/replan_monitor.hpp"

#include <gtest/gtest.h>

#include "airhunt/planning/analytic_field.hpp"

namespace airhunt::planning {
namespace {

// 10 m along +x at about 1 m/s.
UniformBspline Straight() {
  std::vector<Vec3d> q{Vec3d(0, 0, 1), Vec3d(0, 0, 1), Vec3d(0, 0, 1)};
  for (int i = 1; i < 20; ++i) q.emplace_back(i * 0.5, 0, 1);
  q.insert(q.end(), {Vec3d(10, 0, 1), Vec3d(10, 0, 1), Vec3d(10, 0, 1)});
  return UniformBspline(q, 3, 0.5);
}

TEST(PredictCollisionTest, CatchesAnObstacleThatAppearsAhead) {
  const UniformBspline traj = Straight();
  AnalyticDistanceField before;
  before.SetGround(0.0);
  const CollisionPrediction clear = PredictCollision(traj, 1.0, 3.0, before, 0.3, 0.05);
  EXPECT_FALSE(clear.collides);
  AnalyticDistanceField after = before;
  after.AddCylinder(Vec2d(3.0, 0.1), -1, 5, 0.15);  // a pole newly mapped 3 m ahead
  const CollisionPrediction hit = PredictCollision(traj, 1.0, 5.0, after, 0.3, 0.05);
  ASSERT_TRUE(hit.collides);
  EXPECT_LT(hit.distance_m, 0.3);
  EXPECT_NEAR(hit.p_W.x(), 3.0, 0.5);
  EXPECT_GT(hit.time_s, 1.0);
  // Outside the horizon it is not reported yet; behind the drone never.
  EXPECT_FALSE(PredictCollision(traj, 0.0, 0.5, after, 0.3, 0.05).collides);
  EXPECT_FALSE(PredictCollision(traj, traj.Duration() - 1.0, 3.0, after, 0.3, 0.05).collides);
}

TEST(DecideReplanTest, PredictedCollisionTriggersAnImmediateReplan) {
  const UniformBspline traj = Straight();
  AnalyticDistanceField field;
  field.AddCylinder(Vec2d(3.0, 0.0), -1, 5, 0.2);
  ReplanMonitorOptions o;
  ReplanMonitorState state;
  HandlePlanSuccess(10.0, &state);
  ReplanTickInput in;
  in.now_s = 10.05;  // well within min_replan_interval_s of the last replan
  in.trajectory = &traj;
  in.trajectory_time_s = 1.0;
  in.latest_field = &field;
  const ReplanDecision d = DecideReplan(o, in, &state);
  EXPECT_TRUE(d.replan);
  EXPECT_EQ(d.reason, ReplanReason::kPredictedCollision);
  EXPECT_TRUE(d.collision.collides);
}

TEST(DecideReplanTest, EventsTriggerReplansRateLimitedUnlessUrgent) {
  const UniformBspline traj = Straight();
  AnalyticDistanceField field;
  ReplanMonitorOptions o;
  o.min_replan_interval_s = 0.5;
  ReplanMonitorState state;
  HandlePlanSuccess(0.0, &state);
  ReplanTickInput in;
  in.trajectory = &traj;
  in.latest_field = &field;

  in.now_s = 0.1;
  in.trajectory_time_s = 0.1;
  EXPECT_FALSE(DecideReplan(o, in, &state).replan);  // nothing happened

  in.now_s = 0.2;
  in.events.new_frontiers_in_tour = true;
  EXPECT_FALSE(DecideReplan(o, in, &state).replan);  // too soon: kept pending
  EXPECT_TRUE(state.pending_new_frontiers);

  in.events = {};
  in.now_s = 0.6;
  ReplanDecision d = DecideReplan(o, in, &state);
  EXPECT_TRUE(d.replan);
  EXPECT_EQ(d.reason, ReplanReason::kNewFrontiers);
  EXPECT_FALSE(state.pending_new_frontiers);

  in.now_s = 0.7;
  in.events.value_map_changed_tour = true;
  EXPECT_FALSE(DecideReplan(o, in, &state).replan);
  in.events = {};
  in.now_s = 1.2;
  EXPECT_EQ(DecideReplan(o, in, &state).reason, ReplanReason::kTourChanged);

  in.now_s = 1.25;
  in.events.target_confirmed = true;  // urgent: no waiting
  EXPECT_EQ(DecideReplan(o, in, &state).reason, ReplanReason::kTargetConfirmed);

  in.events = {};
  in.now_s = 20.0;
  in.trajectory_time_s = traj.Duration();  // finished, goal still pending
  EXPECT_EQ(DecideReplan(o, in, &state).reason, ReplanReason::kNoTrajectory);
  in.goal_pending = false;
  EXPECT_FALSE(DecideReplan(o, in, &state).replan);
}

TEST(BackoffTest, RetriesWithGrowingDelaysAndTerminatesWithAVisibleStatus) {
  ReplanMonitorOptions o;
  o.initial_backoff_s = 0.2;
  o.backoff_factor = 2.0;
  o.max_backoff_s = 1.0;
  o.max_retries = 4;
  ReplanMonitorState state;
  KinematicState hover;
  hover.p_W = Vec3d(1, 1, 1);
  double now = 0.0;
  std::vector<double> delays;
  int attempts = 0;
  ReplanTickInput in;
  // The planner always fails. Tick at 10 Hz; the loop must end on its own.
  for (int tick = 0; tick < 1000 && state.mode != MonitorMode::kGaveUp; ++tick, now += 0.1) {
    in.now_s = now;
    const ReplanDecision d = DecideReplan(o, in, &state);
    if (!d.replan) continue;
    ++attempts;
    const FailureResponse r = HandlePlanFailure(o, now, hover, "no path", &state);
    EXPECT_FALSE(r.braking_trajectory.empty());
    if (!r.gave_up) delays.push_back(r.next_retry_time_s - now);
  }
  EXPECT_EQ(state.mode, MonitorMode::kGaveUp);
  EXPECT_EQ(attempts, o.max_retries + 1);
  ASSERT_EQ(delays.size(), 4u);
  EXPECT_NEAR(delays[0], 0.2, 1e-12);
  EXPECT_NEAR(delays[1], 0.4, 1e-12);
  EXPECT_NEAR(delays[2], 0.8, 1e-12);
  EXPECT_NEAR(delays[3], 1.0, 1e-12);  // capped
  EXPECT_EQ(state.status.code(), StatusCode::kInfeasible);
  EXPECT_NE(state.status.message().find("no path"), std::string::npos);
  // Giving up is sticky until the mission resets it.
  in.now_s = now + 100.0;
  in.events.new_frontiers_in_tour = true;
  EXPECT_FALSE(DecideReplan(o, in, &state).replan);
  ResetReplanMonitor(&state);
  EXPECT_EQ(state.mode, MonitorMode::kFollowing);
  EXPECT_TRUE(DecideReplan(o, in, &state).replan);
}

TEST(BackoffTest, SuccessResetsTheFailureCount) {
  ReplanMonitorOptions o;
  ReplanMonitorState state;
  (void)HandlePlanFailure(o, 0.0, KinematicState(), "x", &state);
  (void)HandlePlanFailure(o, 1.0, KinematicState(), "x", &state);
  EXPECT_EQ(state.consecutive_failures, 2);
  HandlePlanSuccess(2.0, &state);
  EXPECT_EQ(state.consecutive_failures, 0);
  EXPECT_EQ(state.mode, MonitorMode::kFollowing);
  EXPECT_TRUE(state.status.ok());
}

TEST(BrakingTrajectoryTest, StopsWithinTheDecelerationAndIsContinuous) {
  KinematicState s;
  s.p_W = Vec3d(0, 0, 2);
  s.v_W = Vec3d(1.8, -0.6, 0.1);
  s.a_W = Vec3d(0.5, 0.2, 0.0);
  const double decel = 0.9 * 1.5;
  const UniformBspline dut = MakeBrakingTrajectory(s, decel, 0.1);
  const KinematicState s0 = dut.StateAt(0.0);
  EXPECT_LT((s0.p_W - s.p_W).norm(), 1e-12);
  EXPECT_LT((s0.v_W - s.v_W).norm(), 1e-12);
  EXPECT_LT((s0.a_W - s.a_W).norm(), 1e-12);
  const double a_allowed = std::max(decel, s.a_W.norm());
  for (double t = 0; t <= dut.Duration(); t += 0.01) EXPECT_LE(dut.Acceleration(t).norm(), a_allowed + 1e-9);
  const KinematicState end = dut.StateAt(dut.Duration());
  EXPECT_LT(end.v_W.norm(), 1e-12);
  EXPECT_LT(end.a_W.norm(), 1e-12);
  // Stopping distance of about v^2 / (2 a): no long drift.
  const double speed = s.v_W.norm();
  EXPECT_LT((end.p_W - s.p_W).norm(), speed * speed / (2 * decel) + 0.5);
  EXPECT_LT(dut.Duration(), speed / decel + 1.0);
  EXPECT_THROW((void)MakeBrakingTrajectory(s, 0.0, 0.1), std::invalid_argument);
}

TEST(ReplanMonitorOptionsTest, ValidateNamesTheField) {
  ReplanMonitorOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.backoff_factor = 0.5;
  EXPECT_NE(o.Validate().find("backoff_factor = 0.5: must be >= 1"), std::string::npos);
  ReplanMonitorState state;
  EXPECT_THROW((void)DecideReplan(o, ReplanTickInput(), &state), std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::planning
