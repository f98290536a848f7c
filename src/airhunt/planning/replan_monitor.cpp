#include "airhunt/planning/replan_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace airhunt::planning {

std::string ReplanMonitorOptions::Validate() const {
  if (!(min_replan_interval_s >= 0.0)) {
    return FieldError("min_replan_interval_s", min_replan_interval_s, "must be >= 0");
  }
  if (!(collision_horizon_s > 0.0)) return FieldError("collision_horizon_s", collision_horizon_s, "must be > 0");
  if (!(collision_check_step_s > 0.0)) {
    return FieldError("collision_check_step_s", collision_check_step_s, "must be > 0");
  }
  if (!(collision_distance_m >= 0.0)) {
    return FieldError("collision_distance_m", collision_distance_m, "must be >= 0");
  }
  if (!(initial_backoff_s > 0.0)) return FieldError("initial_backoff_s", initial_backoff_s, "must be > 0");
  if (!(backoff_factor >= 1.0)) return FieldError("backoff_factor", backoff_factor, "must be >= 1");
  if (!(max_backoff_s >= initial_backoff_s)) {
    return fmt::format("max_backoff_s ({}) must be >= initial_backoff_s ({})", max_backoff_s, initial_backoff_s);
  }
  if (max_retries < 0 || max_retries > 1000) return FieldError("max_retries", max_retries, "must be in [0, 1000]");
  if (!(braking_acceleration_fraction > 0.0 && braking_acceleration_fraction <= 1.0)) {
    return FieldError("braking_acceleration_fraction", braking_acceleration_fraction, "must be in (0, 1]");
  }
  if (!(max_acceleration_m_s2 > 0.0)) {
    return FieldError("max_acceleration_m_s2", max_acceleration_m_s2, "must be > 0");
  }
  if (!(braking_knot_span_s > 0.0 && braking_knot_span_s <= 1.0)) {
    return FieldError("braking_knot_span_s", braking_knot_span_s, "must be in (0, 1]");
  }
  return "";
}

void VisitFields(FieldVisitor& v, ReplanMonitorOptions& o) {
  v.Field("min_replan_interval_s", &o.min_replan_interval_s, "minimum time between non-urgent replans [s]");
  v.Field("collision_horizon_s", &o.collision_horizon_s, "look-ahead of the collision check [s]");
  v.Field("collision_check_step_s", &o.collision_check_step_s, "collision check sample step [s]");
  v.Field("collision_distance_m", &o.collision_distance_m, "obstacle distance counted as a collision [m]");
  v.Field("initial_backoff_s", &o.initial_backoff_s, "first retry delay after a failure [s]");
  v.Field("backoff_factor", &o.backoff_factor, "retry delay growth per failure");
  v.Field("max_backoff_s", &o.max_backoff_s, "longest retry delay [s]");
  v.Field("max_retries", &o.max_retries, "retries before giving up");
  v.Field("braking_acceleration_fraction", &o.braking_acceleration_fraction, "braking deceleration / a_max");
  v.Field("max_acceleration_m_s2", &o.max_acceleration_m_s2, "a_max [m/s^2]");
  v.Field("braking_knot_span_s", &o.braking_knot_span_s, "knot span of the braking trajectory [s]");
}

const char* ReplanReasonName(ReplanReason r) {
  switch (r) {
    case ReplanReason::kNone: return "none";
    case ReplanReason::kNoTrajectory: return "no_trajectory";
    case ReplanReason::kNewFrontiers: return "new_frontiers";
    case ReplanReason::kTourChanged: return "tour_changed";
    case ReplanReason::kTargetConfirmed: return "target_confirmed";
    case ReplanReason::kPredictedCollision: return "predicted_collision";
    case ReplanReason::kRetry: return "retry";
  }
  return "unknown";
}

const char* MonitorModeName(MonitorMode m) {
  switch (m) {
    case MonitorMode::kFollowing: return "following";
    case MonitorMode::kBackingOff: return "backing_off";
    case MonitorMode::kGaveUp: return "gave_up";
  }
  return "unknown";
}

CollisionPrediction PredictCollision(const UniformBspline& trajectory, double t_from_s, double horizon_s,
                                     const DistanceField& field, double collision_distance_m, double step_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument(fmt::format("PredictCollision: step_s must be > 0, got {}", step_s));
  CollisionPrediction out;
  if (trajectory.empty()) return out;
  const double t0 = std::clamp(t_from_s, 0.0, trajectory.Duration());
  const double t1 = std::min(trajectory.Duration(), t0 + std::max(0.0, horizon_s));
  const int n = static_cast<int>(std::ceil((t1 - t0) / step_s));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(t1, t0 + i * step_s);
    const Vec3d p = trajectory.Position(t);
    const double d = field.Distance(p, nullptr);
    if (d < out.distance_m) out.distance_m = d;
    if (d < collision_distance_m) {
      out.collides = true;
      out.time_s = t;
      out.p_W = p;
      out.distance_m = d;
      return out;
    }
  }
  return out;
}

namespace {

ReplanDecision Replan(ReplanDecision d, ReplanReason reason, double now_s, ReplanMonitorState* state) {
  d.replan = true;
  d.reason = reason;
  state->last_replan_time_s = now_s;
  state->pending_new_frontiers = false;
  state->pending_tour_changed = false;
  return d;
}

}  // namespace

ReplanDecision DecideReplan(const ReplanMonitorOptions& options, const ReplanTickInput& input,
                            ReplanMonitorState* state) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("DecideReplan: replan monitor options: " + why);
  }
  ReplanDecision decision;
  if (state->mode == MonitorMode::kGaveUp) return decision;
  state->pending_new_frontiers = state->pending_new_frontiers || input.events.new_frontiers_in_tour;
  state->pending_tour_changed = state->pending_tour_changed || input.events.value_map_changed_tour;
  if (state->mode == MonitorMode::kBackingOff) {
    // Hovering on the braking trajectory: only the scheduled retry replans, so failures stay bounded.
    if (input.now_s >= state->next_retry_time_s) return Replan(decision, ReplanReason::kRetry, input.now_s, state);
    return decision;
  }
  const bool has_trajectory = input.trajectory != nullptr && !input.trajectory->empty();
  if (has_trajectory && input.latest_field != nullptr) {
    decision.collision = PredictCollision(*input.trajectory, input.trajectory_time_s, options.collision_horizon_s,
                                          *input.latest_field, options.collision_distance_m,
                                          options.collision_check_step_s);
    if (decision.collision.collides) return Replan(decision, ReplanReason::kPredictedCollision, input.now_s, state);
  }
  if (input.events.target_confirmed) return Replan(decision, ReplanReason::kTargetConfirmed, input.now_s, state);
  const bool finished = !has_trajectory || input.trajectory_time_s >= input.trajectory->Duration();
  if (finished && input.goal_pending) return Replan(decision, ReplanReason::kNoTrajectory, input.now_s, state);
  if (input.now_s - state->last_replan_time_s >= options.min_replan_interval_s) {
    if (state->pending_new_frontiers) return Replan(decision, ReplanReason::kNewFrontiers, input.now_s, state);
    if (state->pending_tour_changed) return Replan(decision, ReplanReason::kTourChanged, input.now_s, state);
  }
  return decision;
}

FailureResponse HandlePlanFailure(const ReplanMonitorOptions& options, double now_s, const KinematicState& current,
                                  const std::string& why, ReplanMonitorState* state) {
  if (const std::string bad = options.Validate(); !bad.empty()) {
    throw std::invalid_argument("HandlePlanFailure: replan monitor options: " + bad);
  }
  FailureResponse response;
  response.braking_trajectory = MakeBrakingTrajectory(
      current, options.braking_acceleration_fraction * options.max_acceleration_m_s2, options.braking_knot_span_s);
  ++state->consecutive_failures;
  if (state->consecutive_failures > options.max_retries) {
    state->mode = MonitorMode::kGaveUp;
    state->status = Infeasible(fmt::format("no safe trajectory after {} attempts (max_retries {}); last failure: {}",
                                           state->consecutive_failures, options.max_retries, why));
    response.gave_up = true;
    response.status = state->status;
    return response;
  }
  const double backoff = std::min(
      options.max_backoff_s, options.initial_backoff_s * std::pow(options.backoff_factor, state->consecutive_failures - 1));
  state->mode = MonitorMode::kBackingOff;
  state->next_retry_time_s = now_s + backoff;
  state->status = Status::Ok();
  response.next_retry_time_s = state->next_retry_time_s;
  return response;
}

void HandlePlanSuccess(double now_s, ReplanMonitorState* state) {
  state->mode = MonitorMode::kFollowing;
  state->consecutive_failures = 0;
  state->last_replan_time_s = now_s;
  state->status = Status::Ok();
}

void ResetReplanMonitor(ReplanMonitorState* state) { *state = ReplanMonitorState(); }

UniformBspline MakeBrakingTrajectory(const KinematicState& current, double deceleration_m_s2, double knot_span_s) {
  if (!(deceleration_m_s2 > 0.0) || !(knot_span_s > 0.0)) {
    throw std::invalid_argument(fmt::format("MakeBrakingTrajectory: deceleration {} and knot span {} must be > 0",
                                            deceleration_m_s2, knot_span_s));
  }
  const double dt = knot_span_s;
  const std::array<Vec3d, 3> head = CubicStartControlPoints(current, dt);
  std::vector<Vec3d> q(head.begin(), head.end());
  // Velocity control points shrink by at most deceleration * dt per span (acceleration control
  // points then stay within the deceleration), then two zero ones bring the curve to rest.
  Vec3d v = (q[2] - q[1]) / dt;
  const double dv = deceleration_m_s2 * dt;
  constexpr int kMaxSpans = 100000;
  for (int k = 0; k < kMaxSpans && v.norm() > 0.0; ++k) {
    const double speed = v.norm();
    v = speed <= dv ? Vec3d::Zero() : Vec3d(v * (1.0 - dv / speed));
    q.push_back(q.back() + v * dt);
  }
  q.push_back(q.back());
  q.push_back(q.back());
  return UniformBspline(std::move(q), 3, dt);
}

}  // namespace airhunt::planning
