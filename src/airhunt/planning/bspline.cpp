#include "airhunt/planning/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace airhunt::planning {

UniformBspline::UniformBspline(std::vector<Vec3d> control_points, int degree, double knot_span_s)
    : degree_(degree), knot_span_s_(knot_span_s) {
  if (degree < 0 || degree > 5) throw std::invalid_argument(fmt::format("UniformBspline: degree must be in [0, 5], got {}", degree));
  if (!(knot_span_s > 0.0) || !std::isfinite(knot_span_s)) {
    throw std::invalid_argument(fmt::format("UniformBspline: knot_span_s must be > 0 and finite, got {}", knot_span_s));
  }
  if (static_cast<int>(control_points.size()) <= degree) {
    throw std::invalid_argument(fmt::format("UniformBspline: a degree-{} spline needs more than {} control points, got {}",
                                            degree, degree, control_points.size()));
  }
  derivative_points_.reserve(static_cast<std::size_t>(degree) + 1);
  derivative_points_.push_back(std::move(control_points));
  for (int k = 1; k <= degree; ++k) {
    const std::vector<Vec3d>& prev = derivative_points_.back();
    std::vector<Vec3d> d(prev.size() - 1);
    for (std::size_t i = 0; i + 1 < prev.size(); ++i) d[i] = (prev[i + 1] - prev[i]) / knot_span_s;
    derivative_points_.push_back(std::move(d));
  }
}

int UniformBspline::num_segments() const {
  return empty() ? 0 : static_cast<int>(derivative_points_[0].size()) - degree_;
}

const std::vector<Vec3d>& UniformBspline::control_points() const {
  static const std::vector<Vec3d> kEmpty;
  return empty() ? kEmpty : derivative_points_[0];
}

const std::vector<Vec3d>& UniformBspline::DerivativeControlPoints(int order) const {
  if (order < 0 || order > degree_ || empty()) {
    throw std::invalid_argument(fmt::format("DerivativeControlPoints: order {} not in [0, {}]", order, degree_));
  }
  return derivative_points_[static_cast<std::size_t>(order)];
}

UniformBspline UniformBspline::Derivative(int order) const {
  return UniformBspline(DerivativeControlPoints(order), degree_ - order, knot_span_s_);
}

double UniformBspline::Duration() const { return num_segments() * knot_span_s_; }

Vec3d UniformBspline::Evaluate(double t_s, int order) const {
  if (empty()) throw std::logic_error("UniformBspline::Evaluate on an empty spline");
  if (order < 0) throw std::invalid_argument(fmt::format("Evaluate: negative derivative order {}", order));
  if (order > degree_) return Vec3d::Zero();
  const double dt = knot_span_s_;
  const int segments = num_segments();
  const double t = std::clamp(t_s, 0.0, segments * dt);
  const int span = std::clamp(static_cast<int>(std::floor(t / dt)), 0, segments - 1);
  const int q = degree_ - order;
  const std::vector<Vec3d>& pts = derivative_points_[static_cast<std::size_t>(order)];
  // De Boor on the knots w_i = (i - q) dt of the derivative curve; the span [w_l, w_{l+1}] with
  // l = q + span covers t and involves points span .. span + q.
  std::array<Vec3d, 6> d;
  for (int j = 0; j <= q; ++j) d[static_cast<std::size_t>(j)] = pts[static_cast<std::size_t>(span + j)];
  const int l = q + span;
  auto knot = [&](int i) { return (i - q) * dt; };
  for (int r = 1; r <= q; ++r) {
    for (int j = q; j >= r; --j) {
      const double lo = knot(j + l - q);
      const double hi = knot(j + 1 + l - r);
      const double alpha = (t - lo) / (hi - lo);
      d[static_cast<std::size_t>(j)] = (1.0 - alpha) * d[static_cast<std::size_t>(j - 1)] + alpha * d[static_cast<std::size_t>(j)];
    }
  }
  return d[static_cast<std::size_t>(q)];
}

KinematicState UniformBspline::StateAt(double t_s) const {
  KinematicState s;
  s.p_W = Evaluate(t_s, 0);
  s.v_W = Evaluate(t_s, 1);
  s.a_W = Evaluate(t_s, 2);
  return s;
}

std::vector<Vec3d> UniformBspline::Sample(double step_s) const {
  if (!(step_s > 0.0)) throw std::invalid_argument(fmt::format("Sample: step_s must be > 0, got {}", step_s));
  std::vector<Vec3d> out;
  if (empty()) return out;
  const double duration = Duration();
  const int n = static_cast<int>(std::floor(duration / step_s));
  out.reserve(static_cast<std::size_t>(n) + 2);
  for (int i = 0; i <= n; ++i) out.push_back(Position(i * step_s));
  if (n * step_s < duration - 1e-12) out.push_back(Position(duration));
  return out;
}

double UniformBspline::MaxDerivativeBound(int order) const {
  double m = 0.0;
  for (const Vec3d& q : DerivativeControlPoints(order)) m = std::max(m, q.norm());
  return m;
}

std::array<Vec3d, 3> CubicStartControlPoints(const KinematicState& s, double knot_span_s) {
  // p = (Q0 + 4 Q1 + Q2) / 6, v = (Q2 - Q0) / (2 dt), a = (Q0 - 2 Q1 + Q2) / dt^2.
  const double dt = knot_span_s;
  const Vec3d q1 = s.p_W - s.a_W * dt * dt / 6.0;
  const Vec3d q0 = q1 - s.v_W * dt + s.a_W * dt * dt / 2.0;
  const Vec3d q2 = q1 + s.v_W * dt + s.a_W * dt * dt / 2.0;
  return {q0, q1, q2};
}

std::array<double, 4> CubicBasisWeights(double u) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double v = 1.0 - u;
  return {v * v * v / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0, (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0};
}

}  // namespace airhunt::planning
