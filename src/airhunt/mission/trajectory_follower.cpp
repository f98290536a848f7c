#include "airhunt/mission/trajectory_follower.hpp"

#include <sstream>
#include <stdexcept>

namespace airhunt::mission {

std::string TrajectoryFollowerOptions::Validate() const {
  if (std::string w = replan.Validate(); !w.empty()) return "replan." + w;
  std::ostringstream s;
  if (!(max_velocity_m_s > 0.0)) s << "max_velocity_m_s = " << max_velocity_m_s << ": must be > 0";
  else if (!(max_acceleration_m_s2 > 0.0)) s << "max_acceleration_m_s2 = " << max_acceleration_m_s2 << ": must be > 0";
  else if (!(start_velocity_fraction > 0.0 && start_velocity_fraction <= 1.0))
    s << "start_velocity_fraction = " << start_velocity_fraction << ": must be in (0, 1]";
  else if (!(start_acceleration_fraction > 0.0 && start_acceleration_fraction <= 1.0))
    s << "start_acceleration_fraction = " << start_acceleration_fraction << ": must be in (0, 1]";
  else if (!(continuity_distance_m >= 0.0)) s << "continuity_distance_m = " << continuity_distance_m << ": must be >= 0";
  else if (!(reached_distance_m > 0.0)) s << "reached_distance_m = " << reached_distance_m << ": must be > 0";
  else if (!(finished_retry_interval_s >= 0.0))
    s << "finished_retry_interval_s = " << finished_retry_interval_s << ": must be >= 0";
  return s.str();
}

TrajectoryFollower::TrajectoryFollower(const TrajectoryFollowerOptions& options, PlanFn plan, const PoseYaw& hold)
    : options_(options), plan_(std::move(plan)), hold_(hold) {
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("TrajectoryFollowerOptions: " + why);
  }
  if (!plan_) throw std::invalid_argument("TrajectoryFollower: no planner");
}

FlightSetpoint TrajectoryFollower::Track(double now_s, double current_yaw_rad) {
  if (!have_trajectory_) return HoldSetpoint();
  const double t = TrajectoryTime(now_s);
  FlightSetpoint out;
  out.p_W = trajectory_.position.Position(t);
  out.v_W = trajectory_.position.Velocity(t);
  out.a_W = trajectory_.position.Acceleration(t);
  out.yaw_rad = trajectory_.yaw.empty() ? current_yaw_rad : trajectory_.yaw.Yaw(t);
  if (t >= trajectory_.position.Duration()) hold_ = {trajectory_.position.Position(t), out.yaw_rad};
  return out;
}

void TrajectoryFollower::Stop(const PoseYaw& pose) {
  hold_ = pose;
  have_trajectory_ = false;
}

bool TrajectoryFollower::TrajectoryFinished(double now_s) const {
  return !have_trajectory_ || TrajectoryTime(now_s) >= trajectory_.position.Duration();
}

bool TrajectoryFollower::ShouldReplan(double now_s, const Vec3d& drone_p_W, const Vec3d& goal_W, bool goal_changed,
                                      bool navigating, const planning::DistanceField* field) {
  planning::ReplanTickInput tick;
  tick.now_s = now_s;
  tick.events.target_confirmed = goal_changed && navigating;
  tick.events.value_map_changed_tour = goal_changed && !navigating;
  tick.trajectory = have_trajectory_ ? &trajectory_.position : nullptr;
  tick.trajectory_time_s = TrajectoryTime(now_s);
  tick.goal_pending = true;
  tick.latest_field = field;
  const planning::ReplanDecision decision = planning::DecideReplan(options_.replan, tick, &monitor_);
  if (decision.replan) return true;
  if (goal_changed && monitor_.mode != planning::MonitorMode::kBackingOff) return true;
  const bool finished = have_trajectory_ && TrajectoryTime(now_s) >= trajectory_.position.Duration();
  const bool far = (drone_p_W - goal_W).norm() > options_.reached_distance_m;
  return finished && far && monitor_.mode == planning::MonitorMode::kFollowing &&
         now_s - monitor_.last_replan_time_s > options_.finished_retry_interval_s;
}

PlanOutcome TrajectoryFollower::PlanTo(double now_s, const planning::KinematicState& drone, double drone_yaw_rad,
                                       const PoseYaw& goal, bool goal_directed,
                                       const std::optional<PoseYaw>& onward) {
  planning::TrajectoryRequest req;
  req.start = drone;
  if (have_trajectory_ && !trajectory_.position.empty()) {
    const planning::KinematicState s = trajectory_.position.StateAt(TrajectoryTime(now_s));
    if ((s.p_W - drone.p_W).norm() < options_.continuity_distance_m) {
      req.start = s;
      req.previous = &trajectory_.position;
      req.previous_time_s = TrajectoryTime(now_s);
    }
  }
  const auto clip = [](Vec3d* x, double limit) {
    if (x->norm() > limit) *x *= limit / x->norm();
  };
  clip(&req.start.v_W, options_.start_velocity_fraction * options_.max_velocity_m_s);
  clip(&req.start.a_W, options_.start_acceleration_fraction * options_.max_acceleration_m_s2);
  req.start_yaw_rad = drone_yaw_rad;
  req.goal_W = goal.p_W;
  req.goal_yaw_rad = goal.yaw_rad;
  req.goal_directed = goal_directed;
  passes_through_ = false;
  planning::PlannedTrajectory planned;
  if (onward && !goal_directed) {
    planning::TrajectoryRequest through = req;
    through.goal_W = onward->p_W;
    through.goal_yaw_rad = onward->yaw_rad;
    through.via_W = {goal.p_W};
    planned = plan_(through);
    passes_through_ = planned.ok();
  }
  if (!passes_through_) planned = plan_(req);
  PlanOutcome out;
  if (planned.ok()) {
    trajectory_ = std::move(planned);
    have_trajectory_ = true;
    trajectory_start_s_ = now_s;
    planning::HandlePlanSuccess(now_s, &monitor_);
    out.ok = true;
    return out;
  }
  out.message = planned.message;
  const planning::FailureResponse f = planning::HandlePlanFailure(options_.replan, now_s, drone, planned.message, &monitor_);
  trajectory_ = planning::PlannedTrajectory{};
  trajectory_.status = planning::PlanStatus::kOk;
  trajectory_.position = f.braking_trajectory;
  have_trajectory_ = !trajectory_.position.empty();
  trajectory_start_s_ = now_s;
  hold_ = {drone.p_W, drone_yaw_rad};
  out.gave_up = gave_up();
  return out;
}

}  // namespace airhunt::mission
