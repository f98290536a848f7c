#include "airhunt/mission/mission.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "airhunt/mission/arrival_confirmation.hpp"
#include "airhunt/mission/exploration.hpp"
#include "airhunt/mission/mission_observer.hpp"
#include "airhunt/mission/navigation_goal.hpp"
#include "airhunt/mission/search_behaviour.hpp"
#include "airhunt/mission/world_model.hpp"
#include "airhunt/perception/depth_scan.hpp"
#include "airhunt/planning/map_adapters.hpp"
#include "airhunt/planning/trajectory_planner.hpp"

namespace airhunt::mission {

namespace {

// The parts' options, from the one configuration (each key feeds exactly one field here).
TrajectoryFollowerOptions FollowerOptions(const MissionCoreConfig& c) {
  TrajectoryFollowerOptions o;
  o.replan = c.replan;
  o.max_velocity_m_s = c.trajectory.optimizer.max_velocity_m_s;
  o.max_acceleration_m_s2 = c.trajectory.optimizer.max_acceleration_m_s2;
  o.reached_distance_m = c.exploration.reached_distance_m;
  return o;
}

SearchOptions SearchOptionsOf(const MissionCoreConfig& c) {
  SearchOptions o;
  o.replan_period_s = c.exploration.replan_period_s;
  o.reached_distance_m = c.exploration.reached_distance_m;
  o.nothing_to_explore_after_s = c.exploration.nothing_to_explore_after_s;
  o.pass_through_max_distance_m = c.exploration.pass_through_max_distance_m;
  o.planning_rate_hz = c.mission.planning_rate_hz;
  return o;
}

NaiveAsyncOptions NaiveAsyncOptionsOf(const MissionCoreConfig& c) {
  NaiveAsyncOptions o;
  o.step_m = c.mission.naive_async_step_m;
  o.min_altitude_m = c.exploration.min_goal_altitude_m;
  o.max_altitude_m = c.exploration.max_goal_altitude_m;
  return o;
}

NavigationGoalOptions NavigationOptionsOf(const MissionCoreConfig& c, const MissionSetup& setup) {
  NavigationGoalOptions o;
  o.success_radius_m = c.mission.success_radius_m;
  o.goal_standoff_m = c.mission.goal_standoff_m;
  o.approach_min_altitude_m = c.mission.approach_min_altitude_m;
  o.min_goal_altitude_m = c.exploration.min_goal_altitude_m;
  o.max_goal_altitude_m = c.exploration.max_goal_altitude_m;
  o.camera_vfov_deg = setup.camera_vfov_deg;
  o.confirm_view_distance_m = c.mission.confirm_view_distance_m;
  o.nav_lookahead_m = c.mission.nav_lookahead_m;
  o.search = c.trajectory.search;
  return o;
}

ArrivalOptions ArrivalOptionsOf(const MissionCoreConfig& c, const MissionSetup& setup, bool confirm) {
  ArrivalOptions o;
  o.confirm = confirm;
  o.success_radius_m = c.mission.success_radius_m;
  o.reached_distance_m = c.exploration.reached_distance_m;
  o.confirm_view_max_time_s = c.mission.confirm_view_max_time_s;
  o.confirm_view_timeout_s = c.perception.confirm_view_timeout_s;
  o.camera_vfov_deg = setup.camera_vfov_deg;
  return o;
}

nlohmann::json Xyz(const Vec3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::string MissionSetup::Validate() const {
  if (flight_volume_W.IsEmpty()) return "flight_volume_W is empty";
  if (!(drone_radius_m > 0.0)) return FieldError("drone_radius_m", drone_radius_m, "must be > 0");
  if (!(v_max_m_s > 0.0)) return FieldError("v_max_m_s", v_max_m_s, "must be > 0");
  if (!(a_max_m_s2 > 0.0)) return FieldError("a_max_m_s2", a_max_m_s2, "must be > 0");
  if (!(omega_max_rad_s > 0.0)) return FieldError("omega_max_rad_s", omega_max_rad_s, "must be > 0");
  if (!(camera_vfov_deg > 0.0 && camera_vfov_deg < 180.0))
    return FieldError("camera_vfov_deg", camera_vfov_deg, "must be in (0, 180)");
  if (!start_W.p_W.allFinite() || !std::isfinite(start_W.yaw_rad)) return "start_W is not finite";
  return "";
}

MissionCoreConfig EffectiveConfig(const MissionCoreConfig& config_in, const MissionSetup& setup) {
  MissionCoreConfig config = config_in;
  config.vlm.dispatcher.query_budget = config.mission.max_vlm_queries;
  config.exploration.planner.strategy = ProfileOf(setup.method).tour_strategy;
  // The vehicle: one radius and one set of limits for every planner that needs them.
  planning::ExplorationOptions& planner = config.exploration.planner;
  planner.viewpoints.drone_radius_m = setup.drone_radius_m;
  planner.costs.drone_radius_m = setup.drone_radius_m;
  planner.costs.v_max_m_s = setup.v_max_m_s;
  planner.costs.omega_max_rad_s = setup.omega_max_rad_s;
  config.trajectory.optimizer.max_velocity_m_s = setup.v_max_m_s;
  config.trajectory.optimizer.max_acceleration_m_s2 = setup.a_max_m_s2;
  config.trajectory.yaw.max_yaw_rate_rad_s = setup.omega_max_rad_s;
  config.replan.max_acceleration_m_s2 = setup.a_max_m_s2;
  return config;
}

// Everything whose construction needs the validated config, the volume and the dispatcher.
struct Mission::Parts {
  Aabb volume;
  WorldModel world_model;
  planning::ExplorationPlanner planner;
  ReasoningPathway reasoning;
  // Trajectories and goals may use the whole flight volume: the exploration box bounds where the
  // search looks from (frontiers, viewpoints), not where the drone may fly — a height band must
  // not make a roof-top target or the way over a building unreachable.
  planning::OccupancyMapView occupancy_view;
  planning::EsdfDistanceField distance_field;
  TrajectoryFollower follower;
  SearchBehaviour search;
  NaiveAsyncSearch naive_search;
  NavigationBehaviour navigation;
  ArrivalConfirmation arrival;

  Parts(const MissionCoreConfig& config, const MissionSetup& setup, const Aabb& volume_in,
        const WorldModelOptions& world_options, const planning::ExplorationOptions& planner_options,
        const ReasoningOptions& reasoning_options, KeyframePolicy policy, reasoning::VlmDispatcher* dispatcher,
        perception::Detector* detector, bool confirm, TrajectoryFollower::PlanFn plan)
      : volume(volume_in),
        world_model(world_options),
        planner(planner_options),
        reasoning(reasoning_options, policy, setup.instruction, dispatcher, world_model.mutable_values(), detector),
        occupancy_view(world_model.occupancy(), setup.drone_radius_m, setup.flight_volume_W),
        distance_field(world_model.esdf()),
        follower(FollowerOptions(config), std::move(plan), setup.start_W),
        search(SearchOptionsOf(config)),
        naive_search(NaiveAsyncOptionsOf(config), volume),
        navigation(NavigationOptionsOf(config, setup)),
        arrival(ArrivalOptionsOf(config, setup, confirm)) {}
};

Mission::Mission(const MissionCoreConfig& config, const MissionSetup& setup, const Clock& wall, EventSink* events,
                 PlanHook on_plan)
    : config_(config),
      setup_(setup),
      profile_(&ProfileOf(setup.method)),
      realtime_(config.mission.executor == ExecutorKind::kRealTime),
      wall_(wall),
      events_(events),
      on_plan_(std::move(on_plan)) {
  vehicle_.p_W = setup.start_W.p_W;
  start_xy_W_ = setup.start_W.p_W.head<2>();
  vehicle_.yaw_rad = setup.start_W.yaw_rad;
}

Mission::~Mission() = default;

Result<std::unique_ptr<Mission>> Mission::Create(const MissionCoreConfig& config_in, const MissionSetup& setup,
                                                 std::unique_ptr<reasoning::VlmBackend> backend,
                                                 perception::Detector* detector, const Clock& clock,
                                                 const Clock& wall, EventSink* events, PlanHook on_plan) {
  if (backend == nullptr || detector == nullptr || events == nullptr) {
    return InvalidArgument("Mission::Create: backend, detector and events are required");
  }
  if (const std::string why = setup.Validate(); !why.empty()) return InvalidArgument("mission setup: " + why);
  const MissionCoreConfig config = EffectiveConfig(config_in, setup);
  const MethodProfile& profile = ProfileOf(setup.method);
  if (const std::string why = config.Validate(); !why.empty()) return InvalidArgument("config: " + why);

  // Exploration (frontiers and viewpoints) stays inside the flight volume and the configured
  // viewpoint box (exploration.planner.viewpoints.flight_volume_*: e.g. a height band).
  const Aabb& flight = setup.flight_volume_W;
  const Aabb volume = ExplorationVolume(flight, config.exploration.planner.viewpoints, setup.start_W.p_W,
                                       config.exploration.search_half_width_m);
  if (volume.IsEmpty()) {
    return InvalidArgument(fmt::format(
        "exploration.planner.viewpoints.flight_volume_min_m/max_m and exploration.search_half_width_m: no overlap "
        "with the scene's flight volume "
        "[{} {} {}] .. [{} {} {}]", flight.min.x(), flight.min.y(), flight.min.z(),
        flight.max.x(), flight.max.y(), flight.max.z()));
  }
  WorldModelOptions world_options;
  world_options.occupancy = config.maps.occupancy;
  world_options.frontiers.flight_volume_min_m = {volume.min.x(), volume.min.y(), volume.min.z()};
  world_options.frontiers.flight_volume_max_m = {volume.max.x(), volume.max.y(), volume.max.z()};
  world_options.esdf = config.maps.esdf;
  world_options.value = config.maps.value;
  planning::ExplorationOptions planner_options = config.exploration.planner;
  planner_options.viewpoints.flight_volume_min_m = world_options.frontiers.flight_volume_min_m;
  planner_options.viewpoints.flight_volume_max_m = world_options.frontiers.flight_volume_max_m;
  if (const std::string why = planner_options.Validate(); !why.empty()) {
    return InvalidArgument("exploration.planner (with the scene's flight volume): " + why);
  }

  std::unique_ptr<Mission> m(new Mission(config, setup, wall, events, std::move(on_plan)));
  // The dispatcher stamps blocking answers with `clock`: the executor's (steady in real time).
  m->dispatcher_ = std::make_unique<reasoning::VlmDispatcher>(std::move(backend), clock, config.vlm.dispatcher);
  // Rejecting a verified object the close views do not show is part of the confirmation on
  // arrival (ours); the paper's pipeline (confirm_on_arrival = false) keeps every verification.
  const bool confirm = ConfirmsOnArrival(profile, config.mission.confirm_on_arrival);
  ReasoningOptions reasoning_options = config.perception;
  if (!confirm) reasoning_options.clear_views_to_reject = 0;
  Mission* self = m.get();
  // Trajectory planning to a goal: the follower owns the flown trajectory and the replan policy;
  // the planner call is here because it reads this mission's maps (and is timed).
  auto plan = [self](const planning::TrajectoryRequest& request) {
    const double t0 = self->wall_.NowSeconds();
    planning::PlannedTrajectory planned = planning::PlanTrajectory(
        request, self->parts_->occupancy_view, self->parts_->distance_field, self->config_.trajectory, self->wall_);
    self->timings_.trajectory_ms.push_back((self->wall_.NowSeconds() - t0) * 1000.0);
    return planned;
  };
  m->parts_ = std::make_unique<Parts>(m->config_, setup, volume, world_options, planner_options, reasoning_options,
                                      profile.task1_keyframes, m->dispatcher_.get(), detector, confirm, plan);
  m->parts_->reasoning.SetQueryHorizon(config.mission.sim_time_limit_s);
  return m;
}

const planning::ExplorationOptions& Mission::planner_options() const { return parts_->planner.options(); }
const planning::OccupancyMapView& Mission::occupancy_view() const { return parts_->occupancy_view; }
const std::optional<VerifiedTarget>& Mission::verified() const { return parts_->reasoning.verified(); }
const perception::ObjectMap& Mission::objects() const { return parts_->reasoning.objects(); }
std::optional<double> Mission::task0_fallback_s() const { return parts_->reasoning.task0_fallback_s(); }
const std::vector<std::string>& Mission::categories() const { return parts_->reasoning.categories(); }
const map::ValueMap& Mission::values() const { return parts_->world_model.values(); }
const map::OccupancyMap& Mission::occupancy() const { return parts_->world_model.occupancy(); }
const Status& Mission::map_status() const { return parts_->world_model.status(); }
const std::vector<planning::FrontierCluster>& Mission::clusters() const { return parts_->planner.clusters(); }
const std::vector<double>& Mission::value_map_ms() const { return parts_->reasoning.value_map_ms(); }
double Mission::value_resolution_m() const { return parts_->world_model.values().storage_geometry().resolution_m(); }

void Mission::OnVehicleState(const VehicleState& state) {
  rotated_rad_ += AngleDistance(state.yaw_rad, vehicle_.yaw_rad);
  vehicle_ = state;
}

// The verified object's current estimate: the object map keeps fusing detections after the
// verification (closer views, better depth), so the snapshot taken at verification time can be
// metres off; navigation follows the live estimate.
Vec3d Mission::VerifiedPosition() const {
  const VerifiedTarget& v = *parts_->reasoning.verified();
  if (const perception::MapObject* o = parts_->reasoning.objects().Find(v.object_id)) return o->p_W;
  return v.p_W;
}

// A trajectory from the vehicle's state to `pose`; a failure is an event (the follower brakes).
PlanOutcome Mission::PlanTo(double now, const PoseYaw& pose, bool goal_directed, const std::optional<PoseYaw>& onward) {
  const PlanOutcome outcome = parts_->follower.PlanTo(now, {vehicle_.p_W, vehicle_.v_W, vehicle_.a_W}, vehicle_.yaw_rad,
                                                      pose, goal_directed, onward);
  if (!outcome.ok) events_->Emit(now, "plan_failed", {{"goal", Xyz(pose.p_W)}, {"message", outcome.message}});
  new_trajectory_ = true;  // a failure flies the braking trajectory
  return outcome;
}

FlightSetpoint Mission::Setpoint(double now, double dt) {
  TrajectoryFollower& follower = parts_->follower;
  // While the VLM is failing (ReasoningOptions::vlm_failures_to_fall_back) the drone does not
  // wait for it: the search goes on on geometry (issue 23's fallback).
  const bool pending_vlm =
      profile_->hovers_while_vlm_pending && dispatcher_->pending() > 0 && phase_ != Phase::kDone;
  const bool wait_for_vlm = pending_vlm && !parts_->reasoning.vlm_failing();
  if (pending_vlm && !wait_for_vlm) flew_while_vlm_failing_s_ += dt;
  if (wait_for_vlm && !hovering_for_vlm_) follower.HoldAt(vehicle_.Pose());
  hovering_for_vlm_ = wait_for_vlm;
  if (wait_for_vlm) {
    const FlightSetpoint hold = follower.HoldSetpoint();
    follower.Pause(dt);  // the flown trajectory waits with the drone
    return hold;
  }
  if (phase_ == Phase::kInitialise) {
    // Climb first (mission.initial_climb_to_m), then turn: the whole look-around at that height.
    // A vehicle that cannot get there turns anyway after kMaxClimbS.
    constexpr double kMaxClimbS = 20.0;
    Vec3d p_W = follower.hold().p_W;
    p_W.z() = std::max(p_W.z(), config_.mission.initial_climb_to_m);
    const bool climbing = vehicle_.p_W.z() < p_W.z() - 0.5 && now < kMaxClimbS;
    return FlightSetpoint::Hold({p_W, climbing ? vehicle_.yaw_rad : WrapAngle(vehicle_.yaw_rad + 1.0)});
  }
  return follower.Track(now, vehicle_.yaw_rad);
}

void Mission::OnScan(double now, const map::Scan& scan) {
  const ScopedWallTimer timer = timings_.Time(wall_, "integration");
  // The ESDF re-centres on the vehicle (its latest odometry), not on the scan's origin.
  const WorldModelUpdate update = parts_->world_model.Integrate(scan, vehicle_.p_W, &wall_);
  timings_.frontier_detection_ms.push_back(update.frontier_duration_s * 1000.0);
  if (!update.ok()) {
    // The state machine ends the mission at the next planning tick (Ending::kMapFailure).
    events_->Emit(now, "map_error", {{"stage", update.failed_stage}, {"message", update.status.ToString()}});
  }
}

void Mission::OnCameraFrames(double now, std::span<const perception::CameraFrame> frames) {
  ReasoningPathway& reasoning = parts_->reasoning;
  MissionObserver* const observer = events_->observer();
  if (config_.maps.depth_cameras.enabled) {
    // The cameras' depth goes into the maps like a LiDAR scan (frontiers and ESDF follow at once).
    const ScopedWallTimer timer = timings_.Time(wall_, "integration");
    for (const perception::CameraFrame& frame : frames) {
      const WorldModelUpdate update = parts_->world_model.Integrate(
          perception::DepthScan(frame, config_.maps.depth_cameras), vehicle_.p_W, &wall_);
      if (!update.ok()) {
        events_->Emit(now, "map_error", {{"stage", update.failed_stage}, {"message", update.status.ToString()}});
        break;
      }
    }
  }
  const ScopedWallTimer timer = timings_.Time(wall_, "reasoning");
  const auto show_objects = [&] {
    if (observer) {
      observer->OnObjects(now, reasoning.objects(),
                          reasoning.verified() ? std::optional<std::int64_t>(reasoning.verified()->object_id)
                                               : std::nullopt);
    }
  };
  if (profile_->task2_on_raw_frames) {
    if (frames.empty()) return;
    if (observer && now >= next_raw_frame_s_) observer->OnCameraImage(now, frames[0]);
    if (now >= next_raw_frame_s_ && reasoning.SubmitRawFrame(frames[0], now, config_.mission.success_radius_m)) {
      next_raw_frame_s_ = now + config_.mission.rec_task2_period_s;
    }
    show_objects();
    return;
  }
  for (const perception::CameraFrame& frame : frames) {
    const int queries_before = dispatcher_->queries_used();
    if (observer) observer->OnCameraImage(now, frame);
    reasoning.OnFrame(frame, now);
    if (observer && dispatcher_->queries_used() > queries_before) {
      observer->OnKeyframe(now, frame, "a VLM query was sent at this frame");
    }
  }
  events_->ReportNewRejections(now, reasoning.rejected(), "clear_views");
  show_objects();
}

void Mission::PollAnswers(double now) {
  ReasoningPathway& reasoning = parts_->reasoning;
  MissionObserver* const observer = events_->observer();
  const ScopedWallTimer timer = timings_.Time(wall_, "reasoning");
  const bool had = reasoning.verified().has_value();
  const std::int64_t had_id = had ? reasoning.verified()->object_id : 0;
  const Confirmation had_confirmation = reasoning.confirmation();
  const bool had_fallback = reasoning.task0_fallback_s().has_value();
  for (const reasoning::VlmAnswer& a : reasoning.Poll(now, parts_->world_model.occupancy(), &wall_)) {
    if (a.task == reasoning::VlmTask::kTask1 && a.ok()) parts_->search.OnValuesChanged();
    if (observer && a.task == reasoning::VlmTask::kTask1 && a.ok()) observer->OnValueMap(now, parts_->world_model.values());
    events_->Emit(now, "vlm_answer",
                  {{"task", reasoning::VlmTaskName(a.task)}, {"status", reasoning::QueryStatusName(a.status)},
                   {"send_time_s", a.send_time_s}, {"receive_time_s", a.receive_time_s}, {"raw", a.raw_text}});
    if (profile_->stops_on_found && a.task == reasoning::VlmTask::kTask2 && a.task2() && a.task2()->found) {
      stop_requested_ = true;
    }
  }
  if (!had_fallback && reasoning.task0_fallback_s()) {
    events_->Emit(now, "vlm_fallback", {{"task", "task0"}, {"categories", reasoning.categories()}});
  }
  events_->ShowNewQueries(dispatcher_->log());
  events_->ReportNewRejections(now, reasoning.rejected(), "confirmation");
  if (had_confirmation != Confirmation::kConfirmed && reasoning.confirmation() == Confirmation::kConfirmed) {
    events_->Emit(now, "confirmed", {{"object_id", reasoning.verified()->object_id},
                                     {"without_view", reasoning.confirmed_without_view()}});
  }
  if (reasoning.verified() && (!had || reasoning.verified()->object_id != had_id)) {
    // The detection id lets the caller add what it knows of the detection (the simulator
    // harness: the ground-truth instance) to the event.
    events_->Emit(now, "verified", {{"object_id", reasoning.verified()->object_id},
                                    {"detection_id", reasoning.verified()->detection_id}});
    if (profile_->stops_on_found) stop_requested_ = true;
  }
}

// Exploration goal selection: when the search behaviour wants a new route, the planner brings
// clusters and viewpoints up to date and plans the tour; the behaviour picks the goal from it.
// Returns false when no viewpoint is left to choose now.
bool Mission::SelectExplorationGoal(double now, bool* goal_changed) {
  Parts& p = *parts_;
  MissionObserver* const observer = events_->observer();
  // Clusters and viewpoints are brought up to date only when a tour is wanted (they are read
  // nowhere else), so their cost is paid at the tour rate, not the LiDAR rate. The paper's
  // "Front.+VP." is this update (clusters and viewpoints); the tracker's per-scan frontier
  // detection is reported apart (timing_ms.frontier_detection).
  const planning::ExplorationUpdateResult er =
      p.planner.Update(p.world_model.occupancy(), p.world_model.frontiers(), p.world_model.values(), &wall_);
  if (observer) observer->OnClusters(now, p.planner.clusters());
  timings_.frontier_viewpoint_ms.push_back(er.duration_ms);
  // The planner's clock bounds the SOP. In simulated time it gets none, so the SOP's iteration
  // cap alone ends it and the tour does not depend on the machine's load; the wall clock then
  // only times (the timing clock).
  if (config_.exploration.search_ring_start_radius_m > 0.0) {
    if (!first_plan_s_) first_plan_s_ = now;
    // The ring keeps what the planner grew it to when it ran out of clusters inside.
    const double grown = p.planner.search_ring() ? p.planner.search_ring()->radius_m : 0.0;
    p.planner.set_search_ring(planning::SearchRing{
        start_xy_W_, std::max(grown, config_.exploration.SearchRingRadius(now - *first_plan_s_)),
        config_.exploration.search_ring_step_m, config_.exploration.search_ring_admits_distinct_values});
  }
  const planning::ExplorationPlan plan =
      p.planner.Plan(vehicle_.Pose(), p.world_model.occupancy(), realtime_ ? &wall_ : nullptr, vehicle_.v_W, &wall_);
  timings_.global_tour_ms.push_back(plan.timings.global_tour_ms);
  if (on_plan_) on_plan_(now, plan);
  timings_.local_refinement_ms.push_back(plan.timings.local_refinement_ms);
  tour_.clear();
  for (const auto& viewpoint : plan.route) tour_.push_back(viewpoint.pose_W);
  const SelectionStatus selection = p.search.Select(now, plan.route);
  if (selection == SelectionStatus::kNoViewpoint) return false;
  if (selection == SelectionStatus::kNewGoal) {
    *goal_changed = true;
    const PoseYaw& goal = *p.search.goal();
    events_->Emit(now, "tour", {{"goal", {goal.p_W.x(), goal.p_W.y(), goal.p_W.z(), goal.yaw_rad}},
                                {"clusters", plan.clusters_total}, {"route", plan.route.size()},
                                {"strategy", planning::TourStrategyName(plan.strategy)}});
    if (observer) {
      TourInfo tour{now, {vehicle_.Pose()}, {}, plan.tour_cost_s, planning::TourStrategyName(plan.strategy)};
      for (std::size_t i = 0; i < plan.route.size(); ++i) {
        tour.waypoints.push_back(plan.route[i].pose_W);
        tour.cluster_ids.push_back(i < plan.cluster_order.size() ? static_cast<std::int64_t>(plan.cluster_order[i]) : -1);
      }
      observer->OnTour(tour);
    }
  }
  return true;
}

MissionCommand Mission::Tick(double now) {
  new_trajectory_ = false;
  if (!ending_) StepTick(now);
  MissionCommand c;
  c.phase = phase_;
  c.ending = ending_;
  const TrajectoryFollower& follower = parts_->follower;
  c.hold_W = follower.hold();
  if (ending_) {
    c.kind = MissionCommand::Kind::kDone;
  } else if (phase_ != Phase::kInitialise && follower.has_trajectory() && !follower.TrajectoryFinished(now)) {
    c.kind = MissionCommand::Kind::kTrack;
    c.trajectory = &follower.trajectory();
    c.trajectory_start_s = now - follower.TrajectoryTime(now);
  }
  c.new_trajectory = new_trajectory_;
  return c;
}

// Planning pathway (10 Hz): state machine, goals, replanning.
void Mission::StepTick(double now) {
  Parts& p = *parts_;
  ReasoningPathway& reasoning = p.reasoning;
  TrajectoryFollower& follower = p.follower;
  if (realtime_) PollAnswers(now);
  const ScopedWallTimer timer = timings_.Time(wall_, "planning");
  if (phase_ == Phase::kInitialise && now < 1e-9) reasoning.Start(now);
  PhaseInputs in;
  in.t_s = now;
  in.time_limit_s = config_.mission.sim_time_limit_s;
  in.rotated_rad = rotated_rad_;
  in.initial_rotation_rad = config_.mission.initial_rotation_rad;
  in.collided = collided_;
  in.map_failed = !p.world_model.status().ok();
  in.target_verified = reasoning.verified().has_value() && profile_->navigates_to_verified;
  in.stop_requested = stop_requested_;
  if (phase_ == Phase::kNavigate && p.navigation.goal() && reasoning.verified()) {  // (a rejection clears it until StepPhase)
    // Confirmation on arrival (our addition; mission.confirm_on_arrival = false is the paper):
    // hold beside the object until a close view agrees, or resume the search when it does not.
    ArrivalInputs a;
    a.now_s = now;
    a.drone_p_W = vehicle_.p_W;
    a.stopped = vehicle_.v_W.norm() < config_.mission.stop_speed_m_s;
    a.trajectory_finished = follower.TrajectoryFinished(now);
    a.goal_W = p.navigation.goal()->p_W;
    a.goal_is_final = p.navigation.goal_is_final();
    a.goal_is_view = p.navigation.goal_is_view();
    a.object_id = reasoning.verified()->object_id;
    a.object_W = VerifiedPosition();
    a.confirmation = reasoning.confirmation();
    const ArrivalStep arrived = p.arrival.Update(a);
    if (arrived.view_given_up) {
      p.navigation.DropView();
      events_->Emit(now, "confirm_view_given_up", {{"object_id", a.object_id}});
    }
    if (arrived.request_confirmation) {
      reasoning.RequestConfirmation(now);
      events_->Emit(now, "confirm_request", {{"object_id", reasoning.verified()->object_id}});
    }
    in.at_goal_and_stopped = arrived.arrived;
  }
  in.budget_exhausted = dispatcher_->queries_remaining() <= 0 && dispatcher_->pending() == 0 && !reasoning.verified();
  in.nothing_to_explore = p.search.NothingToExplore();
  const PhaseStep step = StepPhase(phase_, in);
  if (step.phase != phase_) {
    events_->Transition(now, PhaseName(phase_), PhaseName(step.phase), TransitionReason(phase_, step));
    if (step.phase == Phase::kNavigate) pending_replan_ = true;
    if (phase_ == Phase::kNavigate && step.phase == Phase::kSearch) {
      // The verified object was rejected: explore again from here.
      p.navigation.Reset();
      p.search.Resume();
      p.naive_search.Resume();
      p.arrival.ResetArrival();
      follower.ResetReplanMonitor();
    }
    if (phase_ == Phase::kInitialise) follower.HoldAt(vehicle_.Pose());
    phase_ = step.phase;
  }
  if (step.ending) {
    ending_ = step.ending;
    follower.Stop(vehicle_.Pose());
    return;
  }
  if (phase_ == Phase::kInitialise || hovering_for_vlm_) return;

  bool goal_changed = pending_replan_;
  pending_replan_ = false;
  bool goal_directed = false;
  PoseYaw target_pose;
  if (phase_ == Phase::kNavigate) {
    const bool gave_up = follower.gave_up();
    if (gave_up) follower.ResetReplanMonitor();
    goal_directed = true;
    const NavigationStep nav = p.navigation.Update(VerifiedPosition(), vehicle_.p_W, vehicle_.yaw_rad,
                                                   p.arrival.Viewing(reasoning.confirmation()), gave_up,
                                                   p.occupancy_view, wall_);
    if (nav.goal_changed) goal_changed = true;
    target_pose = nav.goal_W;
  } else if (profile_->search == SearchMode::kNaiveAsync) {
    // The VLM's answer is the motion: along the best keyframe's view, from where it was taken.
    if (p.naive_search.Update(reasoning.TakeNewValues())) goal_changed = true;
    if (!p.naive_search.goal()) return;
    target_pose = *p.naive_search.goal();
  } else {
    const bool gave_up = follower.gave_up();
    // A trajectory through the goal that has been flown to its end passed the goal.
    if (follower.passes_through() && follower.TrajectoryFinished(now) && !gave_up) p.search.OnPassedThrough();
    if (p.search.SelectionDue(now, vehicle_.p_W, gave_up)) {
      if (gave_up) follower.ResetReplanMonitor();
      if (!SelectExplorationGoal(now, &goal_changed)) return;
    }
    if (!p.search.goal()) return;
    target_pose = *p.search.goal();
  }
  goal_ = target_pose;

  if (follower.ShouldReplan(now, vehicle_.p_W, target_pose.p_W, goal_changed, phase_ == Phase::kNavigate,
                            &p.distance_field)) {
    // Exploring with an onward viewpoint: through the goal without stopping, to rest there.
    const bool exploring = phase_ == Phase::kSearch && profile_->search != SearchMode::kNaiveAsync;
    const PlanOutcome outcome =
        PlanTo(now, target_pose, goal_directed, exploring ? p.search.onward() : std::nullopt);
    if (!outcome.ok && phase_ == Phase::kSearch && follower.gave_up()) {
      // The goal is unreachable: another one next tick (a viewpoint is not chosen again).
      const bool had_goal = profile_->search == SearchMode::kNaiveAsync ? p.naive_search.goal().has_value()
                                                                        : p.search.goal().has_value();
      if (had_goal) {
        if (profile_->search == SearchMode::kNaiveAsync) p.naive_search.OnGoalUnreachable();
        else p.search.OnGoalUnreachable();
        follower.ResetReplanMonitor();
      }
    }
  }
}

void Mission::Finish(double now) {
  // Queries still in flight are counted in vlm_queries: the replay logs them too, as unanswered.
  if (dispatcher_->CloseUnanswered(now) > 0) events_->ShowNewQueries(dispatcher_->log());
}

}  // namespace airhunt::mission
