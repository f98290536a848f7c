#include "airhunt/ros/odometry_history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace airhunt::ros1 {

std::string OdometryHistoryOptions::Validate() const {
  if (!(span_s > 0.0 && std::isfinite(span_s))) return fmt::format("span_s = {}: must be > 0", span_s);
  if (!(max_gap_s >= 0.0 && std::isfinite(max_gap_s))) return fmt::format("max_gap_s = {}: must be >= 0", max_gap_s);
  return "";
}

OdometryHistory::OdometryHistory(const OdometryHistoryOptions& options) : options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("OdometryHistoryOptions: " + why);
  }
}

void OdometryHistory::Add(double stamp_s, const mission::VehicleState& state) {
  const auto later = std::upper_bound(samples_.begin(), samples_.end(), stamp_s,
                                      [](double t, const Sample& s) { return t < s.stamp_s; });
  samples_.insert(later, Sample{stamp_s, state});
  while (!samples_.empty() && samples_.back().stamp_s - samples_.front().stamp_s > options_.span_s) {
    samples_.pop_front();
  }
}

Vec3d OdometryHistory::AccelerationAt(double stamp_s, const Vec3d& v_W) const {
  const auto later = std::lower_bound(samples_.begin(), samples_.end(), stamp_s,
                                      [](const Sample& s, double t) { return s.stamp_s < t; });
  if (later == samples_.begin() || !v_W.allFinite()) return Vec3d::Zero();
  const Sample& previous = *std::prev(later);
  const double dt = stamp_s - previous.stamp_s;
  if (!(dt > 0.0 && dt <= options_.max_gap_s)) return Vec3d::Zero();
  return (v_W - previous.state.v_W) / dt;
}

std::optional<mission::VehicleState> OdometryHistory::At(double stamp_s) const {
  if (samples_.empty() || !std::isfinite(stamp_s)) return std::nullopt;
  const auto later = std::lower_bound(samples_.begin(), samples_.end(), stamp_s,
                                      [](const Sample& s, double t) { return s.stamp_s < t; });
  if (later != samples_.end() && later->stamp_s == stamp_s) return later->state;  // the usual case: same stamp
  if (later == samples_.begin()) {
    if (later->stamp_s - stamp_s > options_.max_gap_s) return std::nullopt;
    return later->state;
  }
  const Sample& a = *std::prev(later);
  if (later == samples_.end()) {
    if (stamp_s - a.stamp_s > options_.max_gap_s) return std::nullopt;
    return a.state;
  }
  const Sample& b = *later;
  const double span = b.stamp_s - a.stamp_s;
  // Between two samples farther apart than twice the gap the vehicle's path is unknown.
  if (span > 2.0 * options_.max_gap_s && std::min(stamp_s - a.stamp_s, b.stamp_s - stamp_s) > options_.max_gap_s) {
    return std::nullopt;
  }
  const double f = span > 0.0 ? (stamp_s - a.stamp_s) / span : 0.0;
  mission::VehicleState s = a.state;
  s.t_s = a.state.t_s + (stamp_s - a.stamp_s);
  s.p_W = a.state.p_W + f * (b.state.p_W - a.state.p_W);
  s.v_W = a.state.v_W + f * (b.state.v_W - a.state.v_W);
  s.yaw_rad = WrapAngle(a.state.yaw_rad + f * WrapAngle(b.state.yaw_rad - a.state.yaw_rad));
  return s;
}

}  // namespace airhunt::ros1
