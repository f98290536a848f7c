#pragma once
/// @file
/// Where the search flies next (paper §V: the exploration planner's tour).
///  * SearchBehaviour: the goal is the first viewpoint of the planner's route that was neither
///    reached nor found unreachable before (banned: a viewpoint is visited once). A new selection
///    is due when there is no goal, the goal was reached or given up, replan_period_s has passed,
///    or VLM answers changed the values (at most every value_change_min_interval_s). A route
///    with nothing left to choose is a failed selection; failed selections in a row for
///    nothing_to_explore_after_s of planning ticks mean there is nothing left to explore.
///  * NaiveAsyncSearch (the naive-async baseline): each Task-1 answer becomes the motion: a
///    straight move along the best-valued keyframe's viewing direction, from where it was taken.
/// Running the planner (clusters, viewpoints, SOP) stays with the caller: the behaviour says when
/// a route is wanted and what to do with it.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/mission/pathway_outputs.hpp"
#include "airhunt/planning/frontier_clusters.hpp"

namespace airhunt::mission {

struct SearchOptions {
  /// A new route at least this often while searching (exploration.replan_period_s) [s].
  double replan_period_s = 2.0;
  /// A goal closer than this is reached, and a route viewpoint this close to a banned one is
  /// banned too (exploration.reached_distance_m) [m].
  double reached_distance_m = 1.5;
  /// After VLM answers changed the values, a new route once this long has passed since the last [s].
  double value_change_min_interval_s = 0.5;
  /// The goal changes only when the route's first viewpoint moved more than this [m] or turned
  /// more than goal_change_yaw_rad: a goal that only jitters keeps the trajectory being flown.
  double goal_change_distance_m = 0.5;
  double goal_change_yaw_rad = 0.3;
  /// The onward viewpoint (onward()) is the route's next free viewpoint after the goal when it
  /// lies within this distance of the goal (exploration.pass_through_max_distance_m) [m]; 0 = none.
  double pass_through_max_distance_m = 0.0;
  /// Failed selections in a row for this long of planning ticks end the search (not a momentary
  /// gap between clusters) (exploration.nothing_to_explore_after_s) [s].
  double nothing_to_explore_after_s = 5.0;
  /// The rate of the planning ticks that select (mission.planning_rate_hz) [Hz]: the failed
  /// selections of nothing_to_explore_after_s are counted in its ticks.
  double planning_rate_hz = 10.0;
  [[nodiscard]] std::string Validate() const;
  /// Failed selections in a row that make nothing_to_explore_after_s (at least one).
  [[nodiscard]] std::int64_t NothingToExploreTicks() const;
};

/// What a selection did.
enum class SelectionStatus {
  kNoViewpoint,  ///< every route viewpoint is banned (or the route is empty): no goal now
  kKept,         ///< the route's first free viewpoint is (about) the current goal
  kNewGoal,      ///< the goal changed (fly there)
};
[[nodiscard]] const char* SelectionStatusName(SelectionStatus s);

class SearchBehaviour {
 public:
  /// Throws std::invalid_argument when `options` do not validate.
  explicit SearchBehaviour(const SearchOptions& options);

  /// Once per search tick before anything else: bans the goal when the drone at `drone_p_W`
  /// reached it, or when `gave_up` (the trajectory planner gave up on it; the caller resets its
  /// monitor), and says whether a new route is wanted now.
  [[nodiscard]] bool SelectionDue(double now_s, const Vec3d& drone_p_W, bool gave_up);
  /// The goal from a fresh route (route[0] is the planner's next viewpoint).
  SelectionStatus Select(double now_s, std::span<const planning::Viewpoint> route);
  /// VLM answers changed the value map.
  void OnValuesChanged() { value_changed_ = true; }
  /// The trajectory planner gave up on the goal: banned, and a new one selected next tick.
  void OnGoalUnreachable();
  /// A trajectory through the goal to onward() has been flown to its end: the goal counts as
  /// reached (banned) even where the rounded curve passed it farther than reached_distance_m,
  /// and a new one is selected next tick.
  void OnPassedThrough();
  /// Back to searching after a rejected target: no goal, a selection at once (bans are kept).
  void Resume();

  [[nodiscard]] const std::optional<PoseYaw>& goal() const { return goal_; }
  /// Where a trajectory through the goal ends (pass_through_max_distance_m): the route's next
  /// free viewpoint after the goal, from the last selection; empty = stop at the goal.
  [[nodiscard]] const std::optional<PoseYaw>& onward() const { return onward_; }
  [[nodiscard]] const std::vector<Vec3d>& banned() const { return banned_; }
  [[nodiscard]] std::int64_t failed_selections() const { return failed_selections_; }
  /// Failed selections in a row have lasted nothing_to_explore_after_s.
  [[nodiscard]] bool NothingToExplore() const { return failed_selections_ >= options_.NothingToExploreTicks(); }

 private:
  SearchOptions options_;
  std::optional<PoseYaw> goal_;
  std::optional<PoseYaw> onward_;
  std::vector<Vec3d> banned_;
  double last_selection_s_ = -1e9;
  bool value_changed_ = false;
  std::int64_t failed_selections_ = 0;
};

struct NaiveAsyncOptions {
  /// Length of one VLM-commanded move (mission.naive_async_step_m) [m].
  double step_m = 12.0;
  /// Moves stay this far inside the exploration volume horizontally [m].
  double volume_margin_m = 1.0;
  /// Altitude band of the moves (exploration.min/max_goal_altitude_m) [m].
  double min_altitude_m = 3.0;
  double max_altitude_m = 8.0;
  [[nodiscard]] std::string Validate() const;
};

class NaiveAsyncSearch {
 public:
  /// Throws std::invalid_argument when `options` do not validate or `volume_W` is empty.
  NaiveAsyncSearch(const NaiveAsyncOptions& options, const Aabb& volume_W);
  /// Task-1 results since the last call: the best-valued one with a horizontal view direction
  /// becomes the goal. Returns whether the goal changed.
  bool Update(std::span<const ValuedKeyframe> fresh);
  void OnGoalUnreachable() { goal_.reset(); }
  void Resume() { goal_.reset(); }
  [[nodiscard]] const std::optional<PoseYaw>& goal() const { return goal_; }

 private:
  NaiveAsyncOptions options_;
  Aabb volume_W_;
  std::optional<PoseYaw> goal_;
};

}  // namespace airhunt::mission
