#pragma once
/// @file
/// Yaw trajectory for a flight segment: turn towards the viewpoint's yaw, optionally looking
/// along the direction of travel first (it maps the space the drone is about to enter), never
/// faster than omega_max (DESIGN.md §6: 0.9 rad/s). Angles wrap: the turn takes the short way.

#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/planning/bspline.hpp"

namespace airhunt::planning {

enum class YawMode {
  kTowardsGoal,  ///< turn to the goal yaw right away
  kAlongPath,    ///< face the direction of travel, then turn to the goal yaw in time to arrive with it
};

struct YawPlannerOptions {
  double max_yaw_rate_rad_s = 0.9;  ///< omega_max
  YawMode mode = YawMode::kAlongPath;
  double sample_step_s = 0.05;  ///< resolution of the yaw profile
  /// Below this speed the direction of travel is undefined and the previous target is kept.
  double min_heading_speed_m_s = 0.3;
  /// Look this far ahead on the trajectory for the direction of travel (smooths corners).
  double look_ahead_s = 0.5;
  /// Start the final turn this much earlier than the pure rate-limited time (1 = just in time).
  double final_turn_time_factor = 1.3;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, YawPlannerOptions& o);

/// Yaw sampled at a fixed step, stored unwrapped (continuous) so rates are simple differences.
class YawTrajectory {
 public:
  YawTrajectory() = default;
  /// Throws std::invalid_argument for an empty sample list or step <= 0.
  YawTrajectory(std::vector<double> unwrapped_yaw_rad, double step_s);
  [[nodiscard]] bool empty() const { return yaw_.empty(); }
  [[nodiscard]] double Duration() const;
  /// Yaw wrapped to (-pi, pi], linearly interpolated; clamped to [0, Duration()].
  [[nodiscard]] double Yaw(double t_s) const;
  /// Continuous (unwrapped) yaw.
  [[nodiscard]] double UnwrappedYaw(double t_s) const;
  /// Yaw rate on the sample interval containing t (0 after the end).
  [[nodiscard]] double YawRate(double t_s) const;
  [[nodiscard]] double step_s() const { return step_s_; }
  [[nodiscard]] const std::vector<double>& samples() const { return yaw_; }

 private:
  std::vector<double> yaw_;
  double step_s_ = 0.05;
};

struct YawPlanResult {
  bool ok = false;
  std::string message;
  YawTrajectory yaw;
  /// Time when the goal yaw is reached (may exceed the position trajectory's duration when the
  /// turn is longer than the flight: the drone then turns in place at the goal).
  double goal_reached_time_s = 0.0;
};

/// Plans yaw from `start_yaw_rad` to `goal_yaw_rad` over the position trajectory `path`
/// (may be empty: a turn in place). The profile lasts at least path.Duration().
[[nodiscard]] YawPlanResult PlanYaw(double start_yaw_rad, double goal_yaw_rad, const UniformBspline& path,
                                    const YawPlannerOptions& options);

}  // namespace airhunt::planning
