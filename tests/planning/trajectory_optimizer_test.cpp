#include "airhunt/planning/trajectory_optimizer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/planning/analytic_field.hpp"
#include "airhunt/planning/path_search.hpp"

namespace airhunt::planning {
namespace {

const Vec3d kStart(0, 0, 1.5);
const Vec3d kGoal(10, 0, 1.5);

// A hand-placed obstacle course between start and goal: thin poles (0.1-0.2 m), trees (trunk
// 0.3-0.5 m with a crown), a box, and the ground.
AnalyticDistanceField PolesAndTrees() {
  AnalyticDistanceField f;
  f.SetGround(0.0);
  f.AddCylinder(Vec2d(2.0, 0.1), -1, 8, 0.1);
  f.AddCylinder(Vec2d(2.5, -1.2), -1, 8, 0.15);
  f.AddCylinder(Vec2d(3.0, 1.3), -1, 8, 0.1);
  f.AddCylinder(Vec2d(6.0, -0.3), -1, 8, 0.2);
  f.AddCylinder(Vec2d(7.0, 1.0), -1, 8, 0.1);
  f.AddCylinder(Vec2d(8.0, -1.0), -1, 8, 0.12);
  f.AddCylinder(Vec2d(4.5, 0.4), -1, 2.8, 0.4);  // tree trunk
  f.AddSphere(Vec3d(4.5, 0.4, 3.4), 1.0);        // crown
  f.AddCylinder(Vec2d(5.5, -2.0), -1, 2.5, 0.3);
  f.AddSphere(Vec3d(5.5, -2.0, 3.2), 1.2);
  f.AddBox(Aabb(Vec3d(7.5, 1.8, -1), Vec3d(8.5, 3.0, 2.0)));
  return f;
}

PathSearchResult FrontEnd(const DistanceField& field, const Vec3d& start, const Vec3d& goal) {
  const VoxelGridOccupancy map(field, Aabb(Vec3d(-3, -6, 0), Vec3d(13, 6, 6)), 0.25, 0.7);
  SimClock clock;
  return SearchPath(map, start, goal, PathSearchOptions(), clock);
}

struct Sampled {
  double min_clearance_m = 1e9;
  double max_speed_m_s = 0;
  double max_acceleration_m_s2 = 0;
};

// Independent dense sampling (not the optimiser's own check).
Sampled SampleDensely(const UniformBspline& traj, const DistanceField& field) {
  Sampled s;
  for (double t = 0; t <= traj.Duration(); t += 0.005) {
    s.min_clearance_m = std::min(s.min_clearance_m, field.Distance(traj.Position(t), nullptr));
    s.max_speed_m_s = std::max(s.max_speed_m_s, traj.Velocity(t).norm());
    s.max_acceleration_m_s2 = std::max(s.max_acceleration_m_s2, traj.Acceleration(t).norm());
  }
  return s;
}

TEST(TrajectoryOptimizerTest, ClearsThinPolesAndTreesByTheSafetyMargin) {
  const AnalyticDistanceField field = PolesAndTrees();
  const PathSearchResult path = FrontEnd(field, kStart, kGoal);
  ASSERT_TRUE(path.ok()) << path.message;
  TrajectoryProblem problem;
  problem.start.p_W = kStart;
  problem.goal_W = kGoal;
  problem.guide_path_W = path.path_W;
  const TrajectoryOptimizerOptions options;
  SimClock clock;
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, options, clock);
  ASSERT_TRUE(dut.ok()) << dut.message;
  const Sampled s = SampleDensely(dut.trajectory, field);
  EXPECT_GE(s.min_clearance_m, options.safety_margin_m);
  EXPECT_LE(s.max_speed_m_s, options.max_velocity_m_s * 1.03);
  EXPECT_LE(s.max_acceleration_m_s2, options.max_acceleration_m_s2 * 1.03);
  EXPECT_LT((dut.trajectory.Position(dut.trajectory.Duration()) - kGoal).norm(), 1e-9);
  EXPECT_LT(dut.trajectory.Velocity(dut.trajectory.Duration()).norm(), 1e-9);
  EXPECT_GT(dut.iterations, 0);
  EXPECT_LE(dut.final_cost, dut.initial_cost);
}

TEST(TrajectoryOptimizerTest, SampledVelocityAndAccelerationStayWithinLimitsInRandomClutter) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ClutterFieldOptions clutter;
    clutter.keep_clear_points_xyz = {kStart.x(), kStart.y(), kStart.z(), kGoal.x(), kGoal.y(), kGoal.z()};
    Rng rng(seed);
    const AnalyticDistanceField field = MakeClutterField(clutter, &rng);
    const PathSearchResult path = FrontEnd(field, kStart, kGoal);
    ASSERT_TRUE(path.ok()) << "seed " << seed << ": " << path.message;
    TrajectoryProblem problem;
    problem.start.p_W = kStart;
    problem.start.v_W = Vec3d(0.8, 0.5, 0.0);  // moving already
    problem.goal_W = kGoal;
    problem.guide_path_W = path.path_W;
    TrajectoryOptimizerOptions options;
    options.max_velocity_m_s = 1.5;
    options.max_acceleration_m_s2 = 1.0;
    SimClock clock;
    const TrajectoryResult dut = OptimizeTrajectory(problem, field, options, clock);
    ASSERT_TRUE(dut.ok()) << "seed " << seed << ": " << dut.message;
    const Sampled s = SampleDensely(dut.trajectory, field);
    EXPECT_LE(s.max_speed_m_s, 1.5 * 1.03) << "seed " << seed;
    EXPECT_LE(s.max_acceleration_m_s2, 1.0 * 1.03) << "seed " << seed;
    EXPECT_GE(s.min_clearance_m, options.safety_margin_m) << "seed " << seed;
  }
}

TEST(TrajectoryOptimizerTest, ReplanStartsExactlyInTheFlownState) {
  const AnalyticDistanceField field = PolesAndTrees();
  const PathSearchResult path = FrontEnd(field, kStart, kGoal);
  ASSERT_TRUE(path.ok());
  TrajectoryProblem first;
  first.start.p_W = kStart;
  first.goal_W = kGoal;
  first.guide_path_W = path.path_W;
  SimClock clock;
  const TrajectoryOptimizerOptions options;
  const TrajectoryResult old = OptimizeTrajectory(first, field, options, clock);
  ASSERT_TRUE(old.ok()) << old.message;
  const double t_replan = 0.37 * old.trajectory.Duration();
  const KinematicState at = old.trajectory.StateAt(t_replan);

  // (a) New goal, guide path from the front end.
  const Vec3d new_goal(9.5, 4, 2.5);
  const PathSearchResult path2 = FrontEnd(field, at.p_W, new_goal);
  ASSERT_TRUE(path2.ok()) << path2.message;
  TrajectoryProblem second;
  second.start = at;
  second.goal_W = new_goal;
  second.guide_path_W = path2.path_W;
  const TrajectoryResult fresh = OptimizeTrajectory(second, field, options, clock);
  ASSERT_TRUE(fresh.ok()) << fresh.message;
  EXPECT_FALSE(fresh.warm_started);

  // (b) Same goal, warm start from the flown trajectory.
  TrajectoryProblem third;
  third.start = at;
  third.goal_W = kGoal;
  third.warm_start = &old.trajectory;
  third.warm_start_time_s = t_replan;
  const TrajectoryResult warm = OptimizeTrajectory(third, field, options, clock);
  ASSERT_TRUE(warm.ok()) << warm.message;
  EXPECT_TRUE(warm.warm_started);

  for (const TrajectoryResult* r : {&fresh, &warm}) {
    const KinematicState s = r->trajectory.StateAt(0.0);
    EXPECT_LT((s.p_W - at.p_W).norm(), 1e-9);
    EXPECT_LT((s.v_W - at.v_W).norm(), 1e-9);
    EXPECT_LT((s.a_W - at.a_W).norm(), 1e-9);
  }
}

TEST(TrajectoryOptimizerTest, StretchesTimeWhenTheInitialAllocationIsTooFast) {
  AnalyticDistanceField field;
  field.SetGround(-10.0);
  TrajectoryProblem problem;
  problem.start.p_W = Vec3d(0, 0, 0);
  problem.start.v_W = Vec3d(0, 1.8, 0);  // fast, sideways to a 3 m goal: a tight U-turn
  problem.goal_W = Vec3d(3, 0, 0);
  TrajectoryOptimizerOptions options;
  options.initial_speed_fraction = 1.0;
  options.initial_acceleration_fraction = 1.0;
  options.feasibility_weight = 0.01;  // weak penalties: only the time re-allocation can fix it
  SimClock clock;
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, options, clock);
  ASSERT_TRUE(dut.ok()) << dut.message;
  EXPECT_GE(dut.time_reallocations, 1);
  const Sampled s = SampleDensely(dut.trajectory, field);
  EXPECT_LE(s.max_speed_m_s, options.max_velocity_m_s * 1.03);
  EXPECT_LE(s.max_acceleration_m_s2, options.max_acceleration_m_s2 * 1.03);
}

TEST(TrajectoryOptimizerTest, ReportsUnsafeWhenTheGoalIsInsideTheMargin) {
  AnalyticDistanceField field;
  field.AddCylinder(Vec2d(5, 0), -1, 5, 0.2);
  TrajectoryProblem problem;
  problem.start.p_W = Vec3d(0, 0, 1);
  problem.goal_W = Vec3d(5, 0.45, 1);  // 0.25 m from the pole surface, margin 0.5 m
  SimClock clock;
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, TrajectoryOptimizerOptions(), clock);
  EXPECT_EQ(dut.status, TrajectoryStatus::kUnsafe);
  EXPECT_NE(dut.message.find("safety_margin_m"), std::string::npos);
  EXPECT_FALSE(dut.trajectory.empty());  // the best attempt is still returned
}

TEST(TrajectoryOptimizerTest, AStartInsideTheMarginMayEscapeButNotGoDeeper) {
  AnalyticDistanceField field;
  field.AddCylinder(Vec2d(0, 0), -1, 5, 0.2);
  TrajectoryProblem problem;
  problem.start.p_W = Vec3d(0.5, 0, 1);  // 0.3 m from the pole surface, margin 0.5 m
  problem.goal_W = Vec3d(6, 0, 1);       // away from the pole
  SimClock clock;
  const TrajectoryOptimizerOptions options;
  const TrajectoryResult away = OptimizeTrajectory(problem, field, options, clock);
  ASSERT_TRUE(away.ok()) << away.message;
  double escape = -1;
  for (double t = 0; t <= away.trajectory.Duration(); t += 0.005) {
    const double d = field.Distance(away.trajectory.Position(t), nullptr);
    EXPECT_GE(d, 0.3 - options.start_escape_slack_m);
    if (escape < 0 && d >= options.safety_margin_m) escape = t;
    if (escape >= 0) {
      EXPECT_GE(d, options.safety_margin_m - 1e-3) << t;  // sampled more finely than the check
    }
  }
  EXPECT_GE(escape, 0.0);
  EXPECT_LE(escape, options.start_escape_time_s + 0.05);
  // A start moving fast into the pole cannot escape without coming closer: unsafe.
  problem.start.v_W = Vec3d(-1.5, 0, 0);
  const TrajectoryResult into = OptimizeTrajectory(problem, field, options, clock);
  EXPECT_EQ(into.status, TrajectoryStatus::kUnsafe);
  EXPECT_NE(into.message.find("start is 0.300 m from an obstacle"), std::string::npos) << into.message;
}

TEST(TrajectoryOptimizerTest, HoverAtTheGoalIsATrivialTrajectory) {
  AnalyticDistanceField field;
  TrajectoryProblem problem;
  problem.start.p_W = Vec3d(1, 2, 3);
  problem.goal_W = Vec3d(1, 2, 3);
  SimClock clock;
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, TrajectoryOptimizerOptions(), clock);
  ASSERT_TRUE(dut.ok()) << dut.message;
  EXPECT_LT(dut.max_speed_m_s, 1e-9);
}

TEST(TrajectoryOptimizerTest, InvalidInputIsReportedWithTheValue) {
  AnalyticDistanceField field;
  TrajectoryProblem problem;
  problem.goal_W = Vec3d(1, 0, 0);
  TrajectoryOptimizerOptions options;
  options.max_velocity_m_s = -2.0;
  SimClock clock;
  TrajectoryResult dut = OptimizeTrajectory(problem, field, options, clock);
  EXPECT_EQ(dut.status, TrajectoryStatus::kInvalidInput);
  EXPECT_NE(dut.message.find("max_velocity_m_s = -2: must be > 0"), std::string::npos) << dut.message;
  problem.start.v_W = Vec3d(std::nan(""), 0, 0);
  dut = OptimizeTrajectory(problem, field, TrajectoryOptimizerOptions(), clock);
  EXPECT_EQ(dut.status, TrajectoryStatus::kInvalidInput);
}

TEST(TrajectoryOptimizerTest, TimingsComeFromTheInjectedClock) {
  AnalyticDistanceField field;
  TrajectoryProblem problem;
  problem.goal_W = Vec3d(4, 0, 0);
  SimClock clock(100.0);  // never advances: all timings must be exactly zero
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, TrajectoryOptimizerOptions(), clock);
  ASSERT_TRUE(dut.ok());
  EXPECT_EQ(dut.total_time_s, 0.0);
  EXPECT_EQ(dut.optimize_time_s, 0.0);
}

// Every reading moves time forward by 1 ms, so a budget runs out after a known number of reads.
class SteppingClock final : public Clock {
 public:
  [[nodiscard]] double NowSeconds() const override { return t_s_ += 0.001; }

 private:
  mutable double t_s_ = 0.0;
};

TEST(TrajectoryOptimizerTest, StopsAtTheTimeBudget) {
  const AnalyticDistanceField field = PolesAndTrees();
  const PathSearchResult path = FrontEnd(field, kStart, kGoal);
  ASSERT_TRUE(path.ok());
  TrajectoryProblem problem;
  problem.start.p_W = kStart;
  problem.goal_W = kGoal;
  problem.guide_path_W = path.path_W;
  TrajectoryOptimizerOptions options;
  options.time_budget_s = 0.010;
  SteppingClock clock;
  const TrajectoryResult dut = OptimizeTrajectory(problem, field, options, clock);
  EXPECT_LE(dut.iterations, 12);  // about one clock read per objective evaluation
  if (dut.ok()) {
    EXPECT_NE(dut.message.find("time budget"), std::string::npos);
  } else {
    EXPECT_EQ(dut.status, TrajectoryStatus::kTimeout);
  }
}

TEST(TrajectoryOptimizerOptionsTest, RoundTripsThroughYaml) {
  TrajectoryOptimizerOptions o;
  o.safety_margin_m = 0.8;
  o.smoothness = SmoothnessCost::kAcceleration;
  const std::string yaml = DumpOptionsToYaml(o);
  TrajectoryOptimizerOptions back;
  ASSERT_TRUE(LoadOptionsFromYaml(yaml, "dump.yaml", &back).ok());
  EXPECT_EQ(back.safety_margin_m, 0.8);
  EXPECT_EQ(back.smoothness, SmoothnessCost::kAcceleration);
  EXPECT_EQ(HashOptions(o), HashOptions(back));
  EXPECT_FALSE(LoadOptionsFromYaml("no_such_key: 1\n", "x.yaml", &back).ok());
}

}  // namespace
}  // namespace airhunt::planning
