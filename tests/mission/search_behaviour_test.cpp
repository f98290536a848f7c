#include "airhunt/mission/search_behaviour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace airhunt::mission {
namespace {

planning::Viewpoint At(double x, double y, double yaw = 0.0) {
  planning::Viewpoint v;
  v.pose_W = PoseYaw{Vec3d(x, y, 5.0), yaw};
  return v;
}

const Vec3d kFar(100.0, 100.0, 5.0);  // a drone position far from every viewpoint

TEST(SearchBehaviour, TheGoalIsTheRoutesFirstViewpointNotVisitedBefore) {
  SearchBehaviour dut({});
  const std::vector<planning::Viewpoint> route{At(10, 0), At(20, 0)};
  ASSERT_TRUE(dut.SelectionDue(0.0, kFar, false));  // no goal yet
  EXPECT_EQ(dut.Select(0.0, route), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.goal()->p_W, route[0].pose_W.p_W);
  // Reached (within 1.5 m): banned, and a selection is due at once.
  ASSERT_TRUE(dut.SelectionDue(0.1, Vec3d(10.5, 0.5, 5.0), false));
  EXPECT_EQ(dut.Select(0.1, route), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.goal()->p_W, route[1].pose_W.p_W);
  // A route whose head moved by less than the reached distance still counts as visited.
  const std::vector<planning::Viewpoint> moved{At(10.8, 0.6), At(20, 0)};
  (void)dut.SelectionDue(3.0, kFar, false);
  EXPECT_EQ(dut.Select(3.0, moved), SelectionStatus::kKept);
  EXPECT_EQ(dut.goal()->p_W, route[1].pose_W.p_W);
}

TEST(SearchBehaviour, AGoalThePlannerGaveUpOnIsNeverChosenAgain) {
  SearchBehaviour dut({});
  const std::vector<planning::Viewpoint> route{At(10, 0), At(20, 0)};
  (void)dut.SelectionDue(0.0, kFar, false);
  (void)dut.Select(0.0, route);
  ASSERT_TRUE(dut.SelectionDue(0.1, kFar, /*gave_up=*/true));
  EXPECT_EQ(dut.Select(0.1, route), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.goal()->p_W, route[1].pose_W.p_W);
  dut.OnGoalUnreachable();  // the trajectory planner failed on it too
  EXPECT_FALSE(dut.goal().has_value());
  EXPECT_EQ(dut.banned().size(), 2u);
  (void)dut.SelectionDue(0.2, kFar, false);
  EXPECT_EQ(dut.Select(0.2, route), SelectionStatus::kNoViewpoint);
}

TEST(SearchBehaviour, SelectsAgainPeriodicallyAndSoonAfterNewValues) {
  SearchOptions o;
  o.replan_period_s = 2.0;
  o.value_change_min_interval_s = 0.5;
  SearchBehaviour dut(o);
  const std::vector<planning::Viewpoint> route{At(10, 0)};
  (void)dut.SelectionDue(1.0, kFar, false);
  (void)dut.Select(1.0, route);
  EXPECT_FALSE(dut.SelectionDue(2.9, kFar, false));
  EXPECT_TRUE(dut.SelectionDue(3.0, kFar, false));
  (void)dut.Select(3.0, route);
  dut.OnValuesChanged();
  EXPECT_FALSE(dut.SelectionDue(3.4, kFar, false));
  EXPECT_TRUE(dut.SelectionDue(3.5, kFar, false));
  (void)dut.Select(3.5, route);
  EXPECT_FALSE(dut.SelectionDue(4.0, kFar, false));  // the change was served
}

TEST(SearchBehaviour, AGoalThatOnlyJittersIsKept) {
  SearchBehaviour dut({});
  (void)dut.SelectionDue(0.0, kFar, false);
  (void)dut.Select(0.0, std::vector<planning::Viewpoint>{At(10, 0, 0.0)});
  EXPECT_EQ(dut.Select(2.0, std::vector<planning::Viewpoint>{At(10.4, 0, 0.25)}), SelectionStatus::kKept);
  EXPECT_EQ(dut.goal()->p_W.x(), 10.0);
  EXPECT_EQ(dut.Select(4.0, std::vector<planning::Viewpoint>{At(10.0, 0, 0.35)}), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.Select(6.0, std::vector<planning::Viewpoint>{At(10.6, 0, 0.35)}), SelectionStatus::kNewGoal);
}

// "Nothing to explore" is a duration: 5 s of failed selections, whatever the planning rate
// (it was `failed_selections >= 50`, 5 s only at 10 Hz).
TEST(SearchBehaviour, NothingToExploreAfterFiveSecondsOfFailedSelectionsAtAnyRate) {
  for (const double rate_hz : {10.0, 20.0, 4.0}) {
    SCOPED_TRACE(rate_hz);
    SearchOptions o;
    o.planning_rate_hz = rate_hz;
    o.nothing_to_explore_after_s = 5.0;
    SearchBehaviour dut(o);
    const int ticks = static_cast<int>(std::lround(5.0 * rate_hz));
    for (int i = 0; i < ticks - 1; ++i) {
      ASSERT_TRUE(dut.SelectionDue(i / rate_hz, kFar, false));
      EXPECT_EQ(dut.Select(i / rate_hz, {}), SelectionStatus::kNoViewpoint);
    }
    EXPECT_FALSE(dut.NothingToExplore());
    (void)dut.Select(ticks / rate_hz, {});
    EXPECT_TRUE(dut.NothingToExplore());
    // Any viewpoint found resets the count.
    (void)dut.Select(ticks / rate_hz + 1.0, std::vector<planning::Viewpoint>{At(1, 1)});
    EXPECT_FALSE(dut.NothingToExplore());
  }
}

TEST(SearchBehaviour, ResumeAfterARejectionSelectsAtOnceAndKeepsTheBans) {
  SearchBehaviour dut({});
  const std::vector<planning::Viewpoint> route{At(10, 0), At(20, 0)};
  (void)dut.SelectionDue(0.0, kFar, false);
  (void)dut.Select(0.0, route);
  ASSERT_TRUE(dut.SelectionDue(0.1, Vec3d(10, 0, 5), false));  // reached: banned
  (void)dut.Select(0.1, route);
  dut.Resume();
  EXPECT_FALSE(dut.goal().has_value());
  EXPECT_TRUE(dut.SelectionDue(0.2, kFar, false));
  (void)dut.Select(0.2, route);
  EXPECT_EQ(dut.goal()->p_W, route[1].pose_W.p_W);
}

TEST(SearchBehaviour, TheOnwardViewpointIsTheNextFreeOneWithinThePassThroughDistance) {
  const std::vector<planning::Viewpoint> route{At(10, 0), At(14, 0, 1.0), At(30, 0)};
  {
    SearchBehaviour off({});  // pass_through_max_distance_m = 0: stop at every goal
    (void)off.SelectionDue(0.0, kFar, false);
    ASSERT_EQ(off.Select(0.0, route), SelectionStatus::kNewGoal);
    EXPECT_FALSE(off.onward().has_value());
  }
  SearchOptions o;
  o.pass_through_max_distance_m = 5.0;
  SearchBehaviour dut(o);
  (void)dut.SelectionDue(0.0, kFar, false);
  ASSERT_EQ(dut.Select(0.0, route), SelectionStatus::kNewGoal);
  ASSERT_TRUE(dut.onward().has_value());
  EXPECT_EQ(dut.onward()->p_W, route[1].pose_W.p_W);
  EXPECT_EQ(dut.onward()->yaw_rad, 1.0);
  // The goal flown through is banned once the trajectory through it ends; the next viewpoint
  // (16 m from the one after it) has no onward.
  dut.OnPassedThrough();
  EXPECT_FALSE(dut.goal().has_value());
  EXPECT_FALSE(dut.onward().has_value());
  ASSERT_TRUE(dut.SelectionDue(0.1, kFar, false));
  ASSERT_EQ(dut.Select(0.1, route), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.goal()->p_W, route[1].pose_W.p_W);
  EXPECT_FALSE(dut.onward().has_value());
  // A banned viewpoint is never the onward one: the next free one after the goal is.
  const std::vector<planning::Viewpoint> again{At(13, 4), At(10, 0), At(16, 2)};
  (void)dut.SelectionDue(3.0, kFar, false);
  ASSERT_EQ(dut.Select(3.0, again), SelectionStatus::kNewGoal);
  EXPECT_EQ(dut.goal()->p_W, again[0].pose_W.p_W);
  ASSERT_TRUE(dut.onward().has_value());
  EXPECT_EQ(dut.onward()->p_W, again[2].pose_W.p_W);
}

TEST(SearchOptions, ValidateNamesTheBadField) {
  SearchOptions o;
  o.nothing_to_explore_after_s = 0.0;
  EXPECT_NE(o.Validate().find("nothing_to_explore_after_s = 0"), std::string::npos) << o.Validate();
  o.nothing_to_explore_after_s = 0.01;  // shorter than one 10 Hz tick
  EXPECT_NE(o.Validate().find("shorter than one planning tick"), std::string::npos) << o.Validate();
  EXPECT_THROW(SearchBehaviour{o}, std::invalid_argument);
  EXPECT_EQ(SearchOptions{}.NothingToExploreTicks(), 50);  // the old constant at 10 Hz
  SearchOptions through;
  through.pass_through_max_distance_m = -1.0;
  EXPECT_NE(through.Validate().find("pass_through_max_distance_m = -1"), std::string::npos) << through.Validate();
}

ValuedKeyframe Keyframe(const Vec3d& from, double yaw_rad, double value) {
  ValuedKeyframe k;
  // Camera frame: z forward (the viewing direction), here horizontal at yaw_rad.
  Eigen::Matrix3d R;
  const Vec3d forward(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Vec3d down(0.0, 0.0, -1.0);
  R.col(2) = forward;
  R.col(1) = down;
  R.col(0) = down.cross(forward);
  k.X_WC = Iso3d::Identity();
  k.X_WC.linear() = R;
  k.X_WC.translation() = from;
  k.value = value;
  return k;
}

// Naive-async: the best answer's keyframe view becomes a straight move of step_m from where the
// frame was taken (not from where the drone is now: that is the baseline's staleness).
TEST(NaiveAsyncSearch, MovesAlongTheBestKeyframesViewFromWhereItWasTaken) {
  NaiveAsyncOptions o;
  o.step_m = 12.0;
  NaiveAsyncSearch dut(o, Aabb{Vec3d(-100, -100, 0), Vec3d(100, 100, 30)});
  const std::vector<ValuedKeyframe> fresh{Keyframe(Vec3d(0, 0, 5), 0.0, 0.2),
                                                            Keyframe(Vec3d(10, 0, 5), M_PI / 2, 0.9)};
  ASSERT_TRUE(dut.Update(fresh));
  EXPECT_NEAR((dut.goal()->p_W - Vec3d(10, 12, 5)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(dut.goal()->yaw_rad, M_PI / 2, 1e-9);
  EXPECT_FALSE(dut.Update({}));  // no answer: the goal stays
  EXPECT_TRUE(dut.goal().has_value());
}

TEST(NaiveAsyncSearch, MovesStayInsideTheVolumeAndTheAltitudeBand) {
  NaiveAsyncOptions o;
  o.min_altitude_m = 3.0;
  o.max_altitude_m = 8.0;
  NaiveAsyncSearch dut(o, Aabb{Vec3d(-20, -20, 0), Vec3d(20, 20, 30)});
  ASSERT_TRUE(dut.Update(std::vector<ValuedKeyframe>{Keyframe(Vec3d(15, 0, 12), 0.0, 0.5)}));
  EXPECT_DOUBLE_EQ(dut.goal()->p_W.x(), 19.0);  // 1 m inside the volume
  EXPECT_DOUBLE_EQ(dut.goal()->p_W.z(), 8.0);
}

}  // namespace
}  // namespace airhunt::mission
