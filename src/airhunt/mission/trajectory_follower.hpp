#pragma once
/// @file
/// The trajectory being flown and the one policy that decides when to plan a new one (paper
/// §V-D: replan on new frontiers, value-map updates, a predicted collision; DESIGN.md §5):
///  * Track(): the setpoint for the flight controller at a time (the trajectory, else a hold);
///  * ShouldReplan(): planning::DecideReplan's triggers (collision prediction, back-off retries),
///    a changed goal (unless backing off after a failure), and a trajectory that ended short of
///    its goal (at most every finished_retry_interval_s);
///  * PlanTo(): a trajectory from the current state, continuous with the flown one when the drone
///    is on it; a failure flies planning::HandlePlanFailure's braking trajectory and counts
///    toward giving up (gave_up(): the caller picks another goal).
/// The planner itself is injected (PlanFn), so the policy is tested without maps.

#include <functional>
#include <optional>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/planning/map_interfaces.hpp"
#include "airhunt/planning/replan_monitor.hpp"
#include "airhunt/planning/trajectory_planner.hpp"

namespace airhunt::mission {

struct TrajectoryFollowerOptions {
  planning::ReplanMonitorOptions replan;
  /// The vehicle's limits (MissionSetup::v_max_m_s / a_max_m_s2), as the trajectory planner has them.
  double max_velocity_m_s = 2.0;
  double max_acceleration_m_s2 = 1.5;
  /// The tracking controller may momentarily exceed the planner's limits (a = 1.6 against
  /// a_max = 1.5 was measured); a start state beyond them makes every plan infeasible however
  /// slowly it flies, so it is clipped to these fractions of them (the controller absorbs the step).
  double start_velocity_fraction = 0.98;
  double start_acceleration_fraction = 0.9;
  /// A replan starts from the flown trajectory's state (and warm-starts from it) when the drone
  /// is within this distance of it [m]; else from the drone's state.
  double continuity_distance_m = 0.5;
  /// A goal closer than this is reached (exploration.reached_distance_m) [m].
  double reached_distance_m = 1.5;
  /// A trajectory that ended farther than reached_distance_m from its goal is planned again, at
  /// most this often [s]. (While a goal is pending, planning::DecideReplan already replans a
  /// finished trajectory (kNoTrajectory) whenever the monitor is following, so this rule only
  /// decides when that changes; kept from the runner as it was.)
  double finished_retry_interval_s = 1.0;
  /// "" when valid, else "field = value: why".
  [[nodiscard]] std::string Validate() const;
};

/// What the flight controller tracks.
struct FlightSetpoint {
  Vec3d p_W = Vec3d::Zero();
  Vec3d v_W = Vec3d::Zero();
  Vec3d a_W = Vec3d::Zero();
  double yaw_rad = 0.0;
  [[nodiscard]] static FlightSetpoint Hold(const PoseYaw& pose) { return {pose.p_W, Vec3d::Zero(), Vec3d::Zero(), pose.yaw_rad}; }
};

/// What PlanTo did.
struct PlanOutcome {
  bool ok = false;
  std::string message;  ///< the planner's message when it failed
  bool gave_up = false; ///< the failure was the max_retries-th in a row (the goal is unreachable)
};

class TrajectoryFollower {
 public:
  using PlanFn = std::function<planning::PlannedTrajectory(const planning::TrajectoryRequest&)>;
  /// Throws std::invalid_argument when `options` do not validate or `plan` is empty.
  TrajectoryFollower(const TrajectoryFollowerOptions& options, PlanFn plan, const PoseYaw& hold);

  /// The setpoint at `now_s`: the trajectory's state (yaw `current_yaw_rad` when it has no yaw
  /// profile), else the hold pose. Once the trajectory has ended, its end becomes the hold pose.
  FlightSetpoint Track(double now_s, double current_yaw_rad);
  [[nodiscard]] FlightSetpoint HoldSetpoint() const { return FlightSetpoint::Hold(hold_); }
  [[nodiscard]] const PoseYaw& hold() const { return hold_; }
  /// Hold at `pose` when no trajectory is flown (the trajectory, if any, is kept).
  void HoldAt(const PoseYaw& pose) { hold_ = pose; }
  /// The flown trajectory waits `dt_s` with the drone (stop-and-infer hovering).
  void Pause(double dt_s) { trajectory_start_s_ += dt_s; }
  /// Drops the trajectory and holds at `pose` (the episode ended).
  void Stop(const PoseYaw& pose);

  /// Once per planning tick with a goal: whether to PlanTo(goal_W) now. `goal_changed`: the goal
  /// is new (or navigation just began); `navigating`: toward a verified object (an urgent
  /// trigger) rather than exploring. `field` (may be null) is the latest distance field.
  [[nodiscard]] bool ShouldReplan(double now_s, const Vec3d& drone_p_W, const Vec3d& goal_W, bool goal_changed,
                                  bool navigating, const planning::DistanceField* field);
  /// Plans from `drone` (yaw `drone_yaw_rad`) to `goal`. With `onward`, first through `goal`
  /// without stopping to rest at `onward` (planning::TrajectoryRequest::via_W), and when that
  /// fails to `goal` as without it. On failure the drone brakes and holds where it is.
  /// `passes_through()` says which of the two is flown.
  PlanOutcome PlanTo(double now_s, const planning::KinematicState& drone, double drone_yaw_rad, const PoseYaw& goal,
                     bool goal_directed, const std::optional<PoseYaw>& onward = std::nullopt);
  /// The flown trajectory passes the goal of the last PlanTo() on its way to its `onward`.
  [[nodiscard]] bool passes_through() const { return passes_through_; }

  [[nodiscard]] bool has_trajectory() const { return have_trajectory_; }
  /// Time on the flown trajectory at `now_s`.
  [[nodiscard]] double TrajectoryTime(double now_s) const { return now_s - trajectory_start_s_; }
  /// No trajectory, or the flown one has ended by `now_s`.
  [[nodiscard]] bool TrajectoryFinished(double now_s) const;
  [[nodiscard]] const planning::PlannedTrajectory& trajectory() const { return trajectory_; }
  [[nodiscard]] const planning::ReplanMonitorState& monitor() const { return monitor_; }
  [[nodiscard]] bool gave_up() const { return monitor_.mode == planning::MonitorMode::kGaveUp; }
  /// Clears a give-up (another goal was chosen).
  void ResetReplanMonitor() { planning::ResetReplanMonitor(&monitor_); }

 private:
  TrajectoryFollowerOptions options_;
  PlanFn plan_;
  planning::PlannedTrajectory trajectory_;
  bool passes_through_ = false;
  bool have_trajectory_ = false;
  double trajectory_start_s_ = 0.0;
  PoseYaw hold_;
  planning::ReplanMonitorState monitor_;
};

}  // namespace airhunt::mission
