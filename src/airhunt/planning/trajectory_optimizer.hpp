#pragma once
/// @file
/// The back end of trajectory planning (paper §V-D, after Zhou et al. 2019, "Robust and efficient
/// quadrotor trajectory generation for fast autonomous flight"): a uniform cubic B-spline whose
/// first three control points reproduce the current position/velocity/acceleration (continuity
/// with the trajectory being flown) and whose last three bring the drone to rest at the goal; the
/// free control points minimise smoothness + ESDF clearance + velocity/acceleration penalties with
/// NLopt's L-BFGS; the knot span is stretched when limits would be exceeded, and a final dense
/// check decides the status.

#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/planning/bspline.hpp"
#include "airhunt/planning/map_interfaces.hpp"

namespace airhunt::planning {

enum class SmoothnessCost {
  kJerk,          ///< squared third differences of the control points (minimum-jerk-like)
  kAcceleration,  ///< squared second differences
};

/// All penalty terms are in squared metres of control-point geometry, so the weights are
/// comparable and independent of the knot span. Defaults were tuned on the clutter benchmark
/// (poles, trees, boxes; see benchmarks/planning).
struct TrajectoryOptimizerOptions {
  double max_velocity_m_s = 2.0;       ///< v_max (DESIGN.md §6)
  double max_acceleration_m_s2 = 1.5;  ///< a_max
  /// Minimum distance from the drone centre to any obstacle, checked densely at the end. It
  /// should include the drone radius. The paper gives no value; 0.5 m suits a 0.25 m drone.
  double safety_margin_m = 0.5;
  /// The clearance penalty starts at safety_margin_m + clearance_buffer_m, so that the soft
  /// optimum still lands outside the hard margin.
  double clearance_buffer_m = 0.3;
  /// Initial time allocation: cruise at this fraction of v_max, accelerate at this fraction of
  /// a_max, along the front-end path.
  double initial_speed_fraction = 0.75;
  double initial_acceleration_fraction = 0.6;
  /// Nominal spacing of the initial control points; the knot span is spacing / cruise speed.
  double control_point_spacing_m = 0.4;
  SmoothnessCost smoothness = SmoothnessCost::kJerk;
  double smoothness_weight = 1.0;
  double clearance_weight = 20.0;
  double feasibility_weight = 20.0;
  /// Points of the curve per knot span where clearance is penalised (thin poles slip between
  /// control points otherwise).
  int clearance_samples_per_span = 3;
  int max_iterations = 100;  ///< objective evaluations per solve (100 suffices on the clutter benchmark)
  /// L-BFGS stopping tolerance on x and f. 1e-4 stops too early when the start is moving (3 of
  /// 100 clutter scenes then end slightly over a_max); 1e-5 with 100 evaluations solved all 100.
  double relative_tolerance = 1e-5;
  int lbfgs_memory = 8;
  /// Solve again with a stretched knot span at most this many times when limits are exceeded.
  int max_time_reallocations = 3;
  /// Relative tolerance on v_max and a_max in the final check.
  double limit_tolerance = 0.03;
  double check_step_s = 0.02;  ///< dense final check step
  double time_budget_s = 0.0;  ///< on the injected clock; 0 = none
  /// A start already inside the safety margin (pushed by wind, or a map update) is not
  /// rejected outright: the trajectory must get out within this time without coming closer than
  /// the start did (less start_escape_slack_m), and keep the margin afterwards.
  double start_escape_time_s = 2.0;
  double start_escape_slack_m = 0.05;
  /// A warm start is used only when its end is within this distance of the new goal.
  double warm_start_goal_tolerance_m = 0.05;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, TrajectoryOptimizerOptions& o);

/// One optimisation problem: from the current state to rest at the goal.
struct TrajectoryProblem {
  KinematicState start;
  Vec3d goal_W = Vec3d::Zero();
  /// Collision-free polyline from the front end, start to goal (its first point is replaced by
  /// start.p_W, its last by goal_W). Empty = the straight segment.
  std::vector<Vec3d> guide_path_W;
  /// Optional warm start: the trajectory being flown and the time on it where the new one starts.
  /// Used instead of the guide path when it ends at the goal.
  const UniformBspline* warm_start = nullptr;
  double warm_start_time_s = 0.0;
};

enum class TrajectoryStatus {
  kOk,
  kInvalidInput,      ///< bad options, non-finite state, etc. (message says which)
  kUnsafe,            ///< the best trajectory comes closer than safety_margin_m to an obstacle
  kInfeasible,        ///< velocity or acceleration limit still exceeded after time re-allocation
  kOptimizerFailure,  ///< NLopt reported a failure
  kTimeout,           ///< time budget ran out before a valid trajectory
};
[[nodiscard]] const char* TrajectoryStatusName(TrajectoryStatus s);

struct TrajectoryResult {
  TrajectoryStatus status = TrajectoryStatus::kInvalidInput;
  std::string message;
  UniformBspline trajectory;  ///< the best trajectory found (also on failure, when one exists)
  int iterations = 0;         ///< objective evaluations over all solves
  int time_reallocations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double min_clearance_m = 0.0;  ///< from the dense final check
  double max_speed_m_s = 0.0;
  double max_acceleration_m_s2 = 0.0;
  bool warm_started = false;
  double setup_time_s = 0.0;
  double optimize_time_s = 0.0;
  double check_time_s = 0.0;
  double total_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status == TrajectoryStatus::kOk; }
};

/// Optimises a trajectory for `problem` against `field`. Times are measured on `clock`.
[[nodiscard]] TrajectoryResult OptimizeTrajectory(const TrajectoryProblem& problem, const DistanceField& field,
                                                  const TrajectoryOptimizerOptions& options, const Clock& clock);

/// Dense check of a trajectory: minimum clearance, maximum speed and acceleration.
struct TrajectoryCheck {
  double min_clearance_m = 0.0;
  double min_clearance_time_s = 0.0;
  double max_speed_m_s = 0.0;
  double max_acceleration_m_s2 = 0.0;
  /// With a safety margin given: the first sample time with clearance >= margin (infinity if
  /// never), and the smallest clearance before and from that time on.
  double escape_time_s = 0.0;
  double min_clearance_before_escape_m = 0.0;
  double min_clearance_after_escape_m = 0.0;
};
/// `safety_margin_m` only feeds the escape fields (0 = every sample is "after escape").
[[nodiscard]] TrajectoryCheck CheckTrajectory(const UniformBspline& trajectory, const DistanceField& field,
                                              double step_s, double safety_margin_m = 0.0);

}  // namespace airhunt::planning
