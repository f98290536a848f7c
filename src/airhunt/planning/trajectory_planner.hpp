#pragma once
/// @file
/// One call from the current state to a flyable trajectory to the next viewpoint (paper §V-D):
/// front end (goal-directed straight segment or A*, shortened), back end (B-spline optimisation,
/// warm-started from the trajectory being flown when the goal is unchanged) and yaw.

#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/planning/bspline.hpp"
#include "airhunt/planning/map_interfaces.hpp"
#include "airhunt/planning/path_search.hpp"
#include "airhunt/planning/trajectory_optimizer.hpp"
#include "airhunt/planning/yaw_planner.hpp"

namespace airhunt::planning {

struct TrajectoryPlannerOptions {
  PathSearchOptions search;
  TrajectoryOptimizerOptions optimizer;
  YawPlannerOptions yaw;
  /// Try a warm start from the previous trajectory before searching (replans with an unchanged goal).
  bool warm_start = true;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, TrajectoryPlannerOptions& o);

struct TrajectoryRequest {
  KinematicState start;  ///< take it from the flown trajectory at the replan time for continuity
  double start_yaw_rad = 0.0;
  Vec3d goal_W = Vec3d::Zero();
  double goal_yaw_rad = 0.0;
  /// Points the trajectory passes, in order, on its way to the goal without stopping (the front
  /// end searches start -> via[0] -> ... -> goal; the optimised curve passes near them, the
  /// smoothness cost rounds the corners). Empty = straight to the goal. Not with goal_directed.
  std::vector<Vec3d> via_W;
  /// Goal-directed navigation to a verified target: fly straight when in line of sight.
  bool goal_directed = false;
  const UniformBspline* previous = nullptr;  ///< trajectory being flown (optional)
  double previous_time_s = 0.0;              ///< replan time on `previous`
};

enum class PlanStatus {
  kOk,
  kInvalidInput,
  kNoPath,            ///< front end failed (message has the search status)
  kTrajectoryFailed,  ///< back end failed (optimization.status says how)
};
[[nodiscard]] const char* PlanStatusName(PlanStatus s);

struct PlannedTrajectory {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string message;
  UniformBspline position;
  YawTrajectory yaw;
  PathSearchResult search;          ///< empty when the warm start succeeded without a search
  TrajectoryResult optimization;
  double total_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status == PlanStatus::kOk; }
};

/// A* from start through each via point to the goal (SearchPath per leg), the legs joined.
[[nodiscard]] PathSearchResult SearchPathThrough(const OccupancyQuery& occupancy, const Vec3d& start_W,
                                                 const std::vector<Vec3d>& via_W, const Vec3d& goal_W,
                                                 const PathSearchOptions& options, const Clock& clock);

[[nodiscard]] PlannedTrajectory PlanTrajectory(const TrajectoryRequest& request, const OccupancyQuery& occupancy,
                                               const DistanceField& field, const TrajectoryPlannerOptions& options,
                                               const Clock& clock);

}  // namespace airhunt::planning
