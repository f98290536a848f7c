#include "airhunt/planning/yaw_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace airhunt::planning {

std::string YawPlannerOptions::Validate() const {
  if (!(max_yaw_rate_rad_s > 0.0)) return FieldError("max_yaw_rate_rad_s", max_yaw_rate_rad_s, "must be > 0");
  if (!(sample_step_s > 0.0 && sample_step_s <= 1.0)) {
    return FieldError("sample_step_s", sample_step_s, "must be in (0, 1]");
  }
  if (!(min_heading_speed_m_s >= 0.0)) {
    return FieldError("min_heading_speed_m_s", min_heading_speed_m_s, "must be >= 0");
  }
  if (!(look_ahead_s >= 0.0)) return FieldError("look_ahead_s", look_ahead_s, "must be >= 0");
  if (!(final_turn_time_factor >= 1.0)) {
    return FieldError("final_turn_time_factor", final_turn_time_factor, "must be >= 1");
  }
  return "";
}

void VisitFields(FieldVisitor& v, YawPlannerOptions& o) {
  v.Field("max_yaw_rate_rad_s", &o.max_yaw_rate_rad_s, "omega_max [rad/s]");
  v.Enum("mode", &o.mode, {{"towards_goal", YawMode::kTowardsGoal}, {"along_path", YawMode::kAlongPath}},
         "yaw strategy");
  v.Field("sample_step_s", &o.sample_step_s, "yaw profile step [s]");
  v.Field("min_heading_speed_m_s", &o.min_heading_speed_m_s, "speed below which travel direction is ignored [m/s]");
  v.Field("look_ahead_s", &o.look_ahead_s, "look-ahead on the trajectory for the travel direction [s]");
  v.Field("final_turn_time_factor", &o.final_turn_time_factor, "safety factor on the final turn's duration");
}

YawTrajectory::YawTrajectory(std::vector<double> unwrapped_yaw_rad, double step_s)
    : yaw_(std::move(unwrapped_yaw_rad)), step_s_(step_s) {
  if (yaw_.empty()) throw std::invalid_argument("YawTrajectory: no samples");
  if (!(step_s > 0.0)) throw std::invalid_argument(fmt::format("YawTrajectory: step_s must be > 0, got {}", step_s));
}

double YawTrajectory::Duration() const { return yaw_.empty() ? 0.0 : (static_cast<double>(yaw_.size()) - 1.0) * step_s_; }

double YawTrajectory::UnwrappedYaw(double t_s) const {
  if (yaw_.empty()) throw std::logic_error("YawTrajectory::UnwrappedYaw on an empty trajectory");
  const double t = std::clamp(t_s, 0.0, Duration());
  const std::size_t i = std::min(yaw_.size() - 1, static_cast<std::size_t>(std::floor(t / step_s_)));
  if (i + 1 >= yaw_.size()) return yaw_.back();
  const double f = t / step_s_ - static_cast<double>(i);
  return yaw_[i] + f * (yaw_[i + 1] - yaw_[i]);
}

double YawTrajectory::Yaw(double t_s) const { return WrapAngle(UnwrappedYaw(t_s)); }

double YawTrajectory::YawRate(double t_s) const {
  if (yaw_.size() < 2 || t_s >= Duration() || t_s < 0.0) return 0.0;
  const std::size_t i = std::min(yaw_.size() - 2, static_cast<std::size_t>(std::floor(t_s / step_s_)));
  return (yaw_[i + 1] - yaw_[i]) / step_s_;
}

YawPlanResult PlanYaw(double start_yaw_rad, double goal_yaw_rad, const UniformBspline& path,
                      const YawPlannerOptions& options) {
  YawPlanResult result;
  if (const std::string why = options.Validate(); !why.empty()) {
    result.message = "yaw planner options: " + why;
    return result;
  }
  if (!std::isfinite(start_yaw_rad) || !std::isfinite(goal_yaw_rad)) {
    result.message = fmt::format("yaw angles must be finite, got start {} goal {}", start_yaw_rad, goal_yaw_rad);
    return result;
  }
  const double step = options.sample_step_s;
  const double max_step = options.max_yaw_rate_rad_s * step;
  const double flight = path.empty() ? 0.0 : path.Duration();
  // Rate-limited tracking of a target heading: each step moves at most omega_max * step along
  // the shorter arc, so wrap-around never produces a long turn.
  std::vector<double> yaw{start_yaw_rad};
  double target = goal_yaw_rad;
  double last_heading = start_yaw_rad;
  const int flight_steps = static_cast<int>(std::ceil(flight / step));
  for (int k = 1; k <= flight_steps; ++k) {
    const double t = std::min(flight, k * step);
    target = goal_yaw_rad;
    if (options.mode == YawMode::kAlongPath) {
      const Vec3d v = path.Velocity(std::min(flight, t + options.look_ahead_s));
      if (v.head<2>().norm() >= options.min_heading_speed_m_s) last_heading = std::atan2(v.y(), v.x());
      // Leave enough time to turn from the travel direction to the goal yaw before arrival.
      const double turn_time =
          options.final_turn_time_factor * AngleDistance(last_heading, goal_yaw_rad) / options.max_yaw_rate_rad_s;
      if (flight - t > turn_time) target = last_heading;
    }
    const double error = WrapAngle(target - yaw.back());
    yaw.push_back(yaw.back() + std::clamp(error, -max_step, max_step));
  }
  // Finish the turn in place when the flight was too short for it.
  constexpr int kMaxExtraSteps = 100000;
  for (int k = 0; k < kMaxExtraSteps && AngleDistance(yaw.back(), goal_yaw_rad) > 1e-9; ++k) {
    const double error = WrapAngle(goal_yaw_rad - yaw.back());
    yaw.push_back(yaw.back() + std::clamp(error, -max_step, max_step));
  }
  double reached = 0.0;
  for (std::size_t i = yaw.size(); i-- > 0;) {
    if (AngleDistance(yaw[i], goal_yaw_rad) > 1e-6) {
      reached = static_cast<double>(i + 1) * step;
      break;
    }
  }
  result.goal_reached_time_s = std::min(reached, (static_cast<double>(yaw.size()) - 1.0) * step);
  result.yaw = YawTrajectory(std::move(yaw), step);
  result.ok = true;
  return result;
}

}  // namespace airhunt::planning
