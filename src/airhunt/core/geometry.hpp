#pragma once
/// @file
/// Eigen aliases and small geometric types. Frame names follow Drake: `p_WB` is the position of
/// body B in world frame W, `X_WB` the pose of B in W. The world frame is z-up, metres, radians.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace airhunt {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Mat3d = Eigen::Matrix3d;
using Quatd = Eigen::Quaterniond;
using Iso3d = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
[[nodiscard]] inline double WrapAngle(double a_rad) {
  a_rad = std::fmod(a_rad + kPi, 2.0 * kPi);
  if (a_rad <= 0.0) a_rad += 2.0 * kPi;
  return a_rad - kPi;
}

/// Smallest absolute difference between two angles, in [0, pi].
[[nodiscard]] inline double AngleDistance(double a_rad, double b_rad) {
  return std::abs(WrapAngle(a_rad - b_rad));
}

/// A flat drone pose: position and heading (yaw about +z). Roll and pitch are not planned.
struct PoseYaw {
  Vec3d p_W = Vec3d::Zero();
  double yaw_rad = 0.0;
};

/// Axis-aligned box; empty when min > max on any axis.
struct Aabb {
  Vec3d min = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d max = Vec3d::Constant(-std::numeric_limits<double>::infinity());

  Aabb() = default;
  Aabb(const Vec3d& lo, const Vec3d& hi) : min(lo), max(hi) {}

  [[nodiscard]] bool IsEmpty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] bool Contains(const Vec3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  [[nodiscard]] bool Intersects(const Aabb& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
  void Extend(const Vec3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& o) {
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  [[nodiscard]] Vec3d Center() const { return 0.5 * (min + max); }
  [[nodiscard]] Vec3d Size() const { return max - min; }
};

}  // namespace airhunt
