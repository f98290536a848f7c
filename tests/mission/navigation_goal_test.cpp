// The navigation goal near a verified object. The rules below were fixes found on paper-suite
// episodes (see the comments in navigation_goal.cpp) that had no unit test of their own.
#include "airhunt/mission/navigation_goal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace airhunt::mission {
namespace {

// Known/free as functions of the point; everything outside `known` is unobserved.
class FakeMap final : public planning::OccupancyQuery {
 public:
  std::function<bool(const Vec3d&)> known = [](const Vec3d&) { return true; };
  std::function<bool(const Vec3d&)> occupied = [](const Vec3d&) { return false; };
  [[nodiscard]] bool IsFree(const Vec3d& p) const override { return known(p) && !occupied(p); }
  [[nodiscard]] bool IsKnown(const Vec3d& p) const override { return known(p); }
  [[nodiscard]] Aabb Bounds() const override { return {Vec3d(-60, -60, 0), Vec3d(60, 60, 20)}; }
};

const SimClock kClock;
const Vec3d kObject(0.0, 0.0, 0.5);  // an object on the ground

double ElevationRad(const Vec3d& from, const Vec3d& obj) {
  return std::atan2(std::abs(from.z() - obj.z()), (obj - from).head<2>().norm());
}

TEST(SelectNavigationGoal, AFinalGoalIsFreeWithinTheSuccessRadiusAndSeesTheObject) {
  const FakeMap map;
  NavigationGoalOptions o;
  const NavigationGoal g = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, false, map, {}, o, kClock);
  EXPECT_EQ(g.kind, NavigationGoalKind::kFinal);
  EXPECT_LE((g.pose_W.p_W - kObject).norm(), o.success_radius_m - 0.5);
  EXPECT_LE(ElevationRad(g.pose_W.p_W, kObject), 0.8 * 0.5 * o.camera_vfov_deg * M_PI / 180.0 + 1e-12);
  // It faces the object, and is the one nearest the drone (on the drone's side).
  EXPECT_NEAR(AngleDistance(g.pose_W.yaw_rad, std::atan2(-g.pose_W.p_W.y(), -g.pose_W.p_W.x())), 0.0, 1e-9);
  EXPECT_GT(g.pose_W.p_W.x(), 0.0);
}

// A ground object within the 5 m radius is below the level cameras' ±30° from the 3 m search
// band: the goal comes down to approach_min_altitude_m (1.5 m) to see it.
TEST(SelectNavigationGoal, ComesBelowTheSearchBandForAGroundObject) {
  const FakeMap map;
  NavigationGoalOptions o;
  o.min_goal_altitude_m = 3.0;
  o.approach_min_altitude_m = 1.5;
  const NavigationGoal g = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, false, map, {}, o, kClock);
  ASSERT_EQ(g.kind, NavigationGoalKind::kFinal);
  EXPECT_LT(g.pose_W.p_W.z(), 3.0);
  EXPECT_GE(g.pose_W.p_W.z(), 1.5);
}

// An object on a roof (above the 8 m band) is approached from above, not from the band below it.
TEST(SelectNavigationGoal, RaisesTheBandForAnObjectOnARoof) {
  const FakeMap map;
  const Vec3d roof_object(0.0, 0.0, 12.0);
  const NavigationGoal g = SelectNavigationGoal(roof_object, Vec3d(20, 0, 5), 0.0, false, map, {}, {}, kClock);
  ASSERT_EQ(g.kind, NavigationGoalKind::kFinal);
  EXPECT_GE(g.pose_W.p_W.z(), roof_object.z());
}

// Unobserved space may be inside a roof or a tree: a goal is chosen only where the map knows it
// is free, even when the unknown side is nearer the drone.
TEST(SelectNavigationGoal, NeverChoosesUnobservedSpace) {
  FakeMap map;
  map.known = [](const Vec3d& p) { return p.x() < -1.0; };  // only the far side is observed
  const NavigationGoal g = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, false, map, {}, {}, kClock);
  ASSERT_EQ(g.kind, NavigationGoalKind::kFinal);
  EXPECT_LT(g.pose_W.p_W.x(), -1.0);
}

TEST(SelectNavigationGoal, ABannedGoalIsNotChosenAgain) {
  const FakeMap map;
  const NavigationGoal first = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, false, map, {}, {}, kClock);
  const std::vector<Vec3d> banned{first.pose_W.p_W};
  const NavigationGoal second = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, false, map, banned, {}, kClock);
  EXPECT_EQ(second.kind, NavigationGoalKind::kFinal);
  EXPECT_GE((second.pose_W.p_W - first.pose_W.p_W).norm(), 0.5);
}

// Before the confirmation: a viewpoint from which the level cameras see the object, up to
// confirm_view_distance_m away (outside the success radius is allowed).
TEST(SelectNavigationGoal, AConfirmationViewpointSeesTheObjectFromAtMostTheViewDistance) {
  const FakeMap map;
  NavigationGoalOptions o;
  const NavigationGoal g = SelectNavigationGoal(kObject, Vec3d(20, 0, 5), 0.0, /*want_view=*/true, map, {}, o, kClock);
  EXPECT_EQ(g.kind, NavigationGoalKind::kView);
  EXPECT_LE((g.pose_W.p_W - kObject).norm(), o.confirm_view_distance_m);
  EXPECT_LE(ElevationRad(g.pose_W.p_W, kObject), 0.8 * 0.5 * o.camera_vfov_deg * M_PI / 180.0 + 1e-12);
  EXPECT_GT((g.pose_W.p_W - kObject).norm(), o.success_radius_m - 0.5);  // the nearest to the drone: the outer ring
}

// downtown-12 (paper suite): a target verified 51 m away behind a building was never reached,
// because the waypoint toward it stopped at the first wall on the straight line. The waypoint
// now follows an optimistic path around what is known to be blocked.
TEST(SelectNavigationGoal, TheWaypointTowardAnObjectBehindAWallGoesAroundIt) {
  FakeMap map;
  const Vec3d drone(0.0, 0.0, 3.0);
  const Vec3d far_object(40.0, 0.0, 0.5);
  // Only a wall is known: x in [4, 5], |y| <= 6, every height. The rest is unobserved.
  const auto wall = [](const Vec3d& p) { return p.x() >= 4.0 && p.x() <= 5.0 && std::abs(p.y()) <= 6.0; };
  map.known = wall;
  map.occupied = wall;
  NavigationGoalOptions o;
  o.nav_lookahead_m = 10.0;
  const NavigationGoal g = SelectNavigationGoal(far_object, drone, 0.0, false, map, {}, o, kClock);
  EXPECT_EQ(g.kind, NavigationGoalKind::kWaypoint);
  // Not stuck at the drone (a straight line is blocked by the wall after 4 m) ...
  EXPECT_GT((g.pose_W.p_W - drone).norm(), 5.0);
  // ... and not in the wall.
  EXPECT_FALSE(wall(g.pose_W.p_W));
  // It faces the object.
  const Vec2d look = far_object.head<2>() - g.pose_W.p_W.head<2>();
  EXPECT_NEAR(AngleDistance(g.pose_W.yaw_rad, std::atan2(look.y(), look.x())), 0.0, 1e-9);
}

// With free space known along the way, the waypoint is the farthest known-free point within
// the lookahead (the LiDAR maps the goal area on the way), not a point in unknown space.
TEST(SelectNavigationGoal, TheWaypointIsTheFarthestKnownFreePointWithinTheLookahead) {
  FakeMap map;
  map.known = [](const Vec3d& p) { return p.x() <= 6.0; };  // a known-free 6 m ahead of the drone
  const Vec3d drone(0.0, 0.0, 2.5);
  const NavigationGoal g = SelectNavigationGoal(Vec3d(40, 0, 0.5), drone, 0.0, false, map, {}, {}, kClock);
  EXPECT_EQ(g.kind, NavigationGoalKind::kWaypoint);
  EXPECT_TRUE(map.IsKnown(g.pose_W.p_W));
  EXPECT_GT(g.pose_W.p_W.x(), 5.0);
}

TEST(NavigationBehaviour, KeepsAValidGoalBansOneGivenUpAndRequiresAMoveToChange) {
  const FakeMap map;
  NavigationBehaviour dut({});
  const Vec3d drone(20, 0, 5);
  NavigationStep s = dut.Update(kObject, drone, 0.0, false, false, map, kClock);
  EXPECT_TRUE(s.goal_changed);
  EXPECT_TRUE(dut.goal_is_final());
  const PoseYaw first = s.goal_W;
  // Still free, still final, still within the radius: kept, no replan.
  s = dut.Update(kObject, drone + Vec3d(0, 3, 0), 0.0, false, false, map, kClock);
  EXPECT_FALSE(s.goal_changed);
  EXPECT_EQ(s.goal_W.p_W, first.p_W);
  // The trajectory planner gave up on it: banned, another one.
  s = dut.Update(kObject, drone, 0.0, false, /*gave_up=*/true, map, kClock);
  EXPECT_TRUE(s.goal_changed);
  EXPECT_GE((s.goal_W.p_W - first.p_W).norm(), 0.5);
  ASSERT_EQ(dut.banned().size(), 1u);
  // A view is wanted now: the final goal no longer serves; the viewpoint replaces it.
  s = dut.Update(kObject, drone, 0.0, /*viewing=*/true, false, map, kClock);
  EXPECT_TRUE(dut.goal_is_view());
  dut.Reset();
  EXPECT_FALSE(dut.goal().has_value());
  EXPECT_TRUE(dut.banned().empty());
}

TEST(NavigationBehaviour, AGoalThatBecameOccupiedIsReplaced) {
  FakeMap map;
  NavigationBehaviour dut({});
  const NavigationStep first = dut.Update(kObject, Vec3d(20, 0, 5), 0.0, false, false, map, kClock);
  const Vec3d taken = first.goal_W.p_W;
  map.occupied = [taken](const Vec3d& p) { return (p - taken).norm() < 1.5; };
  const NavigationStep second = dut.Update(kObject, Vec3d(20, 0, 5), 0.0, false, false, map, kClock);
  EXPECT_TRUE(second.goal_changed);
  EXPECT_GE((second.goal_W.p_W - taken).norm(), 1.5);
}

TEST(NavigationGoalOptions, ValidateNamesTheBadField) {
  NavigationGoalOptions o;
  o.goal_standoff_m = 6.0;
  EXPECT_NE(o.Validate().find("goal_standoff_m = 6"), std::string::npos) << o.Validate();
  EXPECT_THROW(NavigationBehaviour{o}, std::invalid_argument);
}

}  // namespace
}  // namespace airhunt::mission
