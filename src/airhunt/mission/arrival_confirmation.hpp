#pragma once
/// @file
/// Arrival at the verified object, and its confirmation there (our addition to the paper's
/// pipeline; mission.confirm_on_arrival = false is the paper: the first arrival ends the episode).
///
/// Each navigate tick: the drone has arrived when it is stopped, its trajectory is done (or it
/// is at the goal anyway: the replan monitor keeps re-planning short holds at the goal) and it is
/// at a final goal or within the success radius of the object. While the object still needs its
/// confirmation, an arrival (or a stop at the confirmation viewpoint) does not end the mission:
/// once the level cameras can show the object (or at the viewpoint, or after
/// confirm_view_timeout_s of waiting) the confirmation is requested, and the mission holds until
/// the reasoning pathway has judged it. Seeking a viewpoint ends after confirm_view_max_time_s
/// without a confirmation request (per verified object): the close frame is then taken where the
/// drone stops inside the radius.

#include <cstdint>
#include <optional>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/mission/pathway_outputs.hpp"

namespace airhunt::mission {

struct ArrivalOptions {
  /// Confirmation on arrival runs (mission.confirm_on_arrival, and the method allows it).
  bool confirm = true;
  double success_radius_m = 5.0;        ///< mission.success_radius_m
  double reached_distance_m = 1.5;      ///< exploration.reached_distance_m
  double confirm_view_max_time_s = 30.0;  ///< mission.confirm_view_max_time_s
  double confirm_view_timeout_s = 6.0;  ///< perception.confirm_view_timeout_s: wait this long for a view
  double camera_vfov_deg = 60.0;        ///< sim.camera.vfov_deg
  [[nodiscard]] std::string Validate() const;
};

/// One navigate tick's view of the drone, its goal and the verified object.
struct ArrivalInputs {
  double now_s = 0.0;
  Vec3d drone_p_W = Vec3d::Zero();
  bool stopped = false;              ///< slower than mission.stop_speed_m_s
  bool trajectory_finished = false;  ///< no trajectory, or the flown one has ended
  Vec3d goal_W = Vec3d::Zero();
  bool goal_is_final = false;        ///< the goal is within the success radius
  bool goal_is_view = false;         ///< the goal is a confirmation viewpoint
  std::int64_t object_id = 0;        ///< the verified object (object-map id)
  Vec3d object_W = Vec3d::Zero();    ///< its current estimate
  Confirmation confirmation = Confirmation::kNone;
};

struct ArrivalStep {
  /// Arrived and nothing left to confirm: the state machine may end the mission.
  bool arrived = false;
  /// Ask the reasoning pathway for the confirmation now (RequestConfirmation).
  bool request_confirmation = false;
  /// The viewpoint search ran out of time on this tick: the caller drops the view goal.
  bool view_given_up = false;
};

class ArrivalConfirmation {
 public:
  /// Throws std::invalid_argument when `options` do not validate.
  explicit ArrivalConfirmation(const ArrivalOptions& options);

  ArrivalStep Update(const ArrivalInputs& in);
  /// The object still needs its confirmation (given the pathway's `c`).
  [[nodiscard]] bool NeedsConfirmation(Confirmation c) const { return options_.confirm && c != Confirmation::kConfirmed; }
  /// A confirmation viewpoint is still wanted.
  [[nodiscard]] bool Viewing(Confirmation c) const { return NeedsConfirmation(c) && !view_given_up_; }
  /// The search resumed: the next arrival starts afresh (the viewpoint clock is per object).
  void ResetArrival() { arrived_since_s_.reset(); }
  [[nodiscard]] const std::optional<double>& arrived_since_s() const { return arrived_since_s_; }

 private:
  ArrivalOptions options_;
  std::optional<double> arrived_since_s_;  // stopped within reach of the verified object since
  std::optional<double> view_start_s_;     // seeking a viewpoint of view_object_id_ since
  std::int64_t view_object_id_ = 0;
  bool view_given_up_ = false;
};

}  // namespace airhunt::mission
