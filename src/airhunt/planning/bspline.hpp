#pragma once
/// @file
/// Uniform B-splines in 3D: evaluation of position and derivatives, derivative control points,
/// sampling, and the cubic start/end conditions used to keep replanned trajectories continuous.

#include <array>
#include <vector>

#include "airhunt/core/geometry.hpp"

namespace airhunt::planning {

/// Position, velocity and acceleration of the drone at one instant (world frame).
struct KinematicState {
  Vec3d p_W = Vec3d::Zero();
  Vec3d v_W = Vec3d::Zero();
  Vec3d a_W = Vec3d::Zero();
};

/// A uniform B-spline of degree `p` with control points Q_0..Q_{N-1} and knot span `dt`.
/// Knots are u_j = (j - p) dt, so the curve is defined on t in [0, (N - p) dt]; queries outside
/// that interval are clamped to it. Derivative curves are again uniform B-splines of one degree
/// less with control points (Q_{i+1} - Q_i) / dt, and by the convex-hull property their control
/// points bound the derivative on the whole curve.
class UniformBspline {
 public:
  /// An empty spline (Duration() == 0, empty() == true).
  UniformBspline() = default;
  /// Throws std::invalid_argument unless 0 <= degree <= 5, control_points.size() > degree and
  /// knot_span_s > 0 (finite).
  UniformBspline(std::vector<Vec3d> control_points, int degree, double knot_span_s);

  [[nodiscard]] bool empty() const { return derivative_points_.empty(); }
  [[nodiscard]] int degree() const { return degree_; }
  [[nodiscard]] double knot_span_s() const { return knot_span_s_; }
  [[nodiscard]] int num_segments() const;
  [[nodiscard]] const std::vector<Vec3d>& control_points() const;
  /// Control points of the `order`-th derivative (order <= degree); order 0 = control_points().
  [[nodiscard]] const std::vector<Vec3d>& DerivativeControlPoints(int order) const;
  /// The `order`-th derivative as a spline of its own (throws std::invalid_argument if order > degree).
  [[nodiscard]] UniformBspline Derivative(int order = 1) const;

  /// Length of the time domain [0, Duration()].
  [[nodiscard]] double Duration() const;
  /// The `order`-th time derivative at t (zero for order > degree). Throws std::logic_error on an empty spline.
  [[nodiscard]] Vec3d Evaluate(double t_s, int order = 0) const;
  [[nodiscard]] Vec3d Position(double t_s) const { return Evaluate(t_s, 0); }
  [[nodiscard]] Vec3d Velocity(double t_s) const { return Evaluate(t_s, 1); }
  [[nodiscard]] Vec3d Acceleration(double t_s) const { return Evaluate(t_s, 2); }
  [[nodiscard]] Vec3d Jerk(double t_s) const { return Evaluate(t_s, 3); }
  [[nodiscard]] KinematicState StateAt(double t_s) const;

  /// Positions at t = 0, step, 2 step, ... and always at Duration(). Throws for step_s <= 0.
  [[nodiscard]] std::vector<Vec3d> Sample(double step_s) const;
  /// Largest norm of the `order`-th derivative control points: an upper bound of |d^order p/dt^order|.
  [[nodiscard]] double MaxDerivativeBound(int order) const;

 private:
  int degree_ = 0;
  double knot_span_s_ = 1.0;
  // derivative_points_[k] holds the control points of the k-th derivative, k = 0..degree.
  std::vector<std::vector<Vec3d>> derivative_points_;
};

/// The three leading control points of a uniform cubic B-spline with knot span dt whose curve
/// starts exactly in state `s` (position, velocity and acceleration): continuity at replans.
/// The same points reversed, with the velocity negated, give the last three for an end state.
[[nodiscard]] std::array<Vec3d, 3> CubicStartControlPoints(const KinematicState& s, double knot_span_s);

/// Cubic uniform B-spline basis weights at normalised span position u in [0, 1]: the point at
/// t = (span + u) dt is sum_j w[j] Q_{span + j}.
[[nodiscard]] std::array<double, 4> CubicBasisWeights(double u);

}  // namespace airhunt::planning
