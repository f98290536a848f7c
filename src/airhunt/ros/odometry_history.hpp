#pragma once
/// @file
/// The vehicle's recent odometry by stamp: the pose a sensor message was taken from. A LiDAR
/// cloud or a camera image arrives after the odometry that was current when it was taken (and,
/// when the node falls behind, after several newer samples): its rays start where the vehicle was
/// at the message's stamp, not where the latest odometry puts it.

#include <deque>
#include <optional>
#include <string>

#include "airhunt/mission/mission.hpp"

namespace airhunt::ros1 {

struct OdometryHistoryOptions {
  /// Samples older than this behind the newest one are dropped [s].
  double span_s = 4.0;
  /// A stamp farther than this from every kept sample has no state (the message is dropped) [s].
  double max_gap_s = 0.1;
  [[nodiscard]] std::string Validate() const;
};

class OdometryHistory {
 public:
  /// Throws std::invalid_argument when `options` do not validate.
  explicit OdometryHistory(const OdometryHistoryOptions& options = {});

  /// Appends the state of odometry stamped `stamp_s` (ROS time [s]). A sample older than the
  /// newest one (out-of-order delivery) is inserted in stamp order.
  void Add(double stamp_s, const mission::VehicleState& state);

  /// The state at `stamp_s`: interpolated between the two samples around it (position and
  /// velocity linearly, yaw along the shorter arc, acceleration of the earlier one); the nearest
  /// sample when the stamp lies before the oldest or after the newest by at most max_gap_s;
  /// nullopt otherwise. The returned t_s is the earlier sample's t_s plus the stamp difference.
  [[nodiscard]] std::optional<mission::VehicleState> At(double stamp_s) const;

  /// nav_msgs/Odometry carries no acceleration; the planner starts each trajectory from the
  /// vehicle's. This is the velocity `v_W` at `stamp_s` differenced with the newest sample before
  /// it, (v_W - v_prev) / dt, when 0 < dt <= max_gap_s; zero otherwise (no sample, a gap). The
  /// simulator's own acceleration is that same difference over its physics step.
  [[nodiscard]] Vec3d AccelerationAt(double stamp_s, const Vec3d& v_W) const;

  /// Whether odometry stamped at or after `stamp_s` has arrived: a message stamped `stamp_s` is
  /// best handled once it has (odometry and sensors travel on separate connections, and the
  /// small odometry messages come in bursts), else At() gives an older pose.
  [[nodiscard]] bool Covers(double stamp_s) const { return !samples_.empty() && samples_.back().stamp_s >= stamp_s; }

  [[nodiscard]] bool empty() const { return samples_.empty(); }
  [[nodiscard]] std::size_t size() const { return samples_.size(); }

 private:
  struct Sample {
    double stamp_s;
    mission::VehicleState state;
  };
  OdometryHistoryOptions options_;
  std::deque<Sample> samples_;
};

}  // namespace airhunt::ros1
