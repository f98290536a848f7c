#pragma once
/// @file
/// Where to fly once an object is verified (paper §III-B "navigate": a viewpoint with line of
/// sight near the target), and when to choose again.
///
/// SelectNavigationGoal, in order of preference:
///  1. kView (while a confirmation view is wanted): a known-free point from which the level
///     cameras see the object (within view_fov_fraction of half the vertical FoV), at most
///     confirm_view_distance_m from it; it may lie outside the success radius;
///  2. kFinal: a known-free point within the success radius (less a 0.5 m margin), on rings at
///     the standoff and nearby distances and a few heights; those with the object in view first;
///  3. kWaypoint: no such point known yet (the surroundings are unknown): along an optimistic
///     path toward the object (unknown space counted free, as the trajectory planner does), the
///     farthest known-free point within nav_lookahead_m, else the path's point at that distance,
///     so the LiDAR maps the goal area on the way.
/// Always the candidate nearest the drone; never within banned_radius_m of a banned goal, never
/// in unobserved space (it may be inside a roof or a tree). Goals come down to
/// approach_min_altitude_m (a ground object is below the level cameras' view from 3 m) and go
/// up to roof_clearance_m above the object (objects on roofs).
///
/// NavigationBehaviour keeps the goal while it stays valid (free, and still the kind wanted),
/// bans goals the trajectory planner gave up on, and adopts a new candidate only when it moved
/// more than goal_change_distance_m.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/planning/map_interfaces.hpp"
#include "airhunt/planning/path_search.hpp"

namespace airhunt::mission {

struct NavigationGoalOptions {
  double success_radius_m = 5.0;          ///< mission.success_radius_m
  double goal_standoff_m = 2.5;           ///< mission.goal_standoff_m: the preferred ring
  double approach_min_altitude_m = 1.5;   ///< mission.approach_min_altitude_m
  double min_goal_altitude_m = 3.0;       ///< exploration.min_goal_altitude_m
  double max_goal_altitude_m = 8.0;       ///< exploration.max_goal_altitude_m
  /// The altitude band reaches this far above the object [m] (objects on roofs).
  double roof_clearance_m = 4.0;
  double camera_vfov_deg = 60.0;          ///< the cameras' vertical field of view (sim.camera.vfov_deg)
  /// The object counts as in view within this fraction of half the vertical FoV.
  double view_fov_fraction = 0.8;
  double confirm_view_distance_m = 7.5;   ///< mission.confirm_view_distance_m
  double nav_lookahead_m = 10.0;          ///< mission.nav_lookahead_m
  /// A candidate this close to a banned goal is not chosen again [m].
  double banned_radius_m = 0.5;
  /// The current goal is replaced only by a candidate farther than this from it [m].
  double goal_change_distance_m = 1.0;
  /// The optimistic path's search (trajectory.search; unknown space is counted free and the
  /// search is bounded by max_expansions only, so it is deterministic).
  planning::PathSearchOptions search;
  [[nodiscard]] std::string Validate() const;
};

enum class NavigationGoalKind {
  kView,      ///< a viewpoint for the confirmation's close frame (may be outside the radius)
  kFinal,     ///< within the success radius
  kWaypoint,  ///< toward the object, its surroundings still unknown
};
[[nodiscard]] const char* NavigationGoalKindName(NavigationGoalKind k);

struct NavigationGoal {
  PoseYaw pose_W;
  NavigationGoalKind kind = NavigationGoalKind::kWaypoint;
};

/// The navigation goal near the object at `object_W` for a drone at `drone_p_W` (yaw
/// `drone_yaw_rad`: the waypoint's yaw when it is right above the object). `want_view`: a
/// confirmation view is still wanted. `clock` bounds nothing (search.time_budget_s is forced
/// to 0): it is PathSearch's timing clock.
[[nodiscard]] NavigationGoal SelectNavigationGoal(const Vec3d& object_W, const Vec3d& drone_p_W, double drone_yaw_rad,
                                                  bool want_view, const planning::OccupancyQuery& map,
                                                  std::span<const Vec3d> banned, const NavigationGoalOptions& options,
                                                  const Clock& clock);

/// What one navigation tick decided.
struct NavigationStep {
  PoseYaw goal_W;
  bool goal_changed = false;  ///< a new goal: plan a trajectory to it
};

class NavigationBehaviour {
 public:
  /// Throws std::invalid_argument when `options` do not validate.
  explicit NavigationBehaviour(const NavigationGoalOptions& options);

  /// One tick toward the object at `object_W`. `gave_up`: the trajectory planner gave up on the
  /// current goal (banned; the caller resets its monitor). `viewing`: a confirmation view is wanted.
  NavigationStep Update(const Vec3d& object_W, const Vec3d& drone_p_W, double drone_yaw_rad, bool viewing, bool gave_up,
                        const planning::OccupancyQuery& map, const Clock& clock);
  /// The confirmation view was given up: the goal no longer counts as a view (a final goal is chosen).
  void DropView() { is_view_ = false; }
  /// The object was rejected: no goal, no bans.
  void Reset();

  [[nodiscard]] const std::optional<PoseYaw>& goal() const { return goal_; }
  /// The goal lies within the success radius (not a waypoint toward it).
  [[nodiscard]] bool goal_is_final() const { return is_final_; }
  /// The goal is a confirmation viewpoint.
  [[nodiscard]] bool goal_is_view() const { return is_view_; }
  [[nodiscard]] const std::vector<Vec3d>& banned() const { return banned_; }

 private:
  NavigationGoalOptions options_;
  std::optional<PoseYaw> goal_;
  bool is_final_ = false;
  bool is_view_ = false;
  std::vector<Vec3d> banned_;
};

}  // namespace airhunt::mission
