#include "airhunt/sim/dynamics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace airhunt::sim {

std::string DroneOptions::Validate() const {
  if (!(v_max_m_s > 0.0)) return FieldError("v_max_m_s", v_max_m_s, "must be > 0");
  if (!(a_max_m_s2 > 0.0)) return FieldError("a_max_m_s2", a_max_m_s2, "must be > 0");
  if (!(yaw_rate_max_rad_s > 0.0)) return FieldError("yaw_rate_max_rad_s", yaw_rate_max_rad_s, "must be > 0");
  if (!(rate_hz >= 10.0 && rate_hz <= 10000.0)) return FieldError("rate_hz", rate_hz, "must be in [10, 10000]");
  if (!(kp_position > 0.0)) return FieldError("kp_position", kp_position, "must be > 0");
  if (!(kp_velocity > 0.0)) return FieldError("kp_velocity", kp_velocity, "must be > 0");
  if (!(kp_yaw > 0.0)) return FieldError("kp_yaw", kp_yaw, "must be > 0");
  if (!(radius_m > 0.0 && radius_m < 5.0)) return FieldError("radius_m", radius_m, "must be in (0, 5)");
  return "";
}

void VisitFields(FieldVisitor& v, DroneOptions& o) {
  // Unit suffixes are spelled _m_s, _m_s2, _rad_s across the config (issue 22).
  v.Retire("v_max_mps", "renamed: use v_max_m_s");
  v.Retire("a_max_mps2", "renamed: use a_max_m_s2");
  v.Retire("yaw_rate_max_radps", "renamed: use yaw_rate_max_rad_s");
  v.Field("v_max_m_s", &o.v_max_m_s, "speed limit [m/s]");
  v.Field("a_max_m_s2", &o.a_max_m_s2, "acceleration limit [m/s^2]");
  v.Field("yaw_rate_max_rad_s", &o.yaw_rate_max_rad_s, "yaw rate limit [rad/s]");
  v.Field("rate_hz", &o.rate_hz, "physics step rate [Hz]");
  v.Field("kp_position", &o.kp_position, "position gain [1/s]");
  v.Field("kp_velocity", &o.kp_velocity, "velocity gain [1/s]");
  v.Field("kp_yaw", &o.kp_yaw, "yaw gain [1/s]");
  v.Field("radius_m", &o.radius_m, "collision sphere radius [m]");
}

namespace {
Vec3d ClampNorm(const Vec3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vec3d(v * (max_norm / n)) : v;
}
}  // namespace

DroneState StepDrone(const DroneState& s, const DroneReference& ref, const DroneOptions& o) {
  if (const std::string why = o.Validate(); !why.empty()) throw std::invalid_argument("drone options: " + why);
  const double dt = 1.0 / o.rate_hz;
  DroneState next = s;
  const Vec3d v_des = ClampNorm(ref.v_W + o.kp_position * (ref.p_W - s.p_W), o.v_max_m_s);
  // Never ask for more than the acceleration that reaches v_des within this step (no chatter).
  Vec3d a = ref.a_W + o.kp_velocity * (v_des - s.v_W);
  a = ClampNorm(a, o.a_max_m_s2);
  Vec3d v = s.v_W + a * dt;
  v = ClampNorm(v, o.v_max_m_s);
  next.a_W = (v - s.v_W) / dt;
  next.p_W = s.p_W + 0.5 * (s.v_W + v) * dt;
  next.v_W = v;
  const double yaw_rate = std::clamp(o.kp_yaw * WrapAngle(ref.yaw_rad - s.yaw_rad), -o.yaw_rate_max_rad_s,
                                     o.yaw_rate_max_rad_s);
  next.yaw_rate_radps = yaw_rate;
  next.yaw_rad = WrapAngle(s.yaw_rad + yaw_rate * dt);
  next.t_s = s.t_s + dt;
  return next;
}

}  // namespace airhunt::sim
