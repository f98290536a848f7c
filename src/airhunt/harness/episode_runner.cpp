#include "airhunt/harness/episode_runner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

#include "airhunt/core/data_path.hpp"
#include "airhunt/harness/episode_observer.hpp"
#include "airhunt/harness/ground_truth_detector.hpp"
#include "airhunt/harness/oracle_value_vlm.hpp"
#include "airhunt/harness/simulated_lidar.hpp"
#include "airhunt/mission/executor.hpp"
#include "airhunt/mission/exploration.hpp"
#include "airhunt/mission/mission.hpp"
#include "airhunt/mission/mission_observer.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/collision.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/ground_truth_path.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::harness {

namespace {

nlohmann::json Xyz(const Vec3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

nlohmann::json ToJson(const ValueSignal& v) {
  const auto opt = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  return {{"auroc_first", opt(v.auroc_first)},
          {"auroc_end", opt(v.auroc_end)},
          {"first_t_s", v.first_t_s},
          {"bearing_auroc_init", opt(v.bearing_auroc_init)},
          {"bearing_auroc_end", opt(v.bearing_auroc_end)},
          {"target_voxels_first", v.target_voxels_first},
          {"target_voxels_end", v.target_voxels_end},
          {"target_radius_m", ValueSignal::kTargetRadiusM},
          {"plans", v.plans},
          {"precedence_share", v.precedence_share},
          {"value_spread_median", v.value_spread_median},
          {"value_std_median", v.value_std_median},
          {"oracle_value_answers", v.oracle_value_answers}};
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
  if (r.vlm_fallback.happened()) {
    j["vlm_fallback"] = {{"task0_t_s", r.vlm_fallback.task0_t_s ? nlohmann::json(*r.vlm_fallback.task0_t_s) : nlohmann::json()},
                         {"categories", r.vlm_fallback.categories},
                         {"flew_while_failing_s", r.vlm_fallback.flew_while_failing_s}};
  }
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

Result<PreparedEpisode> PrepareEpisode(const EpisodeSpec& spec, const EpisodeConfig& config,
                                       const world::Scene* cached_scene, const world::RayCaster* cached_caster) {
  // --- world --------------------------------------------------------------------------------
  PreparedEpisode ep;
  ep.scene = cached_scene;
  ep.caster = cached_caster;
  if (ep.scene == nullptr) {
    Result<world::Scene> generated = world::GenerateScene(config.world);
    if (!generated.ok()) return generated.status();
    ep.own_scene = std::make_unique<world::Scene>(std::move(*generated));
    ep.scene = ep.own_scene.get();
    Result<std::unique_ptr<world::RayCaster>> made = world::RayCaster::Create(*ep.scene);
    if (!made.ok()) return made.status();
    ep.own_caster = std::move(*made);
    ep.caster = ep.own_caster.get();
  }
  const world::Scene* scene = ep.scene;
  const world::RayCaster* caster = ep.caster;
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

  ep.target = target;
  ep.instruction = instruction;
  ep.start_W = start;
  EpisodeResult& result = ep.result;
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
    const sim::GroundTruthPathOptions gt = GroundTruthOptionsOf(config);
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
  return ep;
}

Status ScoreEpisode(const world::SceneObject& target, std::vector<Vec3d> flown_W, mission::Ending ending,
                    double success_radius_m, EpisodeResult* result_out) {
  EpisodeResult& result = *result_out;
  const double radius = success_radius_m;
  sim::MetricsInput metrics_in;
  metrics_in.trajectory_W = std::move(flown_W);
  switch (ending) {
    case mission::Ending::kCollision: metrics_in.termination = sim::Termination::kCollision; break;
    case mission::Ending::kTimeLimit: metrics_in.termination = sim::Termination::kTimeLimit; break;
    case mission::Ending::kBudgetExhausted:
    case mission::Ending::kNothingToExplore:
    case mission::Ending::kMapFailure: metrics_in.termination = sim::Termination::kQueryBudget; break;  // max_steps
    case mission::Ending::kArrived: metrics_in.termination = sim::Termination::kStopped; break;
  }
  metrics_in.flight_time_s = result.flight_time_s;
  metrics_in.shortest_path_m = result.shortest_path_m;
  sim::MetricsOptions metrics_options;
  metrics_options.success_radius_m = radius;
  Result<sim::EpisodeMetrics> metrics = sim::ComputeMetrics(metrics_in, target, metrics_options);
  if (!metrics.ok()) return metrics.status().WithContext("episode metrics");
  result.success = metrics->success;
  result.oracle_success = metrics->oracle_success;
  result.spl = metrics->spl;
  result.dtg_m = metrics->dtg_m;
  result.path_length_m = metrics->path_length_m;
  result.failure = metrics->failure;
  return Status::Ok();
}

Result<EpisodeResult> RunEpisode(const EpisodeSpec& spec, const EpisodeConfig& config_in, const RunHooks& hooks) {
  EpisodeConfig config = config_in;
  const auto& families = world::FamilyNames();
  if (std::find(families.begin(), families.end(), spec.family) == families.end()) {
    std::string valid;
    for (const std::string& f : families) valid += (valid.empty() ? "" : ", ") + f;
    return InvalidArgument("unknown world family '" + spec.family + "' (valid: " + valid + ")");
  }
  config.world.family = spec.family;
  config.world.seed = spec.world_seed;
  if (const std::string why = config.Validate(); !why.empty()) return InvalidArgument("config: " + why);
  if ((hooks.cached_scene == nullptr) != (hooks.cached_caster == nullptr)) {
    return InvalidArgument("RunHooks: cached_scene and cached_caster go together");
  }
  const bool realtime = config.mission.executor == mission::ExecutorKind::kRealTime;
  if (config.vlm.backend == "openai" && !hooks.make_backend) {
    return InvalidArgument("vlm.backend = 'openai': the caller must supply the back end (RunHooks::make_backend)");
  }

  SteadyClock own_wall;
  const Clock& wall = hooks.wall_clock != nullptr ? *hooks.wall_clock : own_wall;

  Result<PreparedEpisode> prepared = PrepareEpisode(spec, config, hooks.cached_scene, hooks.cached_caster);
  if (!prepared.ok()) return prepared.status();
  const world::Scene* const scene = prepared->scene;
  const world::RayCaster* const caster = prepared->caster;
  const world::SceneObject* const target = prepared->target;
  const std::string& instruction = prepared->instruction;
  const PoseYaw start = prepared->start_W;
  const RngStreams streams(spec.run_seed);
  EpisodeResult result = prepared->result;
  const double radius = config.mission.success_radius_m;
  // The mission sees detection ids only; the ground truth of the one an event names (the
  // verified object's) is added here, on the harness side.
  GroundTruthDetector* truth = nullptr;
  mission::EventSink::EventFn on_event;
  if (hooks.on_event) {
    on_event = [&truth, &hooks](const EpisodeEvent& e) {
      if (e.kind != "verified" || truth == nullptr || !e.payload.contains("detection_id")) {
        hooks.on_event(e);
        return;
      }
      EpisodeEvent annotated = e;
      annotated.payload["instance_id"] = truth->InstanceOf(annotated.payload["detection_id"].get<std::uint64_t>());
      annotated.payload.erase("detection_id");
      hooks.on_event(annotated);
    };
  }
  mission::EventSink events(std::move(on_event), hooks.observer);
  EpisodeObserver* const observer = hooks.observer;

  std::unique_ptr<mission::Executor> executor;
  if (realtime) executor = std::make_unique<mission::RealTimeExecutor>();
  else executor = std::make_unique<mission::SimExecutor>();

  // --- the simulated VLM and detector -----------------------------------------------------------
  std::unique_ptr<reasoning::VlmBackend> backend;
  if (hooks.make_backend) backend = hooks.make_backend();
  else {
    const std::string affinity_file =
        config.affinity_file.empty() ? DataFilePath("affinity/affinity.yaml") : config.affinity_file;
    Result<sim::AffinityTable> affinity = sim::LoadAffinityTableFile(affinity_file);
    if (!affinity.ok()) return affinity.status();
    backend = std::make_unique<sim::SimulatedVlm>(config.simulated_vlm, streams.Stream("vlm").Next(),
                                                  sim::BuildAppearanceTable(*scene), std::move(*affinity));
  }
  // diagnostics.oracle_value: Task 1 from ground truth (a diagnostic; the cameras task records poses).
  OracleValueVlm* oracle_vlm = nullptr;
  if (config.diagnostics.oracle_value) {
    auto wrapped = std::make_unique<OracleValueVlm>(std::move(backend), config.diagnostics, target->Center());
    oracle_vlm = wrapped.get();
    backend = std::move(wrapped);
  }
  if (observer) backend = std::make_unique<mission::ObservedVlmBackend>(std::move(backend), observer);
  sim::SimulatedDetector detector(*scene, config.detector, streams.Stream("detector").Next());
  GroundTruthDetector truth_detector(&detector, observer);
  truth = &truth_detector;

  // --- the mission core ---------------------------------------------------------------------------
  // Value signal (ground truth after the fact, see ValueSignal): per plan, the clusters' values.
  std::vector<double> plan_spreads, plan_stds;
  int plans_with_precedence = 0;
  auto on_plan = [&](double t_s, const planning::ExplorationPlan& plan) {
    if (const std::vector<double>& v = plan.tour_problem.values; !v.empty()) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
      double var = 0.0;
      for (const double x : v) var += (x - mean) * (x - mean);
      plan_spreads.push_back(*hi - *lo);
      plan_stds.push_back(std::sqrt(var / static_cast<double>(v.size())));
      if (*hi - *lo > config.exploration.planner.tour.rho) ++plans_with_precedence;
    }
    if (hooks.on_plan) hooks.on_plan(t_s, plan);
  };
  const Aabb scene_volume = scene->flight_volume.AsAabb();
  mission::MissionSetup setup;
  setup.instruction = instruction;
  setup.method = spec.method;
  setup.start_W = start;
  setup.flight_volume_W = scene_volume;
  SetVehicle(config, &setup);
  Result<std::unique_ptr<mission::Mission>> made_mission = mission::Mission::Create(
      config, setup, std::move(backend), &truth_detector, executor->clock(), wall, &events, on_plan);
  if (!made_mission.ok()) return made_mission.status();
  mission::Mission& m = **made_mission;
  if (observer) {
    observer->OnStart({spec.family, spec.world_seed, config.world.size_m, instruction, MethodName(spec.method),
                       spec.run_seed, target->instance_id, target->Describe(), target->Bounds(), start,
                       m.value_resolution_m(), world::HashToHex(HashOptions(config)), scene});
  }

  const auto rig = sim::ThreeCameraRig(config.sim.camera);
  const sim::DroneOptions& drone_options = config.sim.drone;

  // --- the simulated drone ------------------------------------------------------------------------
  mission::EpisodeTimings timings;  // the simulator's components (the mission times its own)
  sim::DroneState drone;
  drone.p_W = start.p_W;
  drone.yaw_rad = start.yaw_rad;
  bool collided = false;
  std::string collision_detail;  // what was hit and what the map knew there (for the message)
  std::uint64_t lidar_index = 0;
  Rng lidar_noise = streams.Stream("lidar_noise");  // sim.lidar.range_noise_m (unused at 0)
  double next_sample_s = 0.0;
  ValueSignal& signal = result.value_signal;
  const auto rank_target = [&] {
    return map::RankRegion(m.values(), target->Bounds(), ValueSignal::kTargetRadiusM);
  };
  const auto rank_bearing = [&] {
    const Vec3d to_target = target->Center() - start.p_W;
    const double target_bearing = std::atan2(to_target.y(), to_target.x());
    const double half_angle = ValueSignal::kBearingHalfAngleDeg * std::numbers::pi / 180.0;
    return map::RankWhere(m.values(), [&](const Vec3d& c) {
      const double d = std::remainder(std::atan2(c.y() - start.p_W.y(), c.x() - start.p_W.x()) - target_bearing,
                                      2.0 * std::numbers::pi);
      return std::abs(d) <= half_angle;
    }).auroc;
  };
  bool bearing_init_taken = false;
  std::vector<Vec3d> flown_W{start.p_W};  // every physics step, for sim::ComputeMetrics

  // Physics (100 Hz): the mission's setpoint, integrate, report the state, check collision.
  const double dt = 1.0 / drone_options.rate_hz;
  executor->AddPeriodic("physics", dt, dt, [&](double now) {
    const mission::ScopedWallTimer timer = timings.Time(wall, "physics");
    const mission::FlightSetpoint setpoint = m.Setpoint(now, dt);
    const sim::DroneReference ref{setpoint.p_W, setpoint.v_W, setpoint.a_W, setpoint.yaw_rad};
    const Vec3d p_before = drone.p_W;
    drone = sim::StepDrone(drone, ref, drone_options);
    drone.t_s = now;
    if ((drone.p_W - p_before).squaredNorm() > 0.0) flown_W.push_back(drone.p_W);
    m.OnVehicleState({drone.t_s, drone.p_W, drone.v_W, drone.a_W, drone.yaw_rad});
    if (const sim::CollisionResult hit = sim::CheckSphere(*caster, drone.p_W, drone_options.radius_m, 0.0);
        hit.collided && !collided) {
      collided = true;
      m.ReportCollision();
      static constexpr const char* kStateNames[] = {"unknown", "free", "occupied"};
      const map::VoxelState known = m.occupancy().State(hit.contact_W);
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
      const mission::ScopedWallTimer timer = timings.Time(wall, "lidar");
      scan = SimulateLidarScan(*caster, config.sim.lidar, drone.p_W, drone.yaw_rad, lidar_index++, &lidar_noise);
    }
    m.OnScan(now, scan);
  });

  // Cameras: the rig's frames to the mission.
  executor->AddPeriodic("cameras", 1.0 / config.sim.camera.rate_hz, 0.05, [&](double now) {
    std::vector<perception::CameraFrame> frames;
    {
      const mission::ScopedWallTimer timer = timings.Time(wall, "cameras");
      for (const sim::CameraImage& image : sim::RenderRig(*caster, drone.Pose(), rig, now)) {
        frames.push_back(sim::ToCameraFrame(image));
        if (oracle_vlm != nullptr) oracle_vlm->RecordFrame(now, frames.back().rgb, frames.back().X_WC);
      }
    }
    m.OnCameraFrames(now, frames);
  });

  if (!realtime) {
    executor->SetWakeupSource([&] { return m.NextAnswerTime(); }, [&](double now) { m.PollAnswers(now); });
  }

  // Planning pathway (10 Hz): the mission's tick; the value signal once the first answer is in.
  executor->AddPeriodic("planning", 1.0 / config.mission.planning_rate_hz, 0.0, [&](double now) {
    (void)m.Tick(now);  // the physics task flies the mission's setpoints
    // The tick changes the value map only by polling answers in the real-time mode, first thing:
    // the map is read as the tick saw it.
    if (signal.first_t_s < 0.0 && m.values().update_counter() > 0) {
      const map::ValueRanking first = rank_target();
      signal.first_t_s = now;
      signal.auroc_first = first.auroc;
      signal.target_voxels_first = first.inside;
    }
    if (!bearing_init_taken && now >= ValueSignal::kInitTimeS) {
      bearing_init_taken = true;
      signal.bearing_auroc_init = rank_bearing();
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
        return m.ending().has_value();
      },
      config.mission.sim_time_limit_s + 1.0);
  result.wall_time_s = wall.NowSeconds() - wall_start;
  result.sim_time_s = drone.t_s;
  const mission::Ending ending = m.ending().value_or(mission::Ending::kTimeLimit);

  // --- metrics: sim::ComputeMetrics, the definition the benchmark uses too -----------------------
  result.flight_time_s = result.sim_time_s;
  result.vlm_queries = m.dispatcher().queries_used();
  if (m.verified()) {
    if (const std::uint32_t instance = truth_detector.InstanceOf(m.verified()->detection_id); instance != 0) {
      result.verified_object_id = instance;
    }
  }
  if (Status scored = ScoreEpisode(*target, std::move(flown_W), ending, radius, &result); !scored.ok()) return scored;
  result.sim_speed = result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0;
  result.timing_ms = m.timings().MediansMs(m.value_map_ms());
  result.wall_breakdown_s = m.timings().component_s;
  for (const auto& [component, seconds] : timings.component_s) result.wall_breakdown_s[component] += seconds;
  const map::ValueRanking end_rank = rank_target();
  signal.auroc_end = end_rank.auroc;
  signal.target_voxels_end = end_rank.inside;
  signal.bearing_auroc_end = rank_bearing();
  signal.plans = static_cast<int>(plan_spreads.size());
  signal.precedence_share =
      plan_spreads.empty() ? 0.0 : plans_with_precedence / static_cast<double>(plan_spreads.size());
  signal.value_spread_median = mission::Median(plan_spreads);
  signal.value_std_median = mission::Median(plan_stds);
  if (oracle_vlm != nullptr) signal.oracle_value_answers = oracle_vlm->answered();
  std::ostringstream msg;
  msg << "ended by " << EndingName(ending) << " at t = " << result.sim_time_s << " s in phase "
      << mission::PhaseName(m.phase()) << "; " << FailureReasonName(result.failure) << "; target at ("
      << target->Center().transpose() << ")";
  if (m.verified()) msg << ", verified object at (" << m.verified()->p_W.transpose() << ")";
  msg << ", stopped at (" << drone.p_W.transpose() << ")";
  if (!collision_detail.empty()) msg << "; " << collision_detail;
  if (!m.map_status().ok()) msg << "; " << m.map_status().ToString();
  result.message = msg.str();
  m.Finish(result.sim_time_s);
  result.vlm_errors = m.dispatcher().error_counts();
  result.vlm_fallback.task0_t_s = m.task0_fallback_s();
  if (result.vlm_fallback.task0_t_s) result.vlm_fallback.categories = m.categories();
  result.vlm_fallback.flew_while_failing_s = m.flew_while_vlm_failing_s();
  events.Emit(result.sim_time_s, "end", {{"ending", EndingName(ending)}, {"failure", FailureReasonName(result.failure)}});
  if (observer) observer->OnEnd(result);
  return result;
}

}  // namespace airhunt::harness
