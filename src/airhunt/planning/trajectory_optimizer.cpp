#include "airhunt/planning/trajectory_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>

namespace airhunt::planning {

std::string TrajectoryOptimizerOptions::Validate() const {
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(max_velocity_m_s)) return FieldError("max_velocity_m_s", max_velocity_m_s, "must be > 0");
  if (!positive(max_acceleration_m_s2)) {
    return FieldError("max_acceleration_m_s2", max_acceleration_m_s2, "must be > 0");
  }
  if (!(safety_margin_m >= 0.0)) return FieldError("safety_margin_m", safety_margin_m, "must be >= 0");
  if (!(clearance_buffer_m >= 0.0)) return FieldError("clearance_buffer_m", clearance_buffer_m, "must be >= 0");
  if (!(initial_speed_fraction > 0.0 && initial_speed_fraction <= 1.0)) {
    return FieldError("initial_speed_fraction", initial_speed_fraction, "must be in (0, 1]");
  }
  if (!(initial_acceleration_fraction > 0.0 && initial_acceleration_fraction <= 1.0)) {
    return FieldError("initial_acceleration_fraction", initial_acceleration_fraction, "must be in (0, 1]");
  }
  if (!positive(control_point_spacing_m)) {
    return FieldError("control_point_spacing_m", control_point_spacing_m, "must be > 0");
  }
  if (!(smoothness_weight >= 0.0)) return FieldError("smoothness_weight", smoothness_weight, "must be >= 0");
  if (!(clearance_weight >= 0.0)) return FieldError("clearance_weight", clearance_weight, "must be >= 0");
  if (!(feasibility_weight >= 0.0)) return FieldError("feasibility_weight", feasibility_weight, "must be >= 0");
  if (clearance_samples_per_span < 1 || clearance_samples_per_span > 20) {
    return FieldError("clearance_samples_per_span", clearance_samples_per_span, "must be in [1, 20]");
  }
  if (max_iterations < 1) return FieldError("max_iterations", max_iterations, "must be >= 1");
  if (!(relative_tolerance >= 0.0)) return FieldError("relative_tolerance", relative_tolerance, "must be >= 0");
  if (lbfgs_memory < 1 || lbfgs_memory > 100) return FieldError("lbfgs_memory", lbfgs_memory, "must be in [1, 100]");
  if (max_time_reallocations < 0) {
    return FieldError("max_time_reallocations", max_time_reallocations, "must be >= 0");
  }
  if (!(limit_tolerance >= 0.0 && limit_tolerance < 1.0)) {
    return FieldError("limit_tolerance", limit_tolerance, "must be in [0, 1)");
  }
  if (!positive(check_step_s)) return FieldError("check_step_s", check_step_s, "must be > 0");
  if (!(time_budget_s >= 0.0)) return FieldError("time_budget_s", time_budget_s, "must be >= 0");
  if (!(start_escape_time_s >= 0.0)) return FieldError("start_escape_time_s", start_escape_time_s, "must be >= 0");
  if (!(start_escape_slack_m >= 0.0)) {
    return FieldError("start_escape_slack_m", start_escape_slack_m, "must be >= 0");
  }
  if (!(warm_start_goal_tolerance_m >= 0.0)) {
    return FieldError("warm_start_goal_tolerance_m", warm_start_goal_tolerance_m, "must be >= 0");
  }
  return "";
}

void VisitFields(FieldVisitor& v, TrajectoryOptimizerOptions& o) {
  v.Field("max_velocity_m_s", &o.max_velocity_m_s, "v_max [m/s]");
  v.Field("max_acceleration_m_s2", &o.max_acceleration_m_s2, "a_max [m/s^2]");
  v.Field("safety_margin_m", &o.safety_margin_m, "hard minimum obstacle distance of the drone centre [m]");
  v.Field("clearance_buffer_m", &o.clearance_buffer_m, "penalty starts this far beyond the margin [m]");
  v.Field("initial_speed_fraction", &o.initial_speed_fraction, "initial cruise speed / v_max");
  v.Field("initial_acceleration_fraction", &o.initial_acceleration_fraction, "initial acceleration / a_max");
  v.Field("control_point_spacing_m", &o.control_point_spacing_m, "nominal control point spacing [m]");
  v.Enum("smoothness", &o.smoothness, {{"jerk", SmoothnessCost::kJerk}, {"acceleration", SmoothnessCost::kAcceleration}},
         "smoothness cost");
  v.Field("smoothness_weight", &o.smoothness_weight, "weight of the smoothness term");
  v.Field("clearance_weight", &o.clearance_weight, "weight of the ESDF clearance term");
  v.Field("feasibility_weight", &o.feasibility_weight, "weight of the velocity/acceleration terms");
  v.Field("clearance_samples_per_span", &o.clearance_samples_per_span, "curve samples per knot span for clearance");
  v.Field("max_iterations", &o.max_iterations, "objective evaluations per solve");
  v.Field("relative_tolerance", &o.relative_tolerance, "L-BFGS relative tolerance on x and f");
  v.Field("lbfgs_memory", &o.lbfgs_memory, "L-BFGS stored correction pairs");
  v.Field("max_time_reallocations", &o.max_time_reallocations, "knot-span stretches when limits are exceeded");
  v.Field("limit_tolerance", &o.limit_tolerance, "relative tolerance on the limits in the final check");
  v.Field("check_step_s", &o.check_step_s, "dense final check step [s]");
  v.Field("time_budget_s", &o.time_budget_s, "time budget [s] (0 = none)");
  v.Field("start_escape_time_s", &o.start_escape_time_s, "time allowed to leave the margin from a start inside it [s]");
  v.Field("start_escape_slack_m", &o.start_escape_slack_m, "how much closer than the start the escape may come [m]");
  v.Field("warm_start_goal_tolerance_m", &o.warm_start_goal_tolerance_m, "warm start only when it ends this close to the goal [m]");
}

const char* TrajectoryStatusName(TrajectoryStatus s) {
  switch (s) {
    case TrajectoryStatus::kOk: return "ok";
    case TrajectoryStatus::kInvalidInput: return "invalid_input";
    case TrajectoryStatus::kUnsafe: return "unsafe";
    case TrajectoryStatus::kInfeasible: return "infeasible";
    case TrajectoryStatus::kOptimizerFailure: return "optimizer_failure";
    case TrajectoryStatus::kTimeout: return "timeout";
  }
  return "unknown";
}

TrajectoryCheck CheckTrajectory(const UniformBspline& trajectory, const DistanceField& field, double step_s,
                                double safety_margin_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  TrajectoryCheck c;
  c.min_clearance_m = kInf;
  c.escape_time_s = kInf;
  c.min_clearance_before_escape_m = kInf;
  c.min_clearance_after_escape_m = kInf;
  if (trajectory.empty()) return c;
  const double duration = trajectory.Duration();
  const double dt = trajectory.knot_span_s();
  // Samples are visited in time order first (the escape time needs it), knots afterwards.
  auto visit = [&](double t) {
    const double d = field.Distance(trajectory.Position(t), nullptr);
    if (d < c.min_clearance_m) {
      c.min_clearance_m = d;
      c.min_clearance_time_s = t;
    }
    if (c.escape_time_s == kInf && d >= safety_margin_m) c.escape_time_s = t;
    if (t < c.escape_time_s) {
      c.min_clearance_before_escape_m = std::min(c.min_clearance_before_escape_m, d);
    } else {
      c.min_clearance_after_escape_m = std::min(c.min_clearance_after_escape_m, d);
    }
    c.max_speed_m_s = std::max(c.max_speed_m_s, trajectory.Velocity(t).norm());
    c.max_acceleration_m_s2 = std::max(c.max_acceleration_m_s2, trajectory.Acceleration(t).norm());
  };
  const int n = static_cast<int>(std::ceil(duration / step_s));
  for (int i = 0; i <= n; ++i) visit(std::min(duration, i * step_s));
  // Knots too: the acceleration of a cubic is piecewise linear, so its maximum sits on a knot.
  for (int k = 0; k <= trajectory.num_segments(); ++k) visit(k * dt);
  return c;
}

namespace {

/// Arc-length parametrised polyline.
class Polyline {
 public:
  explicit Polyline(std::vector<Vec3d> pts) : pts_(std::move(pts)) {
    cumulative_.push_back(0.0);
    for (std::size_t i = 1; i < pts_.size(); ++i) cumulative_.push_back(cumulative_.back() + (pts_[i] - pts_[i - 1]).norm());
  }
  [[nodiscard]] double Length() const { return cumulative_.back(); }
  [[nodiscard]] Vec3d At(double s) const {
    if (s <= 0.0) return pts_.front();
    if (s >= Length()) return pts_.back();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
    const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin());  // cumulative_[i-1] <= s < cumulative_[i]
    const double seg = cumulative_[i] - cumulative_[i - 1];
    const double f = seg > 0.0 ? (s - cumulative_[i - 1]) / seg : 0.0;
    return pts_[i - 1] + f * (pts_[i] - pts_[i - 1]);
  }
  [[nodiscard]] Vec3d StartDirection() const {
    for (std::size_t i = 1; i < pts_.size(); ++i) {
      const Vec3d d = pts_[i] - pts_[0];
      if (d.norm() > 1e-6) return d.normalized();
    }
    return Vec3d::Zero();
  }

 private:
  std::vector<Vec3d> pts_;
  std::vector<double> cumulative_;
};

/// Trapezoidal speed profile along a length L: from v0 up to (at most) vc at rate a, down to rest.
struct SpeedProfile {
  double v0 = 0, vp = 0, a_up = 1, a_down = 1, t1 = 0, t2 = 0, t3 = 0, d1 = 0, d2 = 0;

  SpeedProfile(double length, double v0_in, double vc, double a) {
    v0 = std::clamp(v0_in, 0.0, vc);
    a_up = a;
    a_down = a;
    if (length <= 1e-9) return;
    if (v0 * v0 / (2.0 * a) >= length) {  // cannot stop in time at rate a: brake harder (caller checks limits)
      vp = v0;
      a_down = v0 * v0 / (2.0 * length);
      t3 = v0 / a_down;
      return;
    }
    const double d_up = (vc * vc - v0 * v0) / (2.0 * a);
    const double d_down = vc * vc / (2.0 * a);
    vp = d_up + d_down <= length ? vc : std::sqrt((2.0 * a * length + v0 * v0) / 2.0);
    t1 = (vp - v0) / a;
    d1 = (vp * vp - v0 * v0) / (2.0 * a);
    t3 = vp / a;
    d2 = length - d1 - vp * vp / (2.0 * a);
    t2 = d2 / vp;
  }
  [[nodiscard]] double Duration() const { return t1 + t2 + t3; }
  [[nodiscard]] double ArcLength(double t) const {
    if (t <= 0.0) return 0.0;
    if (t < t1) return v0 * t + 0.5 * a_up * t * t;
    if (t < t1 + t2) return d1 + vp * (t - t1);
    const double tau = std::min(t - t1 - t2, t3);
    return d1 + d2 + vp * tau - 0.5 * a_down * tau * tau;
  }
};

struct CostContext {
  const DistanceField* field = nullptr;
  const TrajectoryOptimizerOptions* options = nullptr;
  std::vector<Vec3d> q;  // all control points; entries 3 .. N-4 are the variables
  double dt = 1.0;
  int evaluations = 0;
  const Deadline* deadline = nullptr;
  nlopt::opt* opt = nullptr;
  std::vector<Vec3d> grad_q;
  // A start inside the margin: the clearance threshold ramps up from the start clearance over
  // start_escape_time_s, instead of asking for an instant jump out.
  double start_clearance_m = std::numeric_limits<double>::infinity();

  [[nodiscard]] int NumVariablesPoints() const { return static_cast<int>(q.size()) - 6; }

  void Unpack(const double* x) {
    for (int i = 0; i < NumVariablesPoints(); ++i) q[static_cast<std::size_t>(i + 3)] = Vec3d(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  }

  double Evaluate() {
    const TrajectoryOptimizerOptions& o = *options;
    const int n = static_cast<int>(q.size());
    grad_q.assign(q.size(), Vec3d::Zero());
    double cost = 0.0;
    // Smoothness on control-point differences (Zhou 2019, eq. 6: elastic-band form).
    if (o.smoothness == SmoothnessCost::kJerk) {
      for (int i = 0; i + 3 < n; ++i) {
        const Vec3d j = q[i + 3] - 3.0 * q[i + 2] + 3.0 * q[i + 1] - q[i];
        cost += o.smoothness_weight * j.squaredNorm();
        const Vec3d g = 2.0 * o.smoothness_weight * j;
        grad_q[i + 3] += g;
        grad_q[i + 2] -= 3.0 * g;
        grad_q[i + 1] += 3.0 * g;
        grad_q[i] -= g;
      }
    } else {
      for (int i = 0; i + 2 < n; ++i) {
        const Vec3d a = q[i + 2] - 2.0 * q[i + 1] + q[i];
        cost += o.smoothness_weight * a.squaredNorm();
        const Vec3d g = 2.0 * o.smoothness_weight * a;
        grad_q[i + 2] += g;
        grad_q[i + 1] -= 2.0 * g;
        grad_q[i] += g;
      }
    }
    // Clearance on points of the curve itself, gradient spread by the basis weights.
    const double threshold = o.safety_margin_m + o.clearance_buffer_m;
    const int spans = n - 3;
    const int samples = o.clearance_samples_per_span;
    const bool ramp = start_clearance_m < threshold && o.start_escape_time_s > 0.0;
    for (int s = 0; s < spans; ++s) {
      for (int k = 0; k < samples; ++k) {
        const double u = static_cast<double>(k) / samples;
        double sample_threshold = threshold;
        if (ramp) {
          // Quadratic, like a departure from rest: a linear ramp would ask for a jump at t = 0.
          const double r = std::min(1.0, (s + u) * dt / o.start_escape_time_s);
          const double f = r * r;
          sample_threshold = start_clearance_m + f * (threshold - start_clearance_m);
        }
        const std::array<double, 4> w = CubicBasisWeights(u);
        const Vec3d p = w[0] * q[s] + w[1] * q[s + 1] + w[2] * q[s + 2] + w[3] * q[s + 3];
        Vec3d g_d;
        const double d = field->Distance(p, &g_d);
        if (d >= sample_threshold) continue;
        const double e = sample_threshold - d;
        cost += o.clearance_weight * e * e;
        const Vec3d g = -2.0 * o.clearance_weight * e * g_d;
        for (int j = 0; j < 4; ++j) grad_q[s + j] += w[static_cast<std::size_t>(j)] * g;
      }
    }
    // Feasibility: velocity and acceleration control points beyond the limits (convex hull).
    const double v_lim = o.max_velocity_m_s * dt;
    for (int i = 0; i + 1 < n; ++i) {
      const Vec3d d = q[i + 1] - q[i];
      const double len = d.norm();
      if (len <= v_lim) continue;
      const double e = len - v_lim;
      cost += o.feasibility_weight * e * e;
      const Vec3d g = 2.0 * o.feasibility_weight * e * d / len;
      grad_q[i + 1] += g;
      grad_q[i] -= g;
    }
    const double a_lim = o.max_acceleration_m_s2 * dt * dt;
    for (int i = 0; i + 2 < n; ++i) {
      const Vec3d d = q[i + 2] - 2.0 * q[i + 1] + q[i];
      const double len = d.norm();
      if (len <= a_lim) continue;
      const double e = len - a_lim;
      cost += o.feasibility_weight * e * e;
      const Vec3d g = 2.0 * o.feasibility_weight * e * d / len;
      grad_q[i + 2] += g;
      grad_q[i + 1] -= 2.0 * g;
      grad_q[i] += g;
    }
    return cost;
  }

  static double Objective(unsigned n_vars, const double* x, double* grad, void* data) {
    auto* self = static_cast<CostContext*>(data);
    ++self->evaluations;
    self->Unpack(x);
    const double cost = self->Evaluate();
    if (grad != nullptr) {
      for (unsigned i = 0; i < n_vars / 3; ++i) {
        const Vec3d& g = self->grad_q[i + 3];
        grad[3 * i] = g.x();
        grad[3 * i + 1] = g.y();
        grad[3 * i + 2] = g.z();
      }
    }
    if (self->deadline != nullptr && self->deadline->Expired()) self->opt->force_stop();
    return cost;
  }
};

bool AllFinite(const KinematicState& s) { return s.p_W.allFinite() && s.v_W.allFinite() && s.a_W.allFinite(); }

void SetFixedPoints(const KinematicState& start, const Vec3d& goal, double dt, std::vector<Vec3d>* q) {
  const std::array<Vec3d, 3> head = CubicStartControlPoints(start, dt);
  const std::size_t n = q->size();
  for (std::size_t i = 0; i < 3; ++i) {
    (*q)[i] = head[i];
    (*q)[n - 1 - i] = goal;  // at rest: p = goal, v = a = 0
  }
}

TrajectoryResult Finish(TrajectoryResult r, const Stopwatch& total) {
  r.total_time_s = total.ElapsedSeconds();
  return r;
}

}  // namespace

TrajectoryResult OptimizeTrajectory(const TrajectoryProblem& problem, const DistanceField& field,
                                    const TrajectoryOptimizerOptions& options, const Clock& clock) {
  const Stopwatch total(clock);
  TrajectoryResult result;
  if (const std::string why = options.Validate(); !why.empty()) {
    result.message = "trajectory optimizer options: " + why;
    return Finish(result, total);
  }
  if (!AllFinite(problem.start) || !problem.goal_W.allFinite()) {
    result.message = "start state or goal is not finite";
    return Finish(result, total);
  }
  for (const Vec3d& p : problem.guide_path_W) {
    if (!p.allFinite()) {
      result.message = "guide path holds a non-finite point";
      return Finish(result, total);
    }
  }
  const Deadline deadline = options.time_budget_s > 0.0 ? Deadline(clock, options.time_budget_s) : Deadline();

  // --- Initial control points and knot span.
  const double v_cruise = options.initial_speed_fraction * options.max_velocity_m_s;
  const double a_cruise = options.initial_acceleration_fraction * options.max_acceleration_m_s2;
  double dt = options.control_point_spacing_m / v_cruise;
  std::vector<Vec3d> q;
  const bool warm = problem.warm_start != nullptr && !problem.warm_start->empty() &&
                    problem.warm_start->degree() == 3 &&
                    (problem.warm_start->Position(problem.warm_start->Duration()) - problem.goal_W).norm() <=
                        options.warm_start_goal_tolerance_m &&
                    problem.warm_start_time_s < problem.warm_start->Duration();
  if (warm) {
    // Keep the previous timing: sample the remaining part of the flown trajectory.
    const UniformBspline& prev = *problem.warm_start;
    const double t0 = std::max(0.0, problem.warm_start_time_s);
    const double remaining = prev.Duration() - t0;
    const int spans = std::max(4, static_cast<int>(std::lround(remaining / prev.knot_span_s())));
    dt = std::max(remaining, 1e-3) / spans;
    q.resize(static_cast<std::size_t>(spans) + 3);
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i) q[static_cast<std::size_t>(i)] = prev.Position(t0 + (i - 1) * dt);
    result.warm_started = true;
  } else {
    std::vector<Vec3d> guide = problem.guide_path_W;
    if (guide.size() < 2) guide = {problem.start.p_W, problem.goal_W};
    guide.front() = problem.start.p_W;
    guide.back() = problem.goal_W;
    const Polyline line(guide);
    const double v0 = problem.start.v_W.dot(line.StartDirection());
    const SpeedProfile profile(line.Length(), v0, v_cruise, a_cruise);
    // At least 4 spans so there is a free control point; a start moving fast at the goal gets
    // time to come back.
    const double stop_time = problem.start.v_W.norm() / a_cruise;
    const double duration = std::max({profile.Duration(), 2.0 * stop_time, 4.0 * dt});
    const int spans = std::max(4, static_cast<int>(std::ceil(duration / dt)));
    dt = duration / spans;
    q.resize(static_cast<std::size_t>(spans) + 3);
    // Q_i sits close to the curve at t = (i - 1) dt.
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i) {
      // (Bending the first points towards the current velocity was tried and made 7 of 40
      // clutter replans fail instead of 0: the fixed start points already carry it.)
      q[static_cast<std::size_t>(i)] = line.At(profile.ArcLength((i - 1) * dt));
    }
  }
  SetFixedPoints(problem.start, problem.goal_W, dt, &q);
  result.setup_time_s = total.ElapsedSeconds();

  // --- Optimise; stretch the knot span while the limits are exceeded.
  const Stopwatch optimize_watch(clock);
  CostContext ctx;
  ctx.field = &field;
  ctx.options = &options;
  ctx.q = q;
  ctx.dt = dt;
  ctx.deadline = deadline.IsSet() ? &deadline : nullptr;
  ctx.start_clearance_m = field.Distance(problem.start.p_W, nullptr);
  {
    CostContext probe = ctx;
    result.initial_cost = probe.Evaluate();
  }
  bool timed_out = false;
  std::string optimizer_error;
  for (int round = 0;; ++round) {
    const int num_vars = 3 * ctx.NumVariablesPoints();
    std::vector<double> x(static_cast<std::size_t>(num_vars));
    for (int i = 0; i < ctx.NumVariablesPoints(); ++i) {
      for (int k = 0; k < 3; ++k) x[static_cast<std::size_t>(3 * i + k)] = ctx.q[static_cast<std::size_t>(i + 3)][k];
    }
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(num_vars));
    ctx.opt = &opt;
    opt.set_min_objective(&CostContext::Objective, &ctx);
    opt.set_maxeval(options.max_iterations);
    opt.set_xtol_rel(options.relative_tolerance);
    opt.set_ftol_rel(options.relative_tolerance);
    opt.set_vector_storage(static_cast<unsigned>(options.lbfgs_memory));
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      // L-BFGS stalls on the piecewise-quadratic penalties near convergence; x is the best point.
    } catch (const nlopt::forced_stop&) {
      timed_out = true;
    } catch (const std::exception& e) {
      optimizer_error = e.what();
    }
    bool finite = true;
    for (double xi : x) finite = finite && std::isfinite(xi);
    if (!optimizer_error.empty() || !finite) {
      if (optimizer_error.empty()) optimizer_error = "non-finite control points";
      break;
    }
    ctx.Unpack(x.data());
    result.final_cost = ctx.Evaluate();
    if (timed_out) break;
    // Time re-allocation: velocity scales with 1/dt, acceleration with 1/dt^2.
    const UniformBspline trial(ctx.q, 3, ctx.dt);
    const double v_ratio = trial.MaxDerivativeBound(1) / options.max_velocity_m_s;
    const double a_ratio = trial.MaxDerivativeBound(2) / options.max_acceleration_m_s2;
    if (std::max(v_ratio, a_ratio) <= 1.0 + 0.5 * options.limit_tolerance) break;
    const double ratio = std::max(v_ratio, std::sqrt(a_ratio));
    if (round >= options.max_time_reallocations) break;
    ctx.dt *= std::min(ratio, 2.0) * 1.02;
    SetFixedPoints(problem.start, problem.goal_W, ctx.dt, &ctx.q);
    ++result.time_reallocations;
  }
  result.iterations = ctx.evaluations;
  result.optimize_time_s = optimize_watch.ElapsedSeconds();

  // --- Final dense check.
  const Stopwatch check_watch(clock);
  if (!optimizer_error.empty()) {
    result.status = TrajectoryStatus::kOptimizerFailure;
    result.message = "NLopt L-BFGS failed: " + optimizer_error;
    return Finish(result, total);
  }
  result.trajectory = UniformBspline(ctx.q, 3, ctx.dt);
  const TrajectoryCheck check =
      CheckTrajectory(result.trajectory, field, options.check_step_s, options.safety_margin_m);
  result.min_clearance_m = check.min_clearance_m;
  result.max_speed_m_s = check.max_speed_m_s;
  result.max_acceleration_m_s2 = check.max_acceleration_m_s2;
  result.check_time_s = check_watch.ElapsedSeconds();
  const double tol = 1.0 + options.limit_tolerance;
  const double start_clearance = field.Distance(problem.start.p_W, nullptr);
  const bool escaping = start_clearance < options.safety_margin_m;
  const bool escape_failed =
      escaping && (check.escape_time_s > options.start_escape_time_s ||
                   check.min_clearance_before_escape_m < start_clearance - options.start_escape_slack_m ||
                   check.min_clearance_after_escape_m < options.safety_margin_m);
  if (escape_failed) {
    result.status = timed_out ? TrajectoryStatus::kTimeout : TrajectoryStatus::kUnsafe;
    result.message = fmt::format(
        "start is {:.3f} m from an obstacle (safety_margin_m {:.3f}); the trajectory escapes at t = {:.2f} s "
        "(start_escape_time_s {:.2f}) with clearance {:.3f} m before and {:.3f} m after",
        start_clearance, options.safety_margin_m, check.escape_time_s, options.start_escape_time_s,
        check.min_clearance_before_escape_m, check.min_clearance_after_escape_m);
  } else if (!escaping && check.min_clearance_m < options.safety_margin_m) {
    result.status = timed_out ? TrajectoryStatus::kTimeout : TrajectoryStatus::kUnsafe;
    result.message = fmt::format("clearance {:.3f} m at t = {:.2f} s is below safety_margin_m {:.3f} m",
                                 check.min_clearance_m, check.min_clearance_time_s, options.safety_margin_m);
  } else if (check.max_speed_m_s > options.max_velocity_m_s * tol ||
             check.max_acceleration_m_s2 > options.max_acceleration_m_s2 * tol) {
    result.status = timed_out ? TrajectoryStatus::kTimeout : TrajectoryStatus::kInfeasible;
    result.message = fmt::format("speed {:.3f} m/s (limit {:.3f}) or acceleration {:.3f} m/s^2 (limit {:.3f}) exceeded",
                                 check.max_speed_m_s, options.max_velocity_m_s, check.max_acceleration_m_s2,
                                 options.max_acceleration_m_s2);
  } else {
    result.status = TrajectoryStatus::kOk;
    if (timed_out) result.message = "time budget reached; the best trajectory passed the final check";
  }
  return Finish(result, total);
}

}  // namespace airhunt::planning
