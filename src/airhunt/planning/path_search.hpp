#pragma once
/// @file
/// The front end of trajectory planning: a 3D A* over the voxels of an OccupancyQuery
/// (26-connected), line-of-sight path shortening, and a goal-directed shortcut that flies straight
/// to a verified target's approach viewpoint when it is in line of sight (paper §V-D).

#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/planning/map_interfaces.hpp"

namespace airhunt::planning {

/// How search treats voxels the map has not observed.
enum class UnknownSpacePolicy {
  kFree,      ///< optimistic: fly through unknown space (exploration; replanning catches surprises)
  kOccupied,  ///< conservative: only known-free voxels
};

struct PathSearchOptions {
  /// Search grid resolution. 0.5 m matches a 0.25-0.5 m mapping resolution while keeping the
  /// node count of a 50 m query in the tens of thousands.
  double resolution_m = 0.5;
  UnknownSpacePolicy unknown_policy = UnknownSpacePolicy::kFree;
  /// Heuristic inflation (1 = optimal A*). 1.2 trades < 20 % path length for far fewer expansions.
  double heuristic_weight = 1.2;
  /// Node budget: search stops with kBudgetExhausted after this many expansions.
  int max_expansions = 200000;
  /// Wall/sim-time budget in seconds on the injected clock (0 = none).
  double time_budget_s = 0.0;
  /// Step used when checking straight segments (graph edges, line of sight). It must be finer
  /// than the map's voxels, which can be finer than the search grid: 0.1 m resolves 0.2 m voxels.
  double line_of_sight_step_m = 0.1;
  /// Shorten the raw voxel path by line-of-sight pruning.
  bool shorten_path = true;
  /// Extra margin (m) of the search box around the start and goal; the box is also clipped to the
  /// map bounds. Bounded boxes keep failures (no path) cheap.
  double search_margin_m = 20.0;
  /// Let the start voxel be occupied (the drone may sit inside the inflated margin after a
  /// disturbance); search then leaves it by the first free neighbour.
  bool allow_occupied_start = true;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, PathSearchOptions& o);

enum class PathSearchStatus {
  kNotRun,            ///< default of an empty result (no search was asked for)
  kOk,
  kNoPath,            ///< the reachable free space was exhausted without reaching the goal
  kBudgetExhausted,   ///< max_expansions or time_budget_s ran out
  kStartBlocked,      ///< start outside the map, or occupied while allow_occupied_start is false
  kGoalBlocked,       ///< goal outside the map or not traversable
  kInvalidOptions,
};
[[nodiscard]] const char* PathSearchStatusName(PathSearchStatus s);

struct PathSearchResult {
  PathSearchStatus status = PathSearchStatus::kNotRun;
  std::string message;
  /// Waypoints from the exact start to the exact goal (shortened when requested).
  std::vector<Vec3d> path_W;
  /// The raw voxel-centre path before shortening (with exact start and goal).
  std::vector<Vec3d> raw_path_W;
  bool straight_line = false;  ///< goal-directed shortcut taken, no search ran
  int expansions = 0;
  double length_m = 0.0;
  double search_time_s = 0.0;
  double total_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status == PathSearchStatus::kOk; }
};

/// True when a point may be flown through under the unknown-space policy.
[[nodiscard]] bool IsTraversable(const OccupancyQuery& map, const Vec3d& p_W, UnknownSpacePolicy policy);

/// True when every point of the segment a-b (checked every `step_m`, ends included) is traversable.
[[nodiscard]] bool SegmentIsTraversable(const OccupancyQuery& map, const Vec3d& a_W, const Vec3d& b_W,
                                        double step_m, UnknownSpacePolicy policy);

/// A* from start to goal on the voxel grid anchored at map.Bounds().min.
[[nodiscard]] PathSearchResult SearchPath(const OccupancyQuery& map, const Vec3d& start_W, const Vec3d& goal_W,
                                          const PathSearchOptions& options, const Clock& clock);

/// Goal-directed mode: the straight segment when the goal is in line of sight, otherwise A*.
[[nodiscard]] PathSearchResult SearchPathGoalDirected(const OccupancyQuery& map, const Vec3d& start_W,
                                                      const Vec3d& goal_W, const PathSearchOptions& options,
                                                      const Clock& clock);

/// Greedy line-of-sight pruning: from each kept waypoint jump to the farthest later waypoint
/// visible from it. Keeps the first and last points.
[[nodiscard]] std::vector<Vec3d> ShortenPath(const OccupancyQuery& map, const std::vector<Vec3d>& path_W,
                                             double step_m, UnknownSpacePolicy policy);

/// Sum of segment lengths.
[[nodiscard]] double PathLength(const std::vector<Vec3d>& path_W);

}  // namespace airhunt::planning
