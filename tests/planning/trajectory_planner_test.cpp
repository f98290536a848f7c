#include "airhunt/planning/trajectory_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "airhunt/planning/analytic_field.hpp"
#include "airhunt/planning/replan_monitor.hpp"

namespace airhunt::planning {
namespace {

struct World {
  AnalyticDistanceField field;
  std::unique_ptr<VoxelGridOccupancy> map;
};

World Clutter(std::uint64_t seed) {
  World w;
  ClutterFieldOptions o;
  o.keep_clear_points_xyz = {0, 0, 1.5, 10, 0, 1.5};
  Rng rng(seed);
  w.field = MakeClutterField(o, &rng);
  w.map = std::make_unique<VoxelGridOccupancy>(w.field, Aabb(Vec3d(-3, -6, 0), Vec3d(13, 6, 6)), 0.25, 0.7);
  return w;
}

TEST(TrajectoryPlannerTest, PlansThenReplansContinuouslyWhenAnObstacleAppears) {
  World w = Clutter(5);
  SimClock clock;
  const TrajectoryPlannerOptions options;
  TrajectoryRequest request;
  request.start.p_W = Vec3d(0, 0, 1.5);
  request.goal_W = Vec3d(10, 0, 1.5);
  request.goal_yaw_rad = 1.0;
  const PlannedTrajectory first = PlanTrajectory(request, *w.map, w.field, options, clock);
  ASSERT_TRUE(first.ok()) << first.message;
  EXPECT_FALSE(first.yaw.empty());
  EXPECT_NEAR(first.yaw.Yaw(first.yaw.Duration()), 1.0, 1e-9);

  // A pole appears on the remaining trajectory; the monitor sees it and the replan avoids it.
  const double t_now = 0.3 * first.position.Duration();
  const Vec3d ahead = first.position.Position(t_now + 1.5);
  AnalyticDistanceField updated = w.field;
  updated.AddCylinder(ahead.head<2>(), -1, 8, 0.15);
  const VoxelGridOccupancy updated_map(updated, Aabb(Vec3d(-3, -6, 0), Vec3d(13, 6, 6)), 0.25, 0.7);
  ReplanMonitorState state;
  HandlePlanSuccess(0.0, &state);
  ReplanTickInput tick;
  tick.now_s = t_now;
  tick.trajectory = &first.position;
  tick.trajectory_time_s = t_now;
  tick.latest_field = &updated;
  const ReplanDecision decision = DecideReplan(ReplanMonitorOptions(), tick, &state);
  ASSERT_TRUE(decision.replan);
  EXPECT_EQ(decision.reason, ReplanReason::kPredictedCollision);

  TrajectoryRequest replan = request;
  replan.start = first.position.StateAt(t_now);
  replan.start_yaw_rad = first.yaw.Yaw(t_now);
  replan.previous = &first.position;
  replan.previous_time_s = t_now;
  const PlannedTrajectory second = PlanTrajectory(replan, updated_map, updated, options, clock);
  ASSERT_TRUE(second.ok()) << second.message;
  // Either the warm start was pushed clear of the new pole, or the front end ran.
  EXPECT_TRUE(second.optimization.warm_started || second.search.ok()) << second.search.message;
  const KinematicState s0 = second.position.StateAt(0.0);
  EXPECT_LT((s0.p_W - replan.start.p_W).norm(), 1e-9);
  EXPECT_LT((s0.v_W - replan.start.v_W).norm(), 1e-9);
  EXPECT_LT((s0.a_W - replan.start.a_W).norm(), 1e-9);
  EXPECT_NEAR(AngleDistance(second.yaw.Yaw(0.0), replan.start_yaw_rad), 0.0, 1e-9);
  for (double t = 0; t <= second.position.Duration(); t += 0.01) {
    ASSERT_GE(updated.Distance(second.position.Position(t), nullptr), options.optimizer.safety_margin_m) << t;
  }
}

TEST(TrajectoryPlannerTest, WarmStartSkipsTheSearchWhenNothingChanged) {
  World w = Clutter(8);
  SimClock clock;
  const TrajectoryPlannerOptions options;
  TrajectoryRequest request;
  request.start.p_W = Vec3d(0, 0, 1.5);
  request.goal_W = Vec3d(10, 0, 1.5);
  const PlannedTrajectory first = PlanTrajectory(request, *w.map, w.field, options, clock);
  ASSERT_TRUE(first.ok()) << first.message;
  request.start = first.position.StateAt(2.0);
  request.previous = &first.position;
  request.previous_time_s = 2.0;
  const PlannedTrajectory second = PlanTrajectory(request, *w.map, w.field, options, clock);
  ASSERT_TRUE(second.ok()) << second.message;
  EXPECT_TRUE(second.optimization.warm_started);
  EXPECT_EQ(second.search.expansions, 0);
}

TEST(TrajectoryPlannerTest, NoPathIsAStatusNotACrash) {
  AnalyticDistanceField field;
  field.AddBox(Aabb(Vec3d(4, -10, -1), Vec3d(5, 10, 10)));  // wall filling the whole map section
  const VoxelGridOccupancy map(field, Aabb(Vec3d(-1, -5, 0), Vec3d(10, 5, 5)), 0.25, 0.5);
  SimClock clock;
  TrajectoryRequest request;
  request.start.p_W = Vec3d(0, 0, 2);
  request.goal_W = Vec3d(8, 0, 2);
  request.goal_directed = true;
  const PlannedTrajectory dut = PlanTrajectory(request, map, field, TrajectoryPlannerOptions(), clock);
  EXPECT_EQ(dut.status, PlanStatus::kNoPath);
  EXPECT_NE(dut.message.find("no_path"), std::string::npos) << dut.message;
}

// A wall between start and goal with a gap at y = 4: the legs through a via point beside the gap.
// A box in the way of (0, 0, 2) -> (11, 0, 2), and a request through `via`.
struct ViaWorld {
  AnalyticDistanceField field;
  VoxelGridOccupancy map;
  TrajectoryRequest request;
  ViaWorld(const Aabb& box, const Vec3d& via)
      : field([&] {
          AnalyticDistanceField f;
          f.AddBox(box);
          return f;
        }()),
        map(field, Aabb(Vec3d(-2, -6, 0), Vec3d(14, 8, 5)), 0.25, 0.5) {
    request.start.p_W = Vec3d(0, 0, 2);
    request.via_W = {via};
    request.goal_W = Vec3d(11, 0, 2);
  }
  PlannedTrajectory Plan() const {
    SimClock clock;
    return PlanTrajectory(request, map, field, TrajectoryPlannerOptions(), clock);
  }
};

TEST(TrajectoryPlannerTest, ViaPointsArePassedWithoutStopping) {
  const ViaWorld w(Aabb(Vec3d(5, -10, -1), Vec3d(6, 2, 10)), Vec3d(5.5, 4, 2));
  const TrajectoryRequest& request = w.request;
  const PlannedTrajectory dut = w.Plan();
  ASSERT_TRUE(dut.ok()) << dut.message;
  // The joined front-end path starts at the start, visits the via point once and ends at the goal.
  ASSERT_GE(dut.search.path_W.size(), 3u);
  EXPECT_LT((dut.search.path_W.front() - request.start.p_W).norm(), 1e-9);
  EXPECT_LT((dut.search.path_W.back() - request.goal_W).norm(), 1e-9);
  EXPECT_EQ(std::count_if(dut.search.path_W.begin(), dut.search.path_W.end(),
                          [&](const Vec3d& p) { return (p - request.via_W[0]).norm() < 1e-9; }),
            1);
  // The curve comes near the via point and is moving there (no stop), and rests at the goal.
  double closest = 1e9, speed_there = 0.0;
  for (double t = 0; t <= dut.position.Duration(); t += 0.01) {
    const double d = (dut.position.Position(t) - request.via_W[0]).norm();
    if (d < closest) {
      closest = d;
      speed_there = dut.position.Velocity(t).norm();
    }
  }
  EXPECT_LT(closest, 1.0);
  EXPECT_GT(speed_there, 0.5);
  const double end = dut.position.Duration();
  EXPECT_LT((dut.position.Position(end) - request.goal_W).norm(), 1e-6);
  EXPECT_LT(dut.position.Velocity(end).norm(), 1e-6);
}

TEST(TrajectoryPlannerTest, AViaRequestIsNotWarmStartedFromATrajectoryThatSkipsTheViaPoint) {
  ViaWorld w(Aabb(Vec3d(5, -10, -1), Vec3d(6, 2, 10)), Vec3d(5.5, 4, 2));
  w.request.via_W.clear();
  const PlannedTrajectory direct = w.Plan();  // to the same goal, around the wall, no via point
  ASSERT_TRUE(direct.ok()) << direct.message;
  w.request.via_W = {Vec3d(5.5, 5.5, 2)};
  w.request.previous = &direct.position;
  w.request.previous_time_s = 0.0;
  const PlannedTrajectory dut = w.Plan();
  ASSERT_TRUE(dut.ok()) << dut.message;
  EXPECT_FALSE(dut.optimization.warm_started);
  EXPECT_TRUE(dut.search.ok());
}

TEST(TrajectoryPlannerTest, ABlockedViaPointNamesItsLegAndBadViaPointsAreInvalid) {
  ViaWorld w(Aabb(Vec3d(4, -1, -1), Vec3d(6, 1, 10)), Vec3d(5, 0, 2));  // the via point inside the box
  PlannedTrajectory dut = w.Plan();
  EXPECT_EQ(dut.status, PlanStatus::kNoPath);
  EXPECT_NE(dut.message.find("leg 1 of 2"), std::string::npos) << dut.message;

  w.request.via_W = {Vec3d(5, std::nan(""), 2)};
  dut = w.Plan();
  EXPECT_EQ(dut.status, PlanStatus::kInvalidInput);
  EXPECT_NE(dut.message.find("via point 0"), std::string::npos) << dut.message;

  w.request.via_W = {Vec3d(3, 4, 2)};
  w.request.goal_directed = true;
  dut = w.Plan();
  EXPECT_EQ(dut.status, PlanStatus::kInvalidInput);
  EXPECT_NE(dut.message.find("via"), std::string::npos) << dut.message;
}

TEST(TrajectoryPlannerOptionsTest, NestedSectionsLoadFromYaml) {
  TrajectoryPlannerOptions o;
  ASSERT_TRUE(LoadOptionsFromYaml("optimizer:\n  max_velocity_m_s: 1.0\nyaw:\n  mode: towards_goal\n", "p.yaml", &o).ok());
  EXPECT_EQ(o.optimizer.max_velocity_m_s, 1.0);
  EXPECT_EQ(o.yaw.mode, YawMode::kTowardsGoal);
  o.search.max_expansions = 0;
  EXPECT_NE(o.Validate().find("search.max_expansions"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::planning
