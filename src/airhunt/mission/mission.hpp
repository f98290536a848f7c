#pragma once
/// @file
/// The mission core (DESIGN.md §1, §5 "Mission"): what runs on the drone, whatever feeds it. It
/// takes the vehicle's state, LiDAR scans (map::Scan), camera frames (perception::CameraFrame,
/// detections through the perception::Detector it is given) and time; it owns the maps, the two
/// pathways and the state machine; and it answers with a command each planning tick (a trajectory
/// to track, or hold) and a setpoint at the control rate. Nothing of the simulator is in it: the
/// simulator harness (harness/episode_runner.hpp) and the ROS node (ros/) are two callers.
///
/// Call order, as the harness's event loop and the ROS node do it:
///   * OnVehicleState() with every odometry sample (the harness: after every physics step);
///   * Setpoint() at the control rate (the harness: each physics step, before the step);
///   * OnScan() / OnCameraFrames() as the sensors deliver;
///   * PollAnswers() when a VLM answer is due (NextAnswerTime(); the real-time mode polls in Tick);
///   * Tick() at mission.planning_rate_hz, until it reports an ending;
///   * Finish() once at the end (unanswered queries are closed and logged).
/// Every call takes the time it happens at; the mission reads no clock of its own except `wall`
/// for timings (and, in the real-time mode, as the SOP's time limit).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/mission/event_sink.hpp"
#include "airhunt/mission/method_profile.hpp"
#include "airhunt/mission/mission_config.hpp"
#include "airhunt/mission/reasoning_pathway.hpp"
#include "airhunt/mission/state_machine.hpp"
#include "airhunt/mission/timings.hpp"
#include "airhunt/mission/trajectory_follower.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/planning/exploration_planner.hpp"
#include "airhunt/planning/frontier_clusters.hpp"
#include "airhunt/planning/map_adapters.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"

namespace airhunt::mission {

/// The vehicle's state in the world frame W (ENU, REP 103): odometry.
struct VehicleState {
  double t_s = 0.0;
  Vec3d p_W = Vec3d::Zero();
  Vec3d v_W = Vec3d::Zero();
  Vec3d a_W = Vec3d::Zero();
  double yaw_rad = 0.0;
  [[nodiscard]] PoseYaw Pose() const { return {p_W, yaw_rad}; }
};

/// What one mission is, and the vehicle it flies.
struct MissionSetup {
  std::string instruction;
  Method method = Method::kAirHunt;
  PoseYaw start_W;
  /// Where the vehicle may fly (trajectories and goals); exploration also stays inside
  /// exploration.planner.viewpoints.flight_volume_* (ExplorationVolume).
  Aabb flight_volume_W;
  /// The vehicle's collision radius and limits: the one source of the planners' (viewpoint
  /// safety, tour costs, trajectory optimiser, yaw, braking) and of the occupancy view the
  /// trajectory search uses; the config has no keys for them (EffectiveConfig). The simulator
  /// harness fills them from sim.drone (harness::VehicleSetupOf).
  double drone_radius_m = 0.3;    ///< collision sphere of the vehicle [m]
  double v_max_m_s = 2.0;         ///< speed limit [m/s] (paper §VI-A)
  double a_max_m_s2 = 1.5;        ///< acceleration limit [m/s^2] (paper §VI-A)
  double omega_max_rad_s = 0.9;   ///< yaw rate limit [rad/s] (paper §VI-A)
  double camera_vfov_deg = 60.0;  ///< vertical field of view of the (level) cameras [deg]
  [[nodiscard]] std::string Validate() const;
};

/// `config` with the fields the mission sets itself rather than reads from a key (their keys are
/// retired, mission::RetireDerivedKeys): the vehicle's radius and limits from `setup`, the tour
/// strategy from the method, the dispatcher's budget from mission.max_vlm_queries.
[[nodiscard]] MissionCoreConfig EffectiveConfig(const MissionCoreConfig& config, const MissionSetup& setup);

/// What the vehicle should do, after a planning tick.
struct MissionCommand {
  enum class Kind {
    kHold,   ///< hold at hold_W (initialisation turns in place: Setpoint() gives the yaw)
    kTrack,  ///< track `trajectory` (started at trajectory_start_s)
    kDone,   ///< the mission ended (`ending`); hold at hold_W
  };
  Kind kind = Kind::kHold;
  Phase phase = Phase::kInitialise;
  std::optional<Ending> ending;
  PoseYaw hold_W;
  /// The trajectory to track (kTrack only; valid until the next Tick).
  const planning::PlannedTrajectory* trajectory = nullptr;
  double trajectory_start_s = 0.0;
  bool new_trajectory = false;  ///< this tick planned a new one
};

class Mission {
 public:
  /// Called after every exploration plan (time, plan); may be empty.
  using PlanHook = std::function<void(double t_s, const planning::ExplorationPlan& plan)>;

  /// `config` is taken as EffectiveConfig(config, setup) makes it (the vehicle's limits, the
  /// method's tour strategy, the dispatcher's budget from mission.max_vlm_queries). `backend` answers the VLM queries,
  /// `detector` the frames' detections; `clock` stamps blocking answers (the executor's clock);
  /// `wall` times. `detector`, the clocks and `events` must outlive the mission.
  /// Errors: kInvalidArgument (bad config or setup, an exploration volume outside the flight volume).
  [[nodiscard]] static Result<std::unique_ptr<Mission>> Create(const MissionCoreConfig& config,
                                                              const MissionSetup& setup,
                                                              std::unique_ptr<reasoning::VlmBackend> backend,
                                                              perception::Detector* detector, const Clock& clock,
                                                              const Clock& wall, EventSink* events,
                                                              PlanHook on_plan = {});
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// The vehicle's latest state (odometry); accumulates the turn of the initial rotation.
  void OnVehicleState(const VehicleState& state);
  /// The vehicle hit something (a collision sensor, the simulator's check): the mission ends.
  void ReportCollision() { collided_ = true; }
  /// A LiDAR scan in W (the map's ESDF re-centres on the vehicle's latest position).
  void OnScan(double now_s, const map::Scan& scan);
  /// The cameras' frames taken at `now_s` (front first: rec-task2 sends frames[0]).
  void OnCameraFrames(double now_s, std::span<const perception::CameraFrame> frames);
  /// Applies the VLM answers due by `now_s`.
  void PollAnswers(double now_s);
  /// When the next simulated answer is due (nullopt: none pending, or blocking back ends).
  [[nodiscard]] std::optional<double> NextAnswerTime() const { return dispatcher_->NextDeliveryTime(); }
  /// One planning tick: state machine, goals, replanning. After an ending it returns kDone.
  MissionCommand Tick(double now_s);
  /// The setpoint for the flight controller at `now_s`, `dt_s` after the previous one
  /// (stop-and-infer hovering pauses the trajectory by dt_s).
  FlightSetpoint Setpoint(double now_s, double dt_s);
  /// Ends the mission's bookkeeping at `now_s`: queries still in flight are logged unanswered.
  void Finish(double now_s);

  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] const std::optional<Ending>& ending() const { return ending_; }
  [[nodiscard]] const VehicleState& vehicle() const { return vehicle_; }
  [[nodiscard]] const std::optional<VerifiedTarget>& verified() const;
  [[nodiscard]] const perception::ObjectMap& objects() const;
  /// Task 0's categories: what the detector should look for (empty before the answer).
  [[nodiscard]] const std::vector<std::string>& categories() const;
  [[nodiscard]] const map::ValueMap& values() const;
  [[nodiscard]] const map::OccupancyMap& occupancy() const;
  [[nodiscard]] const Status& map_status() const;
  [[nodiscard]] const std::vector<planning::FrontierCluster>& clusters() const;
  /// The last exploration plan's route (viewpoints in tour order); empty before the first.
  [[nodiscard]] const std::vector<PoseYaw>& tour() const { return tour_; }
  [[nodiscard]] const std::optional<PoseYaw>& goal() const { return goal_; }
  [[nodiscard]] const reasoning::VlmDispatcher& dispatcher() const { return *dispatcher_; }
  /// The fallback when the VLM fails (ReasoningOptions::vlm_failures_to_fall_back): when Task 0
  /// gave way to the instruction's own words (nullopt = it did not), and the seconds a method
  /// that hovers while a query is pending kept flying because the VLM was failing.
  [[nodiscard]] std::optional<double> task0_fallback_s() const;
  [[nodiscard]] double flew_while_vlm_failing_s() const { return flew_while_vlm_failing_s_; }
  [[nodiscard]] const EpisodeTimings& timings() const { return timings_; }
  /// Per-update durations of the value map [ms] (EpisodeTimings::MediansMs takes them).
  [[nodiscard]] const std::vector<double>& value_map_ms() const;
  [[nodiscard]] const MissionSetup& setup() const { return setup_; }
  /// The configuration the parts were built from (EffectiveConfig of Create's arguments).
  [[nodiscard]] const MissionCoreConfig& config() const { return config_; }
  /// The exploration planner's options as built (the flight volume and vehicle applied).
  [[nodiscard]] const planning::ExplorationOptions& planner_options() const;
  /// The occupancy map as the trajectory search sees it (inflated by the vehicle's radius).
  [[nodiscard]] const planning::OccupancyMapView& occupancy_view() const;
  /// The value map's voxel edge [m].
  [[nodiscard]] double value_resolution_m() const;

 private:
  struct Parts;  // the maps, pathways and behaviours (mission.cpp)
  Mission(const MissionCoreConfig& config, const MissionSetup& setup, const Clock& wall, EventSink* events,
          PlanHook on_plan);
  bool SelectExplorationGoal(double now_s, bool* goal_changed);
  PlanOutcome PlanTo(double now_s, const PoseYaw& pose, bool goal_directed,
                     const std::optional<PoseYaw>& onward = std::nullopt);
  Vec3d VerifiedPosition() const;
  void StepTick(double now_s);

  MissionCoreConfig config_;
  MissionSetup setup_;
  const MethodProfile* profile_;
  bool realtime_;
  const Clock& wall_;
  EventSink* events_;
  PlanHook on_plan_;
  EpisodeTimings timings_;
  std::unique_ptr<reasoning::VlmDispatcher> dispatcher_;
  std::unique_ptr<Parts> parts_;
  VehicleState vehicle_;
  Phase phase_ = Phase::kInitialise;
  std::optional<Ending> ending_;
  double rotated_rad_ = 0.0;
  bool collided_ = false;
  bool stop_requested_ = false;
  Vec2d start_xy_W_ = Vec2d::Zero();          ///< the search ring's centre
  std::optional<double> first_plan_s_;        ///< the search ring grows from here
  bool pending_replan_ = false;
  bool hovering_for_vlm_ = false;
  double flew_while_vlm_failing_s_ = 0.0;
  bool new_trajectory_ = false;
  double next_raw_frame_s_ = 0.0;
  std::vector<PoseYaw> tour_;
  std::optional<PoseYaw> goal_;
};

}  // namespace airhunt::mission
