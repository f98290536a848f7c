#pragma once
/// @file
/// Drone dynamics: a point mass with a heading, stepped at a fixed rate, tracking a
/// position / velocity / acceleration / yaw reference (e.g. sampled from a B-spline) under the
/// paper's limits (§VI-A): |v| ≤ v_max = 2.0 m/s, |a| ≤ a_max = 1.5 m/s², |ω| ≤ 0.9 rad/s.
/// The tracker is a cascade: position error → desired velocity (clamped to v_max) → desired
/// acceleration (clamped to a_max); yaw error → yaw rate (clamped to ω_max). The limits hold
/// after every step whatever the reference does.

#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"

namespace airhunt::sim {

struct DroneOptions {
  double v_max_m_s = 2.0;           ///< paper §VI-A
  double a_max_m_s2 = 1.5;          ///< paper §VI-A
  double yaw_rate_max_rad_s = 0.9;  ///< paper §VI-A
  double rate_hz = 100.0;           ///< physics step rate
  double kp_position = 1.0;         ///< [1/s] position error → velocity; not in the paper
  double kp_velocity = 3.0;         ///< [1/s] velocity error → acceleration; not in the paper
  double kp_yaw = 2.5;              ///< [1/s] yaw error → yaw rate; not in the paper
  double radius_m = 0.3;            ///< collision sphere radius (a ~0.5 m quadrotor with margin)
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, DroneOptions& o);

struct DroneState {
  double t_s = 0.0;
  Vec3d p_W = Vec3d::Zero();
  Vec3d v_W = Vec3d::Zero();
  Vec3d a_W = Vec3d::Zero();  ///< acceleration applied during the last step
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
  [[nodiscard]] PoseYaw Pose() const { return {p_W, yaw_rad}; }
};

/// What the drone is asked to do now. Velocity and acceleration are feed-forward terms.
struct DroneReference {
  Vec3d p_W = Vec3d::Zero();
  Vec3d v_W = Vec3d::Zero();
  Vec3d a_W = Vec3d::Zero();
  double yaw_rad = 0.0;
  /// Hover at a pose (zero feed-forward).
  [[nodiscard]] static DroneReference Hold(const PoseYaw& pose) { return {pose.p_W, Vec3d::Zero(), Vec3d::Zero(), pose.yaw_rad}; }
};

/// Advances the state by one step of 1 / rate_hz. Throws std::invalid_argument on invalid options.
[[nodiscard]] DroneState StepDrone(const DroneState& state, const DroneReference& reference, const DroneOptions& options);

}  // namespace airhunt::sim
