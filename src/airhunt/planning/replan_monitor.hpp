#pragma once
/// @file
/// When to replan, and what to do when no safe trajectory exists (paper §V-D: replanning on new
/// frontiers and value-map updates; DESIGN.md §5: also on a predicted collision). The state is a
/// small value the mission owns; the functions below are the policy:
///   * DecideReplan, once per planning tick, looks at the events and at the remaining trajectory
///     against the latest distance field;
///   * after a planning failure, HandlePlanFailure returns a braking trajectory (stop within
///     a_max, then hover) and schedules a retry with exponential back-off; after max_retries
///     consecutive failures the state becomes kGaveUp with a Status the mission must handle;
///   * HandlePlanSuccess resets the failure count.

#include <limits>
#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/planning/bspline.hpp"
#include "airhunt/planning/map_interfaces.hpp"

namespace airhunt::planning {

struct ReplanMonitorOptions {
  /// Non-urgent triggers (new frontiers, tour changes) wait this long after the last replan so a
  /// stream of small map updates does not replan every tick. Urgent ones (predicted collision,
  /// target confirmed) do not wait.
  double min_replan_interval_s = 0.5;
  /// How far ahead the remaining trajectory is checked against the latest map each tick.
  double collision_horizon_s = 3.0;
  double collision_check_step_s = 0.05;
  /// Predicted collision when the drone centre would come closer than this to an obstacle
  /// (the drone radius plus a little: below the optimiser's safety margin on purpose, so that
  /// normal trajectories never trigger it).
  double collision_distance_m = 0.3;
  /// Back-off after failures: first retry after initial_backoff_s, then multiplied by
  /// backoff_factor each failure, capped at max_backoff_s; give up after max_retries.
  double initial_backoff_s = 0.2;
  double backoff_factor = 2.0;
  double max_backoff_s = 3.0;
  int max_retries = 5;
  /// Braking deceleration as a fraction of a_max (margin for tracking error).
  double braking_acceleration_fraction = 0.9;
  double max_acceleration_m_s2 = 1.5;  ///< a_max; braking stays within it
  double braking_knot_span_s = 0.1;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ReplanMonitorOptions& o);

enum class ReplanReason {
  kNone,
  kNoTrajectory,        ///< nothing to follow yet (or the last one finished with a goal pending)
  kNewFrontiers,        ///< the tour gained new frontier clusters
  kTourChanged,         ///< a value-map update reordered the tour / changed the next viewpoint
  kTargetConfirmed,     ///< switch to goal-directed navigation
  kPredictedCollision,  ///< the remaining trajectory meets the latest map
  kRetry,               ///< back-off elapsed after a failure
};
[[nodiscard]] const char* ReplanReasonName(ReplanReason r);

enum class MonitorMode {
  kFollowing,  ///< flying a trajectory normally
  kBackingOff, ///< braking / hovering after a failure, waiting for the next retry
  kGaveUp,     ///< max_retries consecutive failures; the mission must pick another goal
};
[[nodiscard]] const char* MonitorModeName(MonitorMode m);

/// The monitor's state, owned by the mission. Value type: copy freely.
struct ReplanMonitorState {
  MonitorMode mode = MonitorMode::kFollowing;
  double last_replan_time_s = -std::numeric_limits<double>::infinity();
  int consecutive_failures = 0;
  double next_retry_time_s = 0.0;
  /// Non-urgent events that arrived within min_replan_interval_s; served once it elapses.
  bool pending_new_frontiers = false;
  bool pending_tour_changed = false;
  /// Ok while following/backing off; the reason after giving up (never silent).
  Status status;
};

/// Events since the last tick.
struct ReplanEvents {
  bool new_frontiers_in_tour = false;
  bool value_map_changed_tour = false;
  bool target_confirmed = false;
};

/// What the planning tick sees: the trajectory being flown (may be null or empty), the time on
/// it, and the latest distance field (may be null: then no collision prediction).
struct ReplanTickInput {
  double now_s = 0.0;
  ReplanEvents events;
  const UniformBspline* trajectory = nullptr;
  double trajectory_time_s = 0.0;  ///< now, in the trajectory's own time
  bool goal_pending = true;        ///< false once the mission has nowhere to go (no replan for kNoTrajectory)
  const DistanceField* latest_field = nullptr;
};

struct CollisionPrediction {
  bool collides = false;
  double time_s = 0.0;  ///< trajectory time of the first sample closer than the threshold
  Vec3d p_W = Vec3d::Zero();
  double distance_m = std::numeric_limits<double>::infinity();
};

/// Samples the trajectory from t_from_s to t_from_s + horizon_s (clipped to its end, end
/// included) and reports the first point closer than `collision_distance_m` to an obstacle.
[[nodiscard]] CollisionPrediction PredictCollision(const UniformBspline& trajectory, double t_from_s,
                                                   double horizon_s, const DistanceField& field,
                                                   double collision_distance_m, double step_s);

struct ReplanDecision {
  bool replan = false;
  ReplanReason reason = ReplanReason::kNone;
  CollisionPrediction collision;  ///< filled when the trajectory was checked
};

/// One planning tick. Updates `state` (pending events, last replan time when it says replan).
/// Throws std::invalid_argument when the options do not validate.
[[nodiscard]] ReplanDecision DecideReplan(const ReplanMonitorOptions& options, const ReplanTickInput& input,
                                          ReplanMonitorState* state);

struct FailureResponse {
  /// Trajectory to fly now: brake to rest within a_max from the current state, then hover.
  UniformBspline braking_trajectory;
  bool gave_up = false;
  double next_retry_time_s = 0.0;
  Status status;  ///< what the mission reports (kInfeasible after giving up, else ok)
};

/// Call when planning failed at `now_s` with the drone in `current`; `why` is kept in the status.
[[nodiscard]] FailureResponse HandlePlanFailure(const ReplanMonitorOptions& options, double now_s,
                                                const KinematicState& current, const std::string& why,
                                                ReplanMonitorState* state);

/// Call when a new trajectory was accepted at `now_s`.
void HandlePlanSuccess(double now_s, ReplanMonitorState* state);

/// Clears a kGaveUp state (e.g. the mission chose a different goal).
void ResetReplanMonitor(ReplanMonitorState* state);

/// A cubic B-spline from `current` (position, velocity, acceleration continuous) to rest, with
/// deceleration at most `deceleration_m_s2` after the first knot span (the first span inherits
/// the current acceleration). Throws for non-positive arguments.
[[nodiscard]] UniformBspline MakeBrakingTrajectory(const KinematicState& current, double deceleration_m_s2,
                                                   double knot_span_s);

}  // namespace airhunt::planning
