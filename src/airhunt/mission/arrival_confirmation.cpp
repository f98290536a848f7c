#include "airhunt/mission/arrival_confirmation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace airhunt::mission {

std::string ArrivalOptions::Validate() const {
  std::ostringstream s;
  if (!(success_radius_m > 0.0)) s << "success_radius_m = " << success_radius_m << ": must be > 0";
  else if (!(reached_distance_m > 0.0)) s << "reached_distance_m = " << reached_distance_m << ": must be > 0";
  else if (!(confirm_view_max_time_s >= 0.0))
    s << "confirm_view_max_time_s = " << confirm_view_max_time_s << ": must be >= 0";
  else if (!(confirm_view_timeout_s >= 0.0)) s << "confirm_view_timeout_s = " << confirm_view_timeout_s << ": must be >= 0";
  else if (!(camera_vfov_deg > 0.0 && camera_vfov_deg < 180.0))
    s << "camera_vfov_deg = " << camera_vfov_deg << ": must be in (0, 180)";
  return s.str();
}

ArrivalConfirmation::ArrivalConfirmation(const ArrivalOptions& options) : options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) throw std::invalid_argument("ArrivalOptions: " + why);
}

ArrivalStep ArrivalConfirmation::Update(const ArrivalInputs& in) {
  ArrivalStep out;
  const double reached = options_.reached_distance_m;
  const double to_goal = (in.drone_p_W - in.goal_W).norm();
  // Stopped at the goal counts as done even while a trajectory runs: the replan monitor keeps
  // re-planning short holds at the goal, and waiting for one to run out (measured: one tick in
  // 55) reset the arrival every tick and held the drone there for the rest of the episode.
  const bool trajectory_done = in.trajectory_finished || to_goal <= reached;
  const double to_object = (in.drone_p_W - in.object_W).norm();
  bool arrived = in.stopped && trajectory_done &&
                 ((in.goal_is_final && to_goal <= reached) || to_object <= options_.success_radius_m - 0.5);
  const bool at_view = in.stopped && trajectory_done && in.goal_is_view && to_goal <= reached;
  if (!arrived && !at_view) arrived_since_s_.reset();
  if (!view_start_s_ || in.object_id != view_object_id_) {
    view_start_s_ = in.now_s;
    view_object_id_ = in.object_id;
    view_given_up_ = false;
  }
  if (Viewing(in.confirmation) && in.now_s - *view_start_s_ > options_.confirm_view_max_time_s &&
      in.confirmation == Confirmation::kNone) {
    view_given_up_ = true;
    out.view_given_up = true;
  }
  if ((arrived || at_view) && NeedsConfirmation(in.confirmation)) {
    // The close frame must be able to show the object: the level cameras see ±vfov/2, so a
    // stop right above it (a waypoint toward it, inside the radius) waits for the final
    // goal beside it, for at most confirm_view_timeout_s.
    const double horizontal = (in.object_W - in.drone_p_W).head<2>().norm();
    const bool in_view = std::atan2(std::abs(in.object_W.z() - in.drone_p_W.z()), horizontal) <=
                         0.8 * 0.5 * options_.camera_vfov_deg * M_PI / 180.0;
    if (!arrived_since_s_) arrived_since_s_ = in.now_s;
    const bool ready = in_view || at_view || in.now_s - *arrived_since_s_ >= options_.confirm_view_timeout_s;
    out.request_confirmation = ready && in.confirmation == Confirmation::kNone;
    arrived = false;
  }
  out.arrived = arrived;
  return out;
}

}  // namespace airhunt::mission
