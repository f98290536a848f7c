#pragma once
/// @file
/// The paper's episode metrics (§VI-A) computed from a flown trajectory: SR and OSR with a
/// distance threshold (5 m), SPL = S · l / max(p, l), DTG, FT and the failure reason. Distances to
/// the target are measured to its bounding box (sim::DistanceToObject), as the success test is.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::sim {

/// Why an episode ended, in the paper's failure-breakdown categories (§VI-D) plus `timeout`
/// (the sim-time limit). The names are those of the mission helper's episode runner.
enum class FailureReason {
  kSuccess = 0,   ///< stopped within the threshold of the right object
  kCollision,     ///< the drone's sphere touched geometry
  kMaxSteps,      ///< the VLM query budget (50) ran out before the target was found
  kWrongObject,   ///< stopped, but not within the threshold of the target
  kTimeout,       ///< the sim-time limit ran out
};
inline constexpr int kFailureReasonCount = 5;

/// "success", "collision", "max_steps", "wrong_object", "timeout".
[[nodiscard]] const char* FailureReasonName(FailureReason reason);
/// Inverse of FailureReasonName; nullopt when unknown.
[[nodiscard]] std::optional<FailureReason> FailureReasonFromName(std::string_view name);

/// How the mission said it ended (what the drone did, before any judgement of success).
enum class Termination {
  kStopped = 0,  ///< the mission declared the target found and stopped
  kCollision,
  kQueryBudget,  ///< VLM query budget exhausted
  kTimeLimit,
};

struct MetricsOptions {
  /// SR/OSR threshold [m] (paper §VI-A: 5 m).
  double success_radius_m = 5.0;
  /// Trajectory segments are sampled at most this far apart for OSR (between logged samples the
  /// drone may pass closer than at either end).
  double osr_sample_step_m = 0.25;
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, MetricsOptions& o);

/// What the metrics need from a flown episode.
struct MetricsInput {
  /// Positions from take-off to stop, in time order (at least the start). The last one is
  /// where the drone stopped.
  std::vector<Vec3d> trajectory_W;
  Termination termination = Termination::kStopped;
  /// Take-off to stop, VLM inference time included [s] (paper's FT).
  double flight_time_s = 0.0;
  /// Length of the shortest collision-free path from the start to within the threshold of the
  /// target (sim::ShortestPathToTarget), the `l` of SPL [m]; must be >= 0.
  double shortest_path_m = 0.0;
};

/// The per-episode metrics. SR, OSR and SPL are in [0, 1] per episode; suites average them.
struct EpisodeMetrics {
  bool success = false;         ///< SR term
  bool oracle_success = false;  ///< OSR term
  double spl = 0.0;
  double dtg_m = 0.0;           ///< distance from the stop point to the target's box
  double ft_s = 0.0;
  double path_length_m = 0.0;   ///< `p`: length of the flown trajectory
  double shortest_path_m = 0.0; ///< `l`
  double min_distance_m = 0.0;  ///< closest approach to the target's box
  FailureReason failure = FailureReason::kSuccess;
};

/// Polyline length [m].
[[nodiscard]] double PathLength(const std::vector<Vec3d>& points_W);

/// Computes the metrics. Success needs both a declared stop and DTG <= threshold: a drone that
/// times out next to the target did not find it. A collision is a collision even if it happened
/// within the threshold. Errors (kInvalidArgument): empty trajectory, negative or non-finite
/// shortest_path_m / flight_time_s, invalid options.
[[nodiscard]] Result<EpisodeMetrics> ComputeMetrics(const MetricsInput& input, const world::SceneObject& target,
                                                    const MetricsOptions& options = {});

}  // namespace airhunt::sim
