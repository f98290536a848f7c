#include "airhunt/mission/episode_runner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>

#include "airhunt/core/data_path.hpp"
#include "airhunt/mission/arrival_confirmation.hpp"
#include "airhunt/mission/episode_observer.hpp"
#include "airhunt/mission/event_sink.hpp"
#include "airhunt/mission/executor.hpp"
#include "airhunt/mission/exploration.hpp"
#include "airhunt/mission/method_profile.hpp"
#include "airhunt/mission/navigation_goal.hpp"
#include "airhunt/mission/reasoning_pathway.hpp"
#include "airhunt/mission/search_behaviour.hpp"
#include "airhunt/mission/state_machine.hpp"
#include "airhunt/mission/timings.hpp"
#include "airhunt/mission/trajectory_follower.hpp"
#include "airhunt/mission/world_model.hpp"
#include "airhunt/planning/exploration_planner.hpp"
#include "airhunt/planning/map_adapters.hpp"
#include "airhunt/perception/depth_scan.hpp"
#include "airhunt/planning/trajectory_planner.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/collision.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/ground_truth_path.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::mission {

namespace {

// The parts' options, from the one configuration (each key feeds exactly one field here).
TrajectoryFollowerOptions FollowerOptions(const MissionConfig& c) {
  TrajectoryFollowerOptions o;
  o.replan = c.replan;
  o.max_velocity_m_s = c.trajectory.optimizer.max_velocity_m_s;
  o.max_acceleration_m_s2 = c.trajectory.optimizer.max_acceleration_m_s2;
  o.reached_distance_m = c.exploration.reached_distance_m;
  return o;
}

SearchOptions SearchOptionsOf(const MissionConfig& c) {
  SearchOptions o;
  o.replan_period_s = c.exploration.replan_period_s;
  o.reached_distance_m = c.exploration.reached_distance_m;
  o.nothing_to_explore_after_s = c.exploration.nothing_to_explore_after_s;
  o.planning_rate_hz = c.mission.planning_rate_hz;
  return o;
}

NaiveAsyncOptions NaiveAsyncOptionsOf(const MissionConfig& c) {
  NaiveAsyncOptions o;
  o.step_m = c.mission.naive_async_step_m;
  o.min_altitude_m = c.exploration.min_goal_altitude_m;
  o.max_altitude_m = c.exploration.max_goal_altitude_m;
  return o;
}

NavigationGoalOptions NavigationOptionsOf(const MissionConfig& c) {
  NavigationGoalOptions o;
  o.success_radius_m = c.mission.success_radius_m;
  o.goal_standoff_m = c.mission.goal_standoff_m;
  o.approach_min_altitude_m = c.mission.approach_min_altitude_m;
  o.min_goal_altitude_m = c.exploration.min_goal_altitude_m;
  o.max_goal_altitude_m = c.exploration.max_goal_altitude_m;
  o.camera_vfov_deg = c.sim.camera.vfov_deg;
  o.confirm_view_distance_m = c.mission.confirm_view_distance_m;
  o.nav_lookahead_m = c.mission.nav_lookahead_m;
  o.search = c.trajectory.search;
  return o;
}

ArrivalOptions ArrivalOptionsOf(const MissionConfig& c, bool confirm) {
  ArrivalOptions o;
  o.confirm = confirm;
  o.success_radius_m = c.mission.success_radius_m;
  o.reached_distance_m = c.exploration.reached_distance_m;
  o.confirm_view_max_time_s = c.mission.confirm_view_max_time_s;
  o.confirm_view_timeout_s = c.perception.confirm_view_timeout_s;
  o.camera_vfov_deg = c.sim.camera.vfov_deg;
  return o;
}

nlohmann::json Xyz(const Vec3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

nlohmann::json ToJson(const ValueSignal& v) {
  const auto opt = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  return {{"auroc_first", opt(v.auroc_first)},
          {"auroc_end", opt(v.auroc_end)},
          {"first_t_s", v.first_t_s},
          {"target_voxels_first", v.target_voxels_first},
          {"target_voxels_end", v.target_voxels_end},
          {"target_radius_m", ValueSignal::kTargetRadiusM},
          {"plans", v.plans},
          {"precedence_share", v.precedence_share},
          {"value_spread_median", v.value_spread_median},
          {"value_std_median", v.value_std_median}};
}

nlohmann::json ToJson(const EpisodeResult& r) {
  nlohmann::json j;
  j["success"] = r.success;
  j["oracle_success"] = r.oracle_success;
  j["spl"] = r.spl;
  j["dtg_m"] = r.dtg_m;
  j["flight_time_s"] = r.flight_time_s;
  j["path_length_m"] = r.path_length_m;
  j["shortest_path_m"] = r.shortest_path_m;
  j["shortest_path_source"] = r.shortest_path_source;
  j["vlm_queries"] = r.vlm_queries;
  j["vlm_errors"] = reasoning::ToJson(r.vlm_errors);
  j["failure"] = FailureReasonName(r.failure);
  j["sim_time_s"] = r.sim_time_s;
  j["sim_speed"] = r.sim_speed;
  j["wall_time_s"] = r.wall_time_s;
  j["timing_ms"] = r.timing_ms;
  j["wall_breakdown_s"] = r.wall_breakdown_s;
  j["value_signal"] = ToJson(r.value_signal);
  j["instruction"] = r.instruction;
  j["target_id"] = r.target_id;
  j["target_description"] = r.target_description;
  j["verified_object_id"] = r.verified_object_id ? nlohmann::json(*r.verified_object_id) : nlohmann::json(nullptr);
  j["start"] = {r.start_W.p_W.x(), r.start_W.p_W.y(), r.start_W.p_W.z(), r.start_W.yaw_rad};
  j["method"] = r.method;
  j["family"] = r.family;
  j["world_seed"] = r.world_seed;
  j["run_seed"] = r.run_seed;
  j["message"] = r.message;
  nlohmann::json traj = nlohmann::json::array();
  for (const TrajectorySample& s : r.trajectory) {
    traj.push_back({s.t_s, s.pose_W.p_W.x(), s.pose_W.p_W.y(), s.pose_W.p_W.z(), s.pose_W.yaw_rad});
  }
  j["trajectory"] = traj;
  return j;
}

Result<EpisodeResult> RunEpisode(const EpisodeSpec& spec, const MissionConfig& config_in, const RunHooks& hooks) {
  MissionConfig config = config_in;
  const auto& families = world::FamilyNames();
  if (std::find(families.begin(), families.end(), spec.family) == families.end()) {
    std::string valid;
    for (const std::string& f : families) valid += (valid.empty() ? "" : ", ") + f;
    return InvalidArgument("unknown world family '" + spec.family + "' (valid: " + valid + ")");
  }
  config.world.family = spec.family;
  config.world.seed = spec.world_seed;
  config.vlm.dispatcher.query_budget = config.mission.max_vlm_queries;
  const MethodProfile& profile = ProfileOf(spec.method);
  config.exploration.planner.strategy = profile.tour_strategy;
  if (const std::string why = config.Validate(); !why.empty()) return InvalidArgument("config: " + why);
  if ((hooks.cached_scene == nullptr) != (hooks.cached_caster == nullptr)) {
    return InvalidArgument("RunHooks: cached_scene and cached_caster go together");
  }
  const bool realtime = config.mission.executor == ExecutorKind::kRealTime;
  if (config.vlm.backend == "openai" && !hooks.make_backend) {
    return InvalidArgument("vlm.backend = 'openai': the caller must supply the back end (RunHooks::make_backend)");
  }

  SteadyClock own_wall;
  const Clock& wall = hooks.wall_clock != nullptr ? *hooks.wall_clock : own_wall;

  // --- world --------------------------------------------------------------------------------
  std::optional<world::Scene> own_scene;
  std::unique_ptr<world::RayCaster> own_caster;
  const world::Scene* scene = hooks.cached_scene;
  const world::RayCaster* caster = hooks.cached_caster;
  if (scene == nullptr) {
    Result<world::Scene> generated = world::GenerateScene(config.world);
    if (!generated.ok()) return generated.status();
    own_scene = std::move(*generated);
    scene = &*own_scene;
    Result<std::unique_ptr<world::RayCaster>> made = world::RayCaster::Create(*scene);
    if (!made.ok()) return made.status();
    own_caster = std::move(*made);
    caster = own_caster.get();
  }
  if (scene->objects.empty()) return InvalidArgument("world '" + spec.family + "' has no objects");
  const RngStreams streams(spec.run_seed);

  // --- target and instruction ----------------------------------------------------------------
  const world::SceneObject* target = nullptr;
  if (spec.target_id) {
    target = scene->FindObject(*spec.target_id);
    if (target == nullptr) {
      return InvalidArgument("target id " + std::to_string(*spec.target_id) + ": no such object in world '" +
                             spec.family + "' seed " + std::to_string(spec.world_seed));
    }
  } else if (!spec.instruction.empty()) {
    Result<sim::ParsedInstruction> kw = sim::ParseInstruction(spec.instruction);
    if (!kw.ok()) return InvalidArgument("instruction: " + kw.status().message());
    for (const world::SceneObject& o : scene->objects) {
      if (o.category != kw->category || (!kw->colour.empty() && o.colour != kw->colour)) continue;
      const bool surface_ok = kw->surroundings.empty() || std::find(kw->surroundings.begin(), kw->surroundings.end(),
                                                                    o.surface) != kw->surroundings.end();
      if (target == nullptr || (surface_ok && target->distractor_of != world::kNoInstance)) target = &o;
      if (surface_ok && o.distractor_of == world::kNoInstance) break;
    }
    if (target == nullptr) {
      return InvalidArgument("instruction '" + spec.instruction + "': no object in world '" + spec.family +
                             "' seed " + std::to_string(spec.world_seed) + " matches it");
    }
  } else {
    Rng pick = streams.Stream("target");
    std::vector<const world::SceneObject*> primary;
    for (const world::SceneObject& o : scene->objects) {
      if (o.distractor_of == world::kNoInstance) primary.push_back(&o);
    }
    if (primary.empty()) primary.push_back(&scene->objects.front());
    target = primary[static_cast<std::size_t>(pick.UniformInt(0, static_cast<std::int64_t>(primary.size()) - 1))];
  }
  std::string instruction = spec.instruction;
  if (instruction.empty()) {
    Rng words = streams.Stream("instruction");
    instruction = sim::GenerateInstruction(*scene, *target, words);
  }

  PoseYaw start;
  if (spec.start_W) {
    start = *spec.start_W;
  } else {
    Rng spawn_rng = streams.Stream("spawn");
    Result<PoseYaw> s = sim::FindSpawnPose(*scene, *caster, *target, config.sim.spawn, spawn_rng);
    if (!s.ok()) return s.status();
    start = *s;
  }

  EpisodeResult result;
  result.instruction = instruction;
  result.target_id = target->instance_id;
  result.target_description = target->Describe();
  result.start_W = start;
  result.method = MethodName(spec.method);
  result.family = spec.family;
  result.world_seed = spec.world_seed;
  result.run_seed = spec.run_seed;
  const double radius = config.mission.success_radius_m;
  {
    sim::GroundTruthPathOptions gt = config.sim.ground_truth;
    gt.drone_radius_m = config.sim.drone.radius_m;
    gt.success_radius_m = radius;
    Result<sim::GroundTruthPath> path = sim::ShortestPathToTarget(*scene, *caster, start.p_W, *target, gt);
    if (path.ok()) {
      result.shortest_path_m = path->length_m;
      result.shortest_path_source = "ground_truth";
    } else {
      // A lower bound keeps SPL defined when the lattice search fails (reported in the result).
      result.shortest_path_m = std::max(0.0, sim::DistanceToObject(start.p_W, *target) - radius);
      result.shortest_path_source = "straight_line (" + path.status().ToString() + ")";
    }
  }
  EventSink events(hooks.on_event, hooks.observer);
  EpisodeObserver* const observer = events.observer();

  // --- the maps and the pathways ------------------------------------------------------------
  // Exploration (frontiers and viewpoints) stays inside the scene's flight volume and the
  // configured viewpoint box (exploration.planner.viewpoints.flight_volume_*: e.g. a height band).
  const Aabb scene_volume = scene->flight_volume.AsAabb();
  const Aabb volume = ExplorationVolume(scene_volume, config.exploration.planner.viewpoints, start.p_W,
                                       config.exploration.search_half_width_m);
  if (volume.IsEmpty()) {
    return InvalidArgument(fmt::format(
        "exploration.planner.viewpoints.flight_volume_min_m/max_m and exploration.search_half_width_m: no overlap "
        "with the scene's flight volume "
        "[{} {} {}] .. [{} {} {}]", scene_volume.min.x(), scene_volume.min.y(), scene_volume.min.z(),
        scene_volume.max.x(), scene_volume.max.y(), scene_volume.max.z()));
  }
  WorldModelOptions world_options;
  world_options.occupancy = config.maps.occupancy;
  world_options.frontiers.flight_volume_min_m = {volume.min.x(), volume.min.y(), volume.min.z()};
  world_options.frontiers.flight_volume_max_m = {volume.max.x(), volume.max.y(), volume.max.z()};
  world_options.esdf = config.maps.esdf;
  world_options.value = config.maps.value;
  WorldModel world_model(world_options);
  planning::ExplorationOptions planner_options = config.exploration.planner;
  planner_options.viewpoints.flight_volume_min_m = world_options.frontiers.flight_volume_min_m;
  planner_options.viewpoints.flight_volume_max_m = world_options.frontiers.flight_volume_max_m;
  planner_options.viewpoints.drone_radius_m = config.sim.drone.radius_m;
  planner_options.costs.drone_radius_m = config.sim.drone.radius_m;
  if (const std::string why = planner_options.Validate(); !why.empty()) {
    return InvalidArgument("exploration.planner (with the scene's flight volume): " + why);
  }
  planning::ExplorationPlanner planner(planner_options);
  if (observer) {
    observer->OnStart({spec.family, spec.world_seed, config.world.size_m, instruction, MethodName(spec.method),
                       spec.run_seed, target->instance_id, target->Describe(), target->Bounds(), start,
                       world_model.values().storage_geometry().resolution_m(), world::HashToHex(HashOptions(config)),
                       scene});
  }

  std::unique_ptr<Executor> executor;
  if (realtime) executor = std::make_unique<RealTimeExecutor>();
  else executor = std::make_unique<SimExecutor>();

  std::unique_ptr<reasoning::VlmBackend> backend;
  if (hooks.make_backend) backend = hooks.make_backend();
  else {
    const std::string affinity_file =
        config.vlm.affinity_file.empty() ? DataFilePath("affinity/affinity.yaml") : config.vlm.affinity_file;
    Result<sim::AffinityTable> affinity = sim::LoadAffinityTableFile(affinity_file);
    if (!affinity.ok()) return affinity.status();
    backend = std::make_unique<sim::SimulatedVlm>(config.vlm.simulated, streams.Stream("vlm").Next(),
                                                  sim::BuildAppearanceTable(*scene), std::move(*affinity));
  }
  if (observer) backend = std::make_unique<ObservedVlmBackend>(std::move(backend), observer);
  sim::SimulatedDetector detector(*scene, config.perception.detector, streams.Stream("detector").Next());
  ObservedDetector observed_detector(&detector, observer);
  // The dispatcher stamps blocking answers with this clock: the executor's (steady in real time).
  reasoning::VlmDispatcher dispatcher(std::move(backend), executor->clock(), config.vlm.dispatcher);
  // Rejecting a verified object the close views do not show is part of the confirmation on
  // arrival (ours); the paper's pipeline (confirm_on_arrival = false) keeps every verification.
  const bool confirm = ConfirmsOnArrival(profile, config.mission.confirm_on_arrival);
  ReasoningOptions reasoning_options = config.perception;
  if (!confirm) reasoning_options.clear_views_to_reject = 0;
  ReasoningPathway reasoning(reasoning_options, profile.task1_keyframes, instruction, &dispatcher,
                             world_model.mutable_values(), &observed_detector);
  reasoning.SetQueryHorizon(config.mission.sim_time_limit_s);

  const auto rig = sim::ThreeCameraRig(config.sim.camera);
  const sim::DroneOptions& drone_options = config.sim.drone;
  // Trajectories and goals may use the scene's whole flight volume: the exploration box bounds
  // where the search looks from (frontiers, viewpoints), not where the drone may fly — a height
  // band must not make a roof-top target or the way over a building unreachable.
  const planning::OccupancyMapView occupancy_view(world_model.occupancy(), drone_options.radius_m, scene_volume);
  const planning::EsdfDistanceField distance_field(world_model.esdf());

  // --- mission state ---------------------------------------------------------------------------
  EpisodeTimings timings;
  sim::DroneState drone;
  drone.p_W = start.p_W;
  drone.yaw_rad = start.yaw_rad;
  Phase phase = Phase::kInitialise;
  std::optional<Ending> ending;
  double rotated_rad = 0.0;
  bool collided = false;
  std::string collision_detail;  // what was hit and what the map knew there (for the message)
  bool stop_requested = false;
  // Trajectory planning to a goal: the follower owns the flown trajectory and the replan policy;
  // the planner call is here because it reads this episode's maps (and is timed).
  TrajectoryFollower follower(
      FollowerOptions(config),
      [&](const planning::TrajectoryRequest& request) {
        const double t0 = wall.NowSeconds();
        planning::PlannedTrajectory planned =
            planning::PlanTrajectory(request, occupancy_view, distance_field, config.trajectory, wall);
        timings.trajectory_ms.push_back((wall.NowSeconds() - t0) * 1000.0);
        return planned;
      },
      start);
  // Exploration goal selection (from the planner's route) and its naive-async variant.
  SearchBehaviour search(SearchOptionsOf(config));
  NaiveAsyncSearch naive_search(NaiveAsyncOptionsOf(config), volume);
  NavigationBehaviour navigation(NavigationOptionsOf(config));
  ArrivalConfirmation arrival(ArrivalOptionsOf(config, confirm));
  bool pending_replan = false;
  std::uint64_t lidar_index = 0;
  double next_sample_s = 0.0;
  double next_raw_frame_s = 0.0;
  bool hovering_for_vlm = false;
  // Value signal (ground truth after the fact, see ValueSignal): per plan, the clusters' values.
  std::vector<double> plan_spreads, plan_stds;
  int plans_with_precedence = 0;
  ValueSignal& signal = result.value_signal;
  const auto rank_target = [&] {
    return map::RankRegion(world_model.values(), target->Bounds(), ValueSignal::kTargetRadiusM);
  };
  std::vector<Vec3d> flown_W{start.p_W};  // every physics step, for sim::ComputeMetrics

  // The verified object's current estimate: the object map keeps fusing detections after the
  // verification (closer views, better depth), so the snapshot taken at verification time can be
  // metres off; navigation follows the live estimate.
  auto verified_position = [&]() -> Vec3d {
    const VerifiedTarget& v = *reasoning.verified();
    if (const perception::MapObject* o = reasoning.objects().Find(v.object_id)) return o->p_W;
    return v.p_W;
  };
  // A trajectory from the drone's state to `pose`; a failure is an event (the follower brakes).
  auto plan_to = [&](double now, const PoseYaw& pose, bool goal_directed) {
    const PlanOutcome outcome = follower.PlanTo(now, {drone.p_W, drone.v_W, drone.a_W}, drone.yaw_rad, pose, goal_directed);
    if (!outcome.ok) events.Emit(now, "plan_failed", {{"goal", Xyz(pose.p_W)}, {"message", outcome.message}});
    return outcome;
  };

  // Physics (100 Hz): track the reference, integrate, check collision and the metrics.
  const double dt = 1.0 / drone_options.rate_hz;
  executor->AddPeriodic("physics", dt, dt, [&](double now) {
    const ScopedWallTimer timer = timings.Time(wall, "physics");
    const bool wait_for_vlm = profile.hovers_while_vlm_pending && dispatcher.pending() > 0 && phase != Phase::kDone;
    if (wait_for_vlm && !hovering_for_vlm) follower.HoldAt(drone.Pose());
    hovering_for_vlm = wait_for_vlm;
    FlightSetpoint setpoint;
    if (wait_for_vlm) {
      setpoint = follower.HoldSetpoint();
      follower.Pause(dt);  // the flown trajectory waits with the drone
    } else if (phase == Phase::kInitialise) {
      setpoint = FlightSetpoint::Hold({follower.hold().p_W, WrapAngle(drone.yaw_rad + 1.0)});
    } else {
      setpoint = follower.Track(now, drone.yaw_rad);
    }
    const sim::DroneReference ref{setpoint.p_W, setpoint.v_W, setpoint.a_W, setpoint.yaw_rad};
    const Vec3d p_before = drone.p_W;
    const double yaw_before = drone.yaw_rad;
    drone = sim::StepDrone(drone, ref, drone_options);
    drone.t_s = now;
    if ((drone.p_W - p_before).squaredNorm() > 0.0) flown_W.push_back(drone.p_W);
    rotated_rad += AngleDistance(drone.yaw_rad, yaw_before);
    if (const sim::CollisionResult hit = sim::CheckSphere(*caster, drone.p_W, drone_options.radius_m, 0.0);
        hit.collided && !collided) {
      collided = true;
      static constexpr const char* kStateNames[] = {"unknown", "free", "occupied"};
      const map::VoxelState known = world_model.occupancy().State(hit.contact_W);
      collision_detail = fmt::format("hit {} (instance {}) at ({:.2f} {:.2f} {:.2f}) flying {:.2f} m/s; the map had it {}",
                                     world::LabelName(hit.label), hit.instance, hit.contact_W.x(), hit.contact_W.y(),
                                     hit.contact_W.z(), drone.v_W.norm(), kStateNames[static_cast<int>(known)]);
      events.Emit(now, "collision", {{"label", world::LabelName(hit.label)}, {"instance", hit.instance},
                                     {"contact", Xyz(hit.contact_W)},
                                     {"speed_mps", drone.v_W.norm()}, {"map_state", kStateNames[static_cast<int>(known)]}});
    }
    if (observer) observer->OnPose(now, drone.Pose(), drone.v_W);
    if (now >= next_sample_s) {
      next_sample_s += config.mission.trajectory_sample_s;
      result.trajectory.push_back({now, drone.Pose(), drone.v_W.norm()});
      events.Emit(now, "pose", {{"p", Xyz(drone.p_W)}, {"yaw", drone.yaw_rad}});
    }
  });

  // LiDAR: rays of the pattern; no-return rays are reported beyond the range (free space).
  executor->AddPeriodic("lidar", 1.0 / config.sim.lidar.rate_hz, 0.0, [&](double now) {
    map::Scan scan;
    {
      const ScopedWallTimer timer = timings.Time(wall, "lidar");
      const std::vector<Vec3f> dirs_B = sim::LidarDirections_B(config.sim.lidar, lidar_index++);
      const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(drone.yaw_rad), Vec3f::UnitZ()).toRotationMatrix();
      const Vec3f origin = drone.p_W.cast<float>();
      std::vector<world::Ray> rays(dirs_B.size());
      for (std::size_t i = 0; i < dirs_B.size(); ++i) {
        rays[i].origin_W = origin;
        rays[i].direction_W = R * dirs_B[i];
        rays[i].t_min_m = static_cast<float>(config.sim.lidar.min_range_m);
        rays[i].t_max_m = static_cast<float>(config.sim.lidar.range_m);
      }
      std::vector<world::RayHit> hits(rays.size());
      caster->CastMany(rays, hits);
      scan.origin_W = origin;
      scan.max_range_m = static_cast<float>(config.sim.lidar.range_m);
      scan.points_W.reserve(rays.size());
      const float beyond = static_cast<float>(config.sim.lidar.range_m + 1.0);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        scan.points_W.push_back(hits[i].hit ? hits[i].point_W : Vec3f(origin + rays[i].direction_W * beyond));
      }
    }
    const ScopedWallTimer timer = timings.Time(wall, "integration");
    const WorldModelUpdate update = world_model.Integrate(scan, drone.p_W, &wall);
    timings.frontier_detection_ms.push_back(update.frontier_duration_s * 1000.0);
    if (!update.ok()) {
      // The state machine ends the episode at the next planning tick (Ending::kMapFailure).
      events.Emit(now, "map_error", {{"stage", update.failed_stage}, {"message", update.status.ToString()}});
    }
  });

  // Cameras: frames to the reasoning pathway.
  executor->AddPeriodic("cameras", 1.0 / config.sim.camera.rate_hz, 0.05, [&](double now) {
    std::array<sim::CameraImage, 3> images;
    {
      const ScopedWallTimer timer = timings.Time(wall, "cameras");
      images = sim::RenderRig(*caster, drone.Pose(), rig, now);
    }
    if (config.maps.depth_cameras.enabled) {
      // The rig's depth goes into the maps like a LiDAR scan (frontiers and ESDF follow at once).
      const ScopedWallTimer timer = timings.Time(wall, "integration");
      for (const sim::CameraImage& img : images) {
        const WorldModelUpdate update =
            world_model.Integrate(perception::DepthScan(sim::ToCameraFrame(img), config.maps.depth_cameras), drone.p_W, &wall);
        if (!update.ok()) {
          events.Emit(now, "map_error", {{"stage", update.failed_stage}, {"message", update.status.ToString()}});
          break;
        }
      }
    }
    const ScopedWallTimer timer = timings.Time(wall, "reasoning");
    const auto show_objects = [&] {
      if (observer) {
        observer->OnObjects(now, reasoning.objects(),
                            reasoning.verified() ? std::optional<std::int64_t>(reasoning.verified()->object_id)
                                                 : std::nullopt);
      }
    };
    if (profile.task2_on_raw_frames) {
      if (observer && now >= next_raw_frame_s) observer->OnCameraImage(now, images[0]);
      if (now >= next_raw_frame_s && reasoning.SubmitRawFrame(images[0], now)) {
        next_raw_frame_s = now + config.mission.rec_task2_period_s;
      }
      show_objects();
      return;
    }
    for (const sim::CameraImage& img : images) {
      const int queries_before = dispatcher.queries_used();
      if (observer) observer->OnCameraImage(now, img);
      reasoning.OnFrame(img, now);
      if (observer && dispatcher.queries_used() > queries_before) {
        observer->OnKeyframe(now, img, "a VLM query was sent at this frame");
      }
    }
    events.ReportNewRejections(now, reasoning.rejected(), "clear_views");
    show_objects();
  });

  auto poll_answers = [&](double now) {
    const ScopedWallTimer timer = timings.Time(wall, "reasoning");
    const bool had = reasoning.verified().has_value();
    const std::int64_t had_id = had ? reasoning.verified()->object_id : 0;
    const Confirmation had_confirmation = reasoning.confirmation();
    for (const reasoning::VlmAnswer& a : reasoning.Poll(now, world_model.occupancy(), &wall)) {
      if (a.task == reasoning::VlmTask::kTask1 && a.ok()) search.OnValuesChanged();
      if (observer && a.task == reasoning::VlmTask::kTask1 && a.ok()) observer->OnValueMap(now, world_model.values());
      events.Emit(now, "vlm_answer",
                  {{"task", reasoning::VlmTaskName(a.task)}, {"status", reasoning::QueryStatusName(a.status)},
                   {"send_time_s", a.send_time_s}, {"receive_time_s", a.receive_time_s}, {"raw", a.raw_text}});
      if (profile.stops_on_found && a.task == reasoning::VlmTask::kTask2 && a.task2() && a.task2()->found) {
        stop_requested = true;
      }
    }
    events.ShowNewQueries(dispatcher.log());
    events.ReportNewRejections(now, reasoning.rejected(), "confirmation");
    if (had_confirmation != Confirmation::kConfirmed && reasoning.confirmation() == Confirmation::kConfirmed) {
      events.Emit(now, "confirmed", {{"object_id", reasoning.verified()->object_id},
                                     {"without_view", reasoning.confirmed_without_view()}});
    }
    if (reasoning.verified() && (!had || reasoning.verified()->object_id != had_id)) {
      events.Emit(now, "verified", {{"object_id", reasoning.verified()->object_id},
                                    {"instance_id", reasoning.verified()->sim_instance_id}});
      if (profile.stops_on_found) stop_requested = true;
    }
  };
  if (!realtime) {
    executor->SetWakeupSource([&] { return dispatcher.NextDeliveryTime(); }, poll_answers);
  }

  // Exploration goal selection: when the search behaviour wants a new route, the planner brings
  // clusters and viewpoints up to date and plans the tour; the behaviour picks the goal from it.
  // Returns false when no viewpoint is left to choose now.
  auto select_exploration_goal = [&](double now, bool* goal_changed) {
    // Clusters and viewpoints are brought up to date only when a tour is wanted (they are
    // read nowhere else), so their cost is paid at the tour rate, not the LiDAR rate.
    // The paper's "Front.+VP." is this update (clusters and viewpoints); the tracker's
    // per-scan frontier detection is reported apart (timing_ms.frontier_detection).
    const planning::ExplorationUpdateResult er =
        planner.Update(world_model.occupancy(), world_model.frontiers(), world_model.values(), &wall);
    if (observer) observer->OnClusters(now, planner.clusters());
    timings.frontier_viewpoint_ms.push_back(er.duration_ms);
    // The planner's clock bounds the SOP. In simulated time it gets none, so the SOP's
    // iteration cap alone ends it and the tour does not depend on the machine's load; the
    // wall clock then only times (the timing clock).
    const planning::ExplorationPlan plan =
        planner.Plan(drone.Pose(), world_model.occupancy(), realtime ? &wall : nullptr, drone.v_W, &wall);
    timings.global_tour_ms.push_back(plan.timings.global_tour_ms);
    if (const std::vector<double>& v = plan.tour_problem.values; !v.empty()) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
      double var = 0.0;
      for (const double x : v) var += (x - mean) * (x - mean);
      plan_spreads.push_back(*hi - *lo);
      plan_stds.push_back(std::sqrt(var / static_cast<double>(v.size())));
      if (*hi - *lo > config.exploration.planner.tour.rho) ++plans_with_precedence;
    }
    if (hooks.on_plan) hooks.on_plan(now, plan);
    timings.local_refinement_ms.push_back(plan.timings.local_refinement_ms);
    const SelectionStatus selection = search.Select(now, plan.route);
    if (selection == SelectionStatus::kNoViewpoint) return false;
    if (selection == SelectionStatus::kNewGoal) {
      *goal_changed = true;
      const PoseYaw& goal = *search.goal();
      events.Emit(now, "tour", {{"goal", {goal.p_W.x(), goal.p_W.y(), goal.p_W.z(), goal.yaw_rad}},
                                {"clusters", plan.clusters_total}, {"route", plan.route.size()},
                                {"strategy", planning::TourStrategyName(plan.strategy)}});
      if (observer) {
        TourInfo tour{now, {drone.Pose()}, {}, plan.tour_cost_s, planning::TourStrategyName(plan.strategy)};
        for (std::size_t i = 0; i < plan.route.size(); ++i) {
          tour.waypoints.push_back(plan.route[i].pose_W);
          tour.cluster_ids.push_back(i < plan.cluster_order.size() ? static_cast<std::int64_t>(plan.cluster_order[i]) : -1);
        }
        observer->OnTour(tour);
      }
    }
    return true;
  };

  // Planning pathway (10 Hz): state machine, goals, replanning.
  executor->AddPeriodic("planning", 1.0 / config.mission.planning_rate_hz, 0.0, [&](double now) {
    if (realtime) poll_answers(now);
    const ScopedWallTimer timer = timings.Time(wall, "planning");
    if (phase == Phase::kInitialise && now < 1e-9) reasoning.Start(now);
    if (signal.first_t_s < 0.0 && world_model.values().update_counter() > 0) {
      const map::ValueRanking first = rank_target();
      signal.first_t_s = now;
      signal.auroc_first = first.auroc;
      signal.target_voxels_first = first.inside;
    }
    PhaseInputs in;
    in.t_s = now;
    in.time_limit_s = config.mission.sim_time_limit_s;
    in.rotated_rad = rotated_rad;
    in.initial_rotation_rad = config.mission.initial_rotation_rad;
    in.collided = collided;
    in.map_failed = !world_model.status().ok();
    in.target_verified = reasoning.verified().has_value() && profile.navigates_to_verified;
    in.stop_requested = stop_requested;
    if (phase == Phase::kNavigate && navigation.goal() && reasoning.verified()) {  // (a rejection clears it until StepPhase)
      // Confirmation on arrival (our addition; mission.confirm_on_arrival = false is the paper):
      // hold beside the object until a close view agrees, or resume the search when it does not.
      ArrivalInputs a;
      a.now_s = now;
      a.drone_p_W = drone.p_W;
      a.stopped = drone.v_W.norm() < config.mission.stop_speed_mps;
      a.trajectory_finished = follower.TrajectoryFinished(now);
      a.goal_W = navigation.goal()->p_W;
      a.goal_is_final = navigation.goal_is_final();
      a.goal_is_view = navigation.goal_is_view();
      a.object_id = reasoning.verified()->object_id;
      a.object_W = verified_position();
      a.confirmation = reasoning.confirmation();
      const ArrivalStep arrived = arrival.Update(a);
      if (arrived.view_given_up) {
        navigation.DropView();
        events.Emit(now, "confirm_view_given_up", {{"object_id", a.object_id}});
      }
      if (arrived.request_confirmation) {
        reasoning.RequestConfirmation(now);
        events.Emit(now, "confirm_request", {{"object_id", reasoning.verified()->object_id}});
      }
      in.at_goal_and_stopped = arrived.arrived;
    }
    in.budget_exhausted = dispatcher.queries_remaining() <= 0 && dispatcher.pending() == 0 && !reasoning.verified();
    in.nothing_to_explore = search.NothingToExplore();
    const PhaseStep step = StepPhase(phase, in);
    if (step.phase != phase) {
      events.Transition(now, PhaseName(phase), PhaseName(step.phase), TransitionReason(phase, step));
      if (step.phase == Phase::kNavigate) pending_replan = true;
      if (phase == Phase::kNavigate && step.phase == Phase::kSearch) {
        // The verified object was rejected: explore again from here.
        navigation.Reset();
        search.Resume();
        naive_search.Resume();
        arrival.ResetArrival();
        follower.ResetReplanMonitor();
      }
      if (phase == Phase::kInitialise) follower.HoldAt(drone.Pose());
      phase = step.phase;
    }
    if (step.ending) {
      ending = step.ending;
      follower.Stop(drone.Pose());
      return;
    }
    if (phase == Phase::kInitialise || hovering_for_vlm) return;

    bool goal_changed = pending_replan;
    pending_replan = false;
    bool goal_directed = false;
    PoseYaw target_pose;
    if (phase == Phase::kNavigate) {
      const bool gave_up = follower.gave_up();
      if (gave_up) follower.ResetReplanMonitor();
      goal_directed = true;
      const NavigationStep nav = navigation.Update(verified_position(), drone.p_W, drone.yaw_rad,
                                                   arrival.Viewing(reasoning.confirmation()), gave_up, occupancy_view, wall);
      if (nav.goal_changed) goal_changed = true;
      target_pose = nav.goal_W;
    } else if (profile.search == SearchMode::kNaiveAsync) {
      // The VLM's answer is the motion: along the best keyframe's view, from where it was taken.
      if (naive_search.Update(reasoning.TakeNewValues())) goal_changed = true;
      if (!naive_search.goal()) return;
      target_pose = *naive_search.goal();
    } else {
      const bool gave_up = follower.gave_up();
      if (search.SelectionDue(now, drone.p_W, gave_up)) {
        if (gave_up) follower.ResetReplanMonitor();
        if (!select_exploration_goal(now, &goal_changed)) return;
      }
      if (!search.goal()) return;
      target_pose = *search.goal();
    }

    if (follower.ShouldReplan(now, drone.p_W, target_pose.p_W, goal_changed, phase == Phase::kNavigate, &distance_field)) {
      const PlanOutcome outcome = plan_to(now, target_pose, goal_directed);
      if (!outcome.ok && phase == Phase::kSearch && follower.gave_up()) {
        // The goal is unreachable: another one next tick (a viewpoint is not chosen again).
        const bool had_goal = profile.search == SearchMode::kNaiveAsync ? naive_search.goal().has_value()
                                                                        : search.goal().has_value();
        if (had_goal) {
          if (profile.search == SearchMode::kNaiveAsync) naive_search.OnGoalUnreachable();
          else search.OnGoalUnreachable();
          follower.ResetReplanMonitor();
        }
      }
    }
  });

  const double wall_start = wall.NowSeconds();
  double last_progress = 0.0;
  executor->Run(
      [&] {
        if (hooks.progress && executor->clock().NowSeconds() - last_progress >= 1.0) {
          last_progress = executor->clock().NowSeconds();
          hooks.progress(last_progress, config.mission.sim_time_limit_s);
        }
        return ending.has_value();
      },
      config.mission.sim_time_limit_s + 1.0);
  result.wall_time_s = wall.NowSeconds() - wall_start;
  result.sim_time_s = drone.t_s;
  if (!ending) ending = Ending::kTimeLimit;

  // --- metrics: sim::ComputeMetrics, the definition the benchmark uses too -----------------------
  result.flight_time_s = result.sim_time_s;
  result.vlm_queries = dispatcher.queries_used();
  if (reasoning.verified() && reasoning.verified()->sim_instance_id != 0) {
    result.verified_object_id = reasoning.verified()->sim_instance_id;
  }
  sim::MetricsInput metrics_in;
  metrics_in.trajectory_W = std::move(flown_W);
  switch (*ending) {
    case Ending::kCollision: metrics_in.termination = sim::Termination::kCollision; break;
    case Ending::kTimeLimit: metrics_in.termination = sim::Termination::kTimeLimit; break;
    case Ending::kBudgetExhausted:
    case Ending::kNothingToExplore:
    case Ending::kMapFailure: metrics_in.termination = sim::Termination::kQueryBudget; break;  // max_steps
    case Ending::kArrived: metrics_in.termination = sim::Termination::kStopped; break;
  }
  metrics_in.flight_time_s = result.flight_time_s;
  metrics_in.shortest_path_m = result.shortest_path_m;
  sim::MetricsOptions metrics_options;
  metrics_options.success_radius_m = radius;
  Result<sim::EpisodeMetrics> metrics = sim::ComputeMetrics(metrics_in, *target, metrics_options);
  if (!metrics.ok()) return metrics.status().WithContext("episode metrics");
  result.success = metrics->success;
  result.oracle_success = metrics->oracle_success;
  result.spl = metrics->spl;
  result.dtg_m = metrics->dtg_m;
  result.path_length_m = metrics->path_length_m;
  result.failure = metrics->failure;
  result.sim_speed = result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0;
  result.timing_ms = timings.MediansMs(reasoning.value_map_ms());
  result.wall_breakdown_s = timings.component_s;
  const map::ValueRanking end_rank = rank_target();
  signal.auroc_end = end_rank.auroc;
  signal.target_voxels_end = end_rank.inside;
  signal.plans = static_cast<int>(plan_spreads.size());
  signal.precedence_share =
      plan_spreads.empty() ? 0.0 : plans_with_precedence / static_cast<double>(plan_spreads.size());
  signal.value_spread_median = Median(plan_spreads);
  signal.value_std_median = Median(plan_stds);
  std::ostringstream msg;
  msg << "ended by " << EndingName(*ending) << " at t = " << result.sim_time_s << " s in phase " << PhaseName(phase)
      << "; " << FailureReasonName(result.failure) << "; target at (" << target->Center().transpose() << ")";
  if (reasoning.verified()) msg << ", verified object at (" << reasoning.verified()->p_W.transpose() << ")";
  msg << ", stopped at (" << drone.p_W.transpose() << ")";
  if (!collision_detail.empty()) msg << "; " << collision_detail;
  if (!world_model.status().ok()) msg << "; " << world_model.status().ToString();
  result.message = msg.str();
  // Queries still in flight are counted in vlm_queries: the replay logs them too, as unanswered.
  if (dispatcher.CloseUnanswered(result.sim_time_s) > 0) events.ShowNewQueries(dispatcher.log());
  result.vlm_errors = dispatcher.error_counts();
  events.Emit(result.sim_time_s, "end", {{"ending", EndingName(*ending)}, {"failure", FailureReasonName(result.failure)}});
  if (observer) observer->OnEnd(result);
  return result;
}

}  // namespace airhunt::mission
