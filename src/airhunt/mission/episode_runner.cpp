#include "airhunt/mission/episode_runner.hpp"

#include <algorithm>
#include <numeric>
#include <cmath>
#include <memory>
#include <sstream>

#include "airhunt/core/data_path.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/mission/episode_observer.hpp"
#include "airhunt/mission/executor.hpp"
#include "airhunt/mission/exploration.hpp"
#include "airhunt/mission/reasoning_pathway.hpp"
#include "airhunt/mission/state_machine.hpp"
#include "airhunt/planning/map_adapters.hpp"
#include "airhunt/planning/path_search.hpp"
#include "airhunt/planning/replan_monitor.hpp"
#include "airhunt/planning/trajectory_planner.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/collision.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/ground_truth_path.hpp"
#include "airhunt/sim/instruction.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/planning/exploration_planner.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::mission {

namespace {

struct MethodEntry {
  Method method;
  const char* name;
};
constexpr MethodEntry kMethods[] = {
    {Method::kAirHunt, "airhunt"},          {Method::kRecTask1, "rec-task1"},
    {Method::kRecTask2, "rec-task2"},       {Method::kValueGreedy, "value-greedy"},
    {Method::kScalarization, "scalarization"}, {Method::kTwoStage, "two-stage"},
    {Method::kGeometric, "geometric"},      {Method::kSequential, "sequential"},
    {Method::kNaiveAsync, "naive-async"},
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}


// Accumulates wall time into a named bucket.
class WallTimer {
 public:
  WallTimer(const Clock& clock, double* bucket) : clock_(clock), bucket_(bucket), start_(clock.NowSeconds()) {}
  ~WallTimer() { *bucket_ += clock_.NowSeconds() - start_; }
  WallTimer(const WallTimer&) = delete;
  WallTimer& operator=(const WallTimer&) = delete;

 private:
  const Clock& clock_;
  double* bucket_;
  double start_;
};

}  // namespace

const char* MethodName(Method method) {
  for (const MethodEntry& e : kMethods) {
    if (e.method == method) return e.name;
  }
  return "unknown";
}

Result<Method> ParseMethod(std::string_view name) {
  std::string valid;
  for (const MethodEntry& e : kMethods) {
    if (name == e.name) return e.method;
    valid += valid.empty() ? "" : ", ";
    valid += e.name;
  }
  return InvalidArgument("unknown method '" + std::string(name) + "' (valid: " + valid + ")");
}

const std::vector<Method>& AllMethods() {
  static const std::vector<Method> all = [] {
    std::vector<Method> v;
    for (const MethodEntry& e : kMethods) v.push_back(e.method);
    return v;
  }();
  return all;
}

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
  planning::TourStrategy& strategy = config.exploration.planner.strategy;
  switch (spec.method) {
    case Method::kValueGreedy: strategy = planning::TourStrategy::kValueGreedy; break;
    case Method::kScalarization: strategy = planning::TourStrategy::kScalarization; break;
    case Method::kTwoStage: strategy = planning::TourStrategy::kTwoStage; break;
    case Method::kGeometric: strategy = planning::TourStrategy::kGeometric; break;
    default: strategy = planning::TourStrategy::kSgcp; break;
  }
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

  auto emit = [&](double t, const char* kind, nlohmann::json payload) {
    if (hooks.on_event) hooks.on_event(EpisodeEvent{t, kind, std::move(payload)});
  };

  // --- the maps and the pathways ------------------------------------------------------------
  map::OccupancyMap occupancy(config.maps.occupancy);
  map::FrontierOptions frontier_options;
  // Exploration (frontiers and viewpoints) stays inside the scene's flight volume and the
  // configured viewpoint box (exploration.planner.viewpoints.flight_volume_*: e.g. a height band).
  const Aabb scene_volume = scene->flight_volume.AsAabb();
  const Aabb volume = ExplorationVolume(scene_volume, config.exploration.planner.viewpoints);
  if (volume.IsEmpty()) {
    return InvalidArgument(fmt::format(
        "exploration.planner.viewpoints.flight_volume_min_m/max_m: no overlap with the scene's flight volume "
        "[{} {} {}] .. [{} {} {}]", scene_volume.min.x(), scene_volume.min.y(), scene_volume.min.z(),
        scene_volume.max.x(), scene_volume.max.y(), scene_volume.max.z()));
  }
  frontier_options.flight_volume_min_m = {volume.min.x(), volume.min.y(), volume.min.z()};
  frontier_options.flight_volume_max_m = {volume.max.x(), volume.max.y(), volume.max.z()};
  map::FrontierTracker frontiers(frontier_options);
  map::LocalEsdf esdf(config.maps.esdf);
  map::ValueMap values(config.maps.value, occupancy.resolution_m());
  planning::ExplorationOptions planner_options = config.exploration.planner;
  planner_options.viewpoints.flight_volume_min_m = frontier_options.flight_volume_min_m;
  planner_options.viewpoints.flight_volume_max_m = frontier_options.flight_volume_max_m;
  planner_options.viewpoints.drone_radius_m = config.sim.drone.radius_m;
  planner_options.costs.drone_radius_m = config.sim.drone.radius_m;
  if (const std::string why = planner_options.Validate(); !why.empty()) {
    return InvalidArgument("exploration.planner (with the scene's flight volume): " + why);
  }
  planning::ExplorationPlanner planner(planner_options);
  if (hooks.observer) {
    hooks.observer->OnStart({spec.family, spec.world_seed, config.world.size_m, instruction, MethodName(spec.method),
                             spec.run_seed, target->instance_id, target->Describe(), target->Bounds(), start,
                             values.storage_geometry().resolution_m(), world::HashToHex(HashOptions(config)), scene});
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
  if (hooks.observer) backend = std::make_unique<ObservedVlmBackend>(std::move(backend), hooks.observer);
  sim::SimulatedDetector detector(*scene, config.perception.detector, streams.Stream("detector").Next());
  ObservedDetector observed_detector(&detector, hooks.observer);
  // The dispatcher stamps blocking answers with this clock: the executor's (steady in real time).
  reasoning::VlmDispatcher dispatcher(std::move(backend), executor->clock(), config.vlm.dispatcher);
  const KeyframePolicy policy = spec.method == Method::kRecTask1 ? KeyframePolicy::kMostRecent : KeyframePolicy::kCoverage;
  // Rejecting a verified object the close views do not show is part of the confirmation on
  // arrival (ours); the paper's pipeline (confirm_on_arrival = false) keeps every verification.
  ReasoningOptions reasoning_options = config.perception;
  if (!config.mission.confirm_on_arrival || spec.method == Method::kRecTask2) reasoning_options.clear_views_to_reject = 0;
  ReasoningPathway reasoning(reasoning_options, policy, instruction, &dispatcher, &values, &observed_detector);
  reasoning.SetQueryHorizon(config.mission.sim_time_limit_s);

  const auto rig = sim::ThreeCameraRig(config.sim.camera);
  const sim::DroneOptions& drone_options = config.sim.drone;
  const planning::OccupancyMapView occupancy_view(occupancy, drone_options.radius_m, volume);
  const planning::EsdfDistanceField distance_field(esdf);

  // --- mission state ---------------------------------------------------------------------------
  sim::DroneState drone;
  drone.p_W = start.p_W;
  drone.yaw_rad = start.yaw_rad;
  Phase phase = Phase::kInitialise;
  std::optional<Ending> ending;
  double rotated_rad = 0.0;
  bool collided = false;
  std::string collision_detail;  // what was hit and what the map knew there (for the message)
  std::size_t reported_rejections = 0;  // reasoning.rejected() entries already emitted as events
  // Every rejection since the last call becomes a "rejected" event; `by` names the path that
  // made them (a confirmation answer, or clear views without a detection).
  auto report_rejections = [&](double now, const char* by) {
    for (; reported_rejections < reasoning.rejected().size(); ++reported_rejections) {
      emit(now, "rejected", {{"object_id", reasoning.rejected()[reported_rejections]}, {"by", by}});
    }
  };
  bool stop_requested = false;
  planning::PlannedTrajectory trajectory;
  bool have_trajectory = false;
  double trajectory_start_s = 0.0;
  PoseYaw hold = start;
  std::optional<PoseYaw> goal;
  std::optional<PoseYaw> nav_goal;
  bool nav_goal_final = false;  // nav_goal lies within the success radius (not a waypoint toward it)
  bool nav_goal_view = false;   // nav_goal is a viewpoint for the confirmation (may be outside the radius)
  std::vector<Vec3d> nav_banned;  // navigation goals the trajectory planner gave up on
  double last_goal_selection_s = -1e9;
  std::vector<double> refinement_ms;
  std::vector<Vec3d> banned;  // viewpoints reached or found unreachable: not chosen again
  int failed_selections = 0;
  bool pending_replan = false;
  bool value_changed = false;
  planning::ReplanMonitorState monitor;
  std::uint64_t lidar_index = 0;
  double next_sample_s = 0.0;
  double next_raw_frame_s = 0.0;
  bool hovering_for_vlm = false;
  const bool confirm = config.mission.confirm_on_arrival && spec.method != Method::kRecTask2;
  std::optional<double> arrived_since_s;  // stopped within reach of the verified object since
  // Navigating to a view of the verified object for its confirmation (not yet to the final goal).
  const auto needs_confirmation = [&] { return confirm && reasoning.confirmation() != Confirmation::kConfirmed; };
  // Seeking a viewpoint is bounded: after confirm_view_max_time_s without a confirmation the
  // drone goes to the final goal and the confirmation is made from where it stops.
  std::optional<double> view_start_s;
  std::int64_t view_object_id = 0;
  bool view_given_up = false;
  const auto viewing = [&] { return needs_confirmation() && !view_given_up; };
  std::vector<double> frontier_ms, tour_ms, trajectory_ms;
  // Value signal (ground truth after the fact, see ValueSignal): per plan, the clusters' values.
  std::vector<double> plan_spreads, plan_stds;
  int plans_with_precedence = 0;
  ValueSignal& signal = result.value_signal;
  const auto rank_target = [&] { return map::RankRegion(values, target->Bounds(), ValueSignal::kTargetRadiusM); };
  std::vector<double> frontier_scan_ms;  // the tracker's per-scan frontier detection
  std::vector<Vec3d> flown_W{start.p_W};  // every physics step, for sim::ComputeMetrics
  std::map<std::string, double>& wall_s = result.wall_breakdown_s;
  for (const char* k : {"physics", "lidar", "integration", "cameras", "reasoning", "planning"}) wall_s[k] = 0.0;

  auto trajectory_time = [&](double now) { return now - trajectory_start_s; };
  // The verified object's current estimate: the object map keeps fusing detections after the
  // verification (closer views, better depth), so the snapshot taken at verification time can be
  // metres off; navigation follows the live estimate.
  auto verified_position = [&]() -> Vec3d {
    const VerifiedTarget& v = *reasoning.verified();
    if (const perception::MapObject* o = reasoning.objects().Find(v.object_id)) return o->p_W;
    return v.p_W;
  };

  // Plans a trajectory from the current state to `pose`.
  auto plan_to = [&](double now, const PoseYaw& pose, bool goal_directed) {
    planning::TrajectoryRequest req;
    req.start = {drone.p_W, drone.v_W, drone.a_W};
    if (have_trajectory && !trajectory.position.empty()) {
      const planning::KinematicState s = trajectory.position.StateAt(trajectory_time(now));
      if ((s.p_W - drone.p_W).norm() < 0.5) {
        req.start = s;
        req.previous = &trajectory.position;
        req.previous_time_s = trajectory_time(now);
      }
    }
    // The tracking controller may momentarily exceed the planner's limits (a = 1.6 against
    // a_max = 1.5 was measured); a start state beyond them makes every plan infeasible however
    // slowly it flies, so it is clipped to just inside them (the controller absorbs the step).
    const auto clip = [](Vec3d* x, double limit) {
      if (x->norm() > limit) *x *= limit / x->norm();
    };
    clip(&req.start.v_W, 0.98 * config.trajectory.optimizer.max_velocity_m_s);
    clip(&req.start.a_W, 0.9 * config.trajectory.optimizer.max_acceleration_m_s2);
    req.start_yaw_rad = drone.yaw_rad;
    req.goal_W = pose.p_W;
    req.goal_yaw_rad = pose.yaw_rad;
    req.goal_directed = goal_directed;
    const double t0 = wall.NowSeconds();
    planning::PlannedTrajectory planned =
        planning::PlanTrajectory(req, occupancy_view, distance_field, config.trajectory, wall);
    trajectory_ms.push_back((wall.NowSeconds() - t0) * 1000.0);
    if (planned.ok()) {
      trajectory = std::move(planned);
      have_trajectory = true;
      trajectory_start_s = now;
      planning::HandlePlanSuccess(now, &monitor);
      return true;
    }
    emit(now, "plan_failed", {{"goal", {pose.p_W.x(), pose.p_W.y(), pose.p_W.z()}}, {"message", planned.message}});
    const planning::FailureResponse f =
        planning::HandlePlanFailure(config.replan, now, {drone.p_W, drone.v_W, drone.a_W}, planned.message, &monitor);
    trajectory = planning::PlannedTrajectory{};
    trajectory.status = planning::PlanStatus::kOk;
    trajectory.position = f.braking_trajectory;
    have_trajectory = !trajectory.position.empty();
    trajectory_start_s = now;
    hold = drone.Pose();
    return false;
  };

  // Navigation goal near the verified object `obj`: a free viewpoint within the success radius
  // (rings at the standoff and nearby distances, a few heights), the one nearest the drone. When
  // none is known to be free yet (the object's surroundings are still unknown), a free waypoint
  // on the straight line toward the object, as far along as is known free, so the LiDAR maps the
  // goal area on the way; the planning tick asks again until a final goal is found.
  auto navigation_goal = [&](const Vec3d& obj) -> PoseYaw {
    const auto usable = [&](const Vec3d& p) {
      // Known and free: an unobserved cell may be inside a roof or a tree.
      if (!occupancy_view.IsKnown(p) || !occupancy_view.IsFree(p)) return false;
      return std::none_of(nav_banned.begin(), nav_banned.end(), [&](const Vec3d& b) { return (b - p).norm() < 0.5; });
    };
    const double lo = std::min(config.exploration.min_goal_altitude_m, config.mission.approach_min_altitude_m);
    // Objects on roofs sit above the usual goal band: the band is raised to reach them from above.
    const double hi = std::max(config.exploration.max_goal_altitude_m, obj.z() + 4.0);
    const double reach = radius - 0.5;
    const double half_vfov_rad = 0.5 * config.sim.camera.vfov_deg * M_PI / 180.0;
    std::optional<Vec3d> best;
    double best_cost = 0.0;
    nav_goal_view = false;
    if (viewing()) {
      // Before the confirmation: a free viewpoint from which the level cameras see the object,
      // up to confirm_view_distance_m away (it may lie outside the success radius: the drone
      // flies in after the close view agreed); the nearest to the drone.
      const double view_max = config.mission.confirm_view_distance_m;
      for (const double dz : {1.0, 2.0, 0.0, 3.0}) {
        const double z = std::clamp(obj.z() + dz, lo, hi);
        for (const double d : {3.0, 4.0, 5.0, 6.0, 7.0}) {
          if (std::hypot(d, z - obj.z()) > view_max) continue;
          if (std::atan2(std::abs(z - obj.z()), d) > 0.8 * half_vfov_rad) continue;
          for (int k = 0; k < 16; ++k) {
            const double a = 2.0 * M_PI * k / 16.0;
            const Vec3d p(obj.x() + d * std::cos(a), obj.y() + d * std::sin(a), z);
            if (!usable(p)) continue;
            const double cost = (p - drone.p_W).norm();
            if (!best || cost < best_cost) {
              best = p;
              best_cost = cost;
            }
          }
        }
      }
      if (best) {
        nav_goal_view = true;
        nav_goal_final = false;
        const Vec2d look = obj.head<2>() - best->head<2>();
        return PoseYaw{*best, std::atan2(look.y(), look.x())};
      }
    }
    for (const double dz : {2.0, 1.0, 3.0, 0.0, 4.0}) {
      const double z = std::clamp(obj.z() + dz, lo, hi);
      for (const double d : {config.mission.goal_standoff_m, 2.0, 3.0, 1.5, 3.5, 1.0, 4.0}) {
        if (std::hypot(d, z - obj.z()) > reach) continue;
        for (int k = 0; k < 16; ++k) {
          const double a = 2.0 * M_PI * k / 16.0;
          const Vec3d p(obj.x() + d * std::cos(a), obj.y() + d * std::sin(a), z);
          if (!usable(p)) continue;
          // The cameras look level (±vfov/2): a goal from which the object's centre is in view
          // lets the confirmation's close frame show it; others only when no such goal is free.
          const bool in_view = std::atan2(std::abs(z - obj.z()), d) <= 0.8 * half_vfov_rad;
          const double cost = (p - drone.p_W).norm() + (in_view ? 0.0 : 1000.0);
          if (!best || cost < best_cost) {
            best = p;
            best_cost = cost;
          }
        }
      }
    }
    nav_goal_final = best.has_value();
    if (!best) {
      // No free goal beside the object is known yet: a waypoint toward it along an optimistic
      // path (unknown space counted free, as the trajectory planner does), the farthest
      // known-free point of it within nav_lookahead_m, else the path's point at that distance.
      // A straight line toward the object stopped at the first wall: a target verified 51 m
      // away behind a building was never reached (paper suite, downtown-12).
      const Vec3d aim(obj.x(), obj.y(), std::clamp(obj.z() + 2.0, lo, hi));
      const Vec3d from = drone.p_W;
      best = from;
      planning::PathSearchOptions search = config.trajectory.search;
      search.unknown_policy = planning::UnknownSpacePolicy::kFree;
      search.time_budget_s = 0.0;  // bounded by max_expansions: deterministic
      const planning::PathSearchResult path = planning::SearchPath(occupancy_view, from, aim, search, wall);
      std::vector<Vec3d> line = path.ok() ? path.path_W : std::vector<Vec3d>{from, aim};
      const double lookahead = config.mission.nav_lookahead_m;
      std::optional<Vec3d> known_best, ahead;
      double travelled = 0.0;
      bool blocked = false;
      for (std::size_t i = 1; i < line.size() && !ahead && !blocked; ++i) {
        const double segment = (line[i] - line[i - 1]).norm();
        for (double u = 0.5; u <= segment + 1e-9; u += 0.5) {
          const Vec3d p = line[i - 1] + (line[i] - line[i - 1]) * (std::min(u, segment) / std::max(segment, 1e-9));
          const double at = travelled + std::min(u, segment);
          if (occupancy_view.IsKnown(p) && !occupancy_view.IsFree(p)) {  // known blocked
            blocked = true;
            break;
          }
          if (at >= 1.0 && usable(p)) known_best = p;
          if (at >= lookahead) {
            ahead = p;
            break;
          }
        }
        travelled += segment;
      }
      if (known_best && (known_best->head<2>() - from.head<2>()).norm() >= 2.0) {
        best = known_best;
      } else if (ahead) {
        best = ahead;
      } else if (known_best) {
        best = known_best;
      }
    }
    const Vec2d look = obj.head<2>() - best->head<2>();
    const double yaw = look.norm() > 1e-3 ? std::atan2(look.y(), look.x()) : drone.yaw_rad;
    return PoseYaw{*best, yaw};
  };

  // Physics (100 Hz): track the reference, integrate, check collision and the metrics.
  const double dt = 1.0 / drone_options.rate_hz;
  executor->AddPeriodic("physics", dt, dt, [&](double now) {
    WallTimer timer(wall, &wall_s["physics"]);
    sim::DroneReference ref = sim::DroneReference::Hold(hold);
    const bool wait_for_vlm = spec.method == Method::kSequential && dispatcher.pending() > 0 && phase != Phase::kDone;
    if (wait_for_vlm && !hovering_for_vlm) hold = drone.Pose();
    hovering_for_vlm = wait_for_vlm;
    if (wait_for_vlm) {
      ref = sim::DroneReference::Hold(hold);
      trajectory_start_s += dt;  // the flown trajectory waits with the drone
    } else if (phase == Phase::kInitialise) {
      ref = sim::DroneReference::Hold({hold.p_W, WrapAngle(drone.yaw_rad + 1.0)});
    } else if (have_trajectory) {
      const double t = trajectory_time(now);
      ref.p_W = trajectory.position.Position(t);
      ref.v_W = trajectory.position.Velocity(t);
      ref.a_W = trajectory.position.Acceleration(t);
      ref.yaw_rad = trajectory.yaw.empty() ? drone.yaw_rad : trajectory.yaw.Yaw(t);
      if (t >= trajectory.position.Duration()) {
        hold = {trajectory.position.Position(t), ref.yaw_rad};
      }
    }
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
      const map::VoxelState known = occupancy.State(hit.contact_W);
      collision_detail = fmt::format("hit {} (instance {}) at ({:.2f} {:.2f} {:.2f}) flying {:.2f} m/s; the map had it {}",
                                     world::LabelName(hit.label), hit.instance, hit.contact_W.x(), hit.contact_W.y(),
                                     hit.contact_W.z(), drone.v_W.norm(), kStateNames[static_cast<int>(known)]);
      emit(now, "collision", {{"label", world::LabelName(hit.label)}, {"instance", hit.instance},
                              {"contact", {hit.contact_W.x(), hit.contact_W.y(), hit.contact_W.z()}},
                              {"speed_mps", drone.v_W.norm()}, {"map_state", kStateNames[static_cast<int>(known)]}});
    }
    if (hooks.observer) hooks.observer->OnPose(now, drone.Pose(), drone.v_W);
    if (now >= next_sample_s) {
      next_sample_s += config.mission.trajectory_sample_s;
      result.trajectory.push_back({now, drone.Pose(), drone.v_W.norm()});
      emit(now, "pose", {{"p", {drone.p_W.x(), drone.p_W.y(), drone.p_W.z()}}, {"yaw", drone.yaw_rad}});
    }
  });

  // LiDAR: rays of the pattern; no-return rays are reported beyond the range (free space).
  executor->AddPeriodic("lidar", 1.0 / config.sim.lidar.rate_hz, 0.0, [&](double now) {
    map::Scan scan;
    {
      WallTimer timer(wall, &wall_s["lidar"]);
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
    WallTimer timer(wall, &wall_s["integration"]);
    (void)map::IntegrateScan(scan, &occupancy);
    const map::FrontierUpdateResult fr = frontiers.Update(occupancy, &wall);
    frontier_scan_ms.push_back(fr.duration_s * 1000.0);
    (void)esdf.Update(occupancy, drone.p_W);
    (void)now;
  });

  // Cameras: frames to the reasoning pathway.
  executor->AddPeriodic("cameras", 1.0 / config.sim.camera.rate_hz, 0.05, [&](double now) {
    std::array<sim::CameraImage, 3> images;
    {
      WallTimer timer(wall, &wall_s["cameras"]);
      images = sim::RenderRig(*caster, drone.Pose(), rig, now);
    }
    WallTimer timer(wall, &wall_s["reasoning"]);
    if (spec.method == Method::kRecTask2) {
      if (hooks.observer && now >= next_raw_frame_s) hooks.observer->OnCameraImage(now, images[0]);
      if (now >= next_raw_frame_s && reasoning.SubmitRawFrame(images[0], now)) {
        next_raw_frame_s = now + config.mission.rec_task2_period_s;
      }
      if (hooks.observer) {
        hooks.observer->OnObjects(now, reasoning.objects(), reasoning.verified()
                                                                ? std::optional<std::int64_t>(reasoning.verified()->object_id)
                                                                : std::nullopt);
      }
      return;
    }
    for (const sim::CameraImage& img : images) {
      const int queries_before = dispatcher.queries_used();
      if (hooks.observer) hooks.observer->OnCameraImage(now, img);
      reasoning.OnFrame(img, now);
      if (hooks.observer && dispatcher.queries_used() > queries_before) {
        hooks.observer->OnKeyframe(now, img, "a VLM query was sent at this frame");
      }
    }
    report_rejections(now, "clear_views");
    if (hooks.observer) {
      hooks.observer->OnObjects(now, reasoning.objects(), reasoning.verified()
                                                              ? std::optional<std::int64_t>(reasoning.verified()->object_id)
                                                              : std::nullopt);
    }
  });

  std::size_t observed_queries = 0;  // dispatcher log entries shown to hooks.observer
  auto poll_answers = [&](double now) {
    WallTimer timer(wall, &wall_s["reasoning"]);
    const bool had = reasoning.verified().has_value();
    const std::int64_t had_id = had ? reasoning.verified()->object_id : 0;
    const Confirmation had_confirmation = reasoning.confirmation();
    for (const reasoning::VlmAnswer& a : reasoning.Poll(now, occupancy, &wall)) {
      if (a.task == reasoning::VlmTask::kTask1 && a.ok()) value_changed = true;
      if (hooks.observer && a.task == reasoning::VlmTask::kTask1 && a.ok()) hooks.observer->OnValueMap(now, values);
      emit(now, "vlm_answer",
           {{"task", reasoning::VlmTaskName(a.task)}, {"status", reasoning::QueryStatusName(a.status)},
            {"send_time_s", a.send_time_s}, {"receive_time_s", a.receive_time_s}, {"raw", a.raw_text}});
      if (spec.method == Method::kRecTask2 && a.task == reasoning::VlmTask::kTask2 && a.task2() && a.task2()->found) {
        stop_requested = true;
      }
    }
    for (; hooks.observer && observed_queries < dispatcher.log().size(); ++observed_queries) {
      hooks.observer->OnVlmQuery(dispatcher.log()[observed_queries]);
    }
    report_rejections(now, "confirmation");
    if (had_confirmation != Confirmation::kConfirmed && reasoning.confirmation() == Confirmation::kConfirmed) {
      emit(now, "confirmed", {{"object_id", reasoning.verified()->object_id},
                              {"without_view", reasoning.confirmed_without_view()}});
    }
    if (reasoning.verified() && (!had || reasoning.verified()->object_id != had_id)) {
      emit(now, "verified", {{"object_id", reasoning.verified()->object_id},
                             {"instance_id", reasoning.verified()->sim_instance_id}});
      if (spec.method == Method::kRecTask2) stop_requested = true;
    }
  };
  if (!realtime) {
    executor->SetWakeupSource([&] { return dispatcher.NextDeliveryTime(); }, poll_answers);
  }

  // Planning pathway (10 Hz): state machine, goals, replanning.
  executor->AddPeriodic("planning", 1.0 / config.mission.planning_rate_hz, 0.0, [&](double now) {
    if (realtime) poll_answers(now);
    WallTimer timer(wall, &wall_s["planning"]);
    if (phase == Phase::kInitialise && now < 1e-9) reasoning.Start(now);
    if (signal.first_t_s < 0.0 && values.update_counter() > 0) {
      const map::ValueRanking first = rank_target();
      signal.first_t_s = now;
      signal.auroc_first = first.auroc;
      signal.target_voxels_first = first.inside;
    }
    const bool stopped = drone.v_W.norm() < config.mission.stop_speed_mps;
    PhaseInputs in;
    in.t_s = now;
    in.time_limit_s = config.mission.sim_time_limit_s;
    in.rotated_rad = rotated_rad;
    in.initial_rotation_rad = config.mission.initial_rotation_rad;
    in.collided = collided;
    in.target_verified = reasoning.verified().has_value() && spec.method != Method::kRecTask2;
    in.stop_requested = stop_requested;
    if (phase == Phase::kNavigate && nav_goal && reasoning.verified()) {  // (a rejection clears it until StepPhase)
      const double to_goal = (drone.p_W - nav_goal->p_W).norm();
      // Stopped at the goal counts as done even while a trajectory runs: the replan monitor keeps
      // re-planning short holds at the goal, and waiting for one to run out (measured: one tick in
      // 55) reset the arrival every tick and held the drone there for the rest of the episode.
      const bool trajectory_done = !have_trajectory || trajectory_time(now) >= trajectory.position.Duration() ||
                                   to_goal <= config.exploration.reached_distance_m;
      const double to_object = (drone.p_W - verified_position()).norm();
      in.at_goal_and_stopped = stopped && trajectory_done &&
                               ((nav_goal_final && to_goal <= config.exploration.reached_distance_m) ||
                                to_object <= radius - 0.5);
      const bool at_view = stopped && trajectory_done && nav_goal_view && to_goal <= config.exploration.reached_distance_m;
      if (!in.at_goal_and_stopped && !at_view) arrived_since_s.reset();
      // Confirmation on arrival (our addition; mission.confirm_on_arrival = false is the paper):
      // hold beside the object until a close view agrees, or resume the search when it does not.
      if (!view_start_s || reasoning.verified()->object_id != view_object_id) {
        view_start_s = now;
        view_object_id = reasoning.verified()->object_id;
        view_given_up = false;
      }
      if (viewing() && now - *view_start_s > config.mission.confirm_view_max_time_s &&
          reasoning.confirmation() == Confirmation::kNone) {
        view_given_up = true;
        nav_goal_view = false;
        emit(now, "confirm_view_given_up", {{"object_id", view_object_id}});
      }
      if ((in.at_goal_and_stopped || at_view) && needs_confirmation()) {
        // The close frame must be able to show the object: the level cameras see ±vfov/2, so a
        // stop right above it (a waypoint toward it, inside the radius) waits for the final
        // goal beside it, for at most confirm_view_timeout_s.
        const Vec3d obj = verified_position();
        const double horizontal = (obj - drone.p_W).head<2>().norm();
        const bool in_view = std::atan2(std::abs(obj.z() - drone.p_W.z()), horizontal) <=
                             0.8 * 0.5 * config.sim.camera.vfov_deg * M_PI / 180.0;
        if (!arrived_since_s) arrived_since_s = now;
        const bool ready = in_view || at_view || now - *arrived_since_s >= config.perception.confirm_view_timeout_s;
        if (ready && reasoning.confirmation() == Confirmation::kNone) {
          reasoning.RequestConfirmation(now);
          emit(now, "confirm_request", {{"object_id", reasoning.verified()->object_id}});
        }
        in.at_goal_and_stopped = false;
      }
    }
    in.budget_exhausted = dispatcher.queries_remaining() <= 0 && dispatcher.pending() == 0 && !reasoning.verified();
    // 5 s of planning ticks without any reachable viewpoint (not a momentary gap between clusters).
    in.nothing_to_explore = failed_selections >= 50;
    const PhaseStep step = StepPhase(phase, in);
    if (step.phase != phase) {
      emit(now, "state", {{"from", PhaseName(phase)}, {"to", PhaseName(step.phase)}});
      if (hooks.observer) hooks.observer->OnTransition(now, PhaseName(phase), PhaseName(step.phase), TransitionReason(phase, step));
      if (step.phase == Phase::kNavigate) pending_replan = true;
      if (phase == Phase::kNavigate && step.phase == Phase::kSearch) {
        // The verified object was rejected: explore again from here.
        nav_goal.reset();
        nav_goal_view = false;
        nav_banned.clear();
        goal.reset();
        arrived_since_s.reset();
        planning::ResetReplanMonitor(&monitor);
        last_goal_selection_s = -1e9;
      }
      if (phase == Phase::kInitialise) hold = drone.Pose();
      phase = step.phase;
    }
    if (step.ending) {
      ending = step.ending;
      hold = drone.Pose();
      have_trajectory = false;
      return;
    }
    if (phase == Phase::kInitialise || hovering_for_vlm) return;

    bool replan = pending_replan;
    pending_replan = false;
    bool goal_directed = false;
    PoseYaw target_pose;
    if (phase == Phase::kNavigate) {
      if (monitor.mode == planning::MonitorMode::kGaveUp) {
        // The goal could not be reached: try another candidate (this one is not picked again).
        if (nav_goal) nav_banned.push_back(nav_goal->p_W);
        planning::ResetReplanMonitor(&monitor);
        nav_goal.reset();
      }
      goal_directed = true;
      // A confirmation viewpoint serves until the confirmation is done; a final goal inside the
      // radius serves unless a viewpoint is still wanted (one may become known on the way).
      const double goal_to_object = nav_goal ? (nav_goal->p_W - verified_position()).norm() : 0.0;
      const bool current_ok =
          nav_goal && occupancy_view.IsFree(nav_goal->p_W) &&
          (nav_goal_view ? viewing() && goal_to_object <= config.mission.confirm_view_distance_m + 0.5
                         : nav_goal_final && !viewing() && goal_to_object <= radius - 0.5);
      if (!current_ok) {
        const PoseYaw candidate = navigation_goal(verified_position());
        if (!nav_goal || (nav_goal->p_W - candidate.p_W).norm() > 1.0) {
          nav_goal = candidate;
          replan = true;
        }
      }
      target_pose = *nav_goal;
    } else if (spec.method == Method::kNaiveAsync) {
      // The VLM's answer is the motion: along the best keyframe's view, from where it was taken.
      const auto fresh = reasoning.TakeNewValues();
      if (!fresh.empty()) {
        const auto best = std::max_element(fresh.begin(), fresh.end(),
                                           [](const auto& a, const auto& b) { return a.value < b.value; });
        Vec3d forward = best->X_WC.linear().col(2);
        forward.z() = 0.0;
        if (forward.norm() > 1e-6) {
          forward.normalize();
          const Vec3d from = best->X_WC.translation();
          Vec3d p = from + forward * config.mission.naive_async_step_m;
          p.x() = std::clamp(p.x(), volume.min.x() + 1.0, volume.max.x() - 1.0);
          p.y() = std::clamp(p.y(), volume.min.y() + 1.0, volume.max.y() - 1.0);
          p.z() = std::clamp(from.z(), config.exploration.min_goal_altitude_m, config.exploration.max_goal_altitude_m);
          goal = PoseYaw{p, std::atan2(forward.y(), forward.x())};
          replan = true;
        }
      }
      if (!goal) return;
      target_pose = *goal;
    } else {
      const bool reached = goal && (drone.p_W - goal->p_W).norm() <= config.exploration.reached_distance_m;
      if (reached) banned.push_back(goal->p_W);  // a viewpoint is visited once
      const bool periodic = now - last_goal_selection_s >= config.exploration.replan_period_s;
      const bool values_new = value_changed && now - last_goal_selection_s >= 0.5;
      const bool gave_up = monitor.mode == planning::MonitorMode::kGaveUp;
      if (!goal || reached || periodic || values_new || gave_up) {
        if (gave_up) {
          if (goal) banned.push_back(goal->p_W);
          planning::ResetReplanMonitor(&monitor);
        }
        // Clusters and viewpoints are brought up to date only when a tour is wanted (they are
        // read nowhere else), so their cost is paid at the tour rate, not the LiDAR rate.
        // The paper's "Front.+VP." is this update (clusters and viewpoints); the tracker's
        // per-scan frontier detection is reported apart (timing_ms.frontier_detection).
        const planning::ExplorationUpdateResult er = planner.Update(occupancy, frontiers, values, &wall);
        if (hooks.observer) hooks.observer->OnClusters(now, planner.clusters());
        frontier_ms.push_back(er.duration_ms);
        // The planner's clock bounds the SOP. In simulated time it gets none, so the SOP's
        // iteration cap alone ends it and the tour does not depend on the machine's load; the
        // wall clock then only times (the timing clock).
        const planning::ExplorationPlan plan =
            planner.Plan(drone.Pose(), occupancy, realtime ? &wall : nullptr, drone.v_W, &wall);
        tour_ms.push_back(plan.timings.global_tour_ms);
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
        refinement_ms.push_back(plan.timings.local_refinement_ms);
        last_goal_selection_s = now;
        value_changed = false;
        const planning::Viewpoint* next = nullptr;
        for (const planning::Viewpoint& vp : plan.route) {
          const bool is_banned = std::any_of(banned.begin(), banned.end(), [&](const Vec3d& b) {
            return (b - vp.pose_W.p_W).norm() <= config.exploration.reached_distance_m;
          });
          if (!is_banned) {
            next = &vp;
            break;
          }
        }
        if (next == nullptr) {
          ++failed_selections;
          goal.reset();
          return;
        }
        failed_selections = 0;
        const bool changed = !goal || (goal->p_W - next->pose_W.p_W).norm() > 0.5 ||
                             AngleDistance(goal->yaw_rad, next->pose_W.yaw_rad) > 0.3;
        if (changed) {
          goal = next->pose_W;
          replan = true;
          emit(now, "tour", {{"goal", {goal->p_W.x(), goal->p_W.y(), goal->p_W.z(), goal->yaw_rad}},
                             {"clusters", plan.clusters_total}, {"route", plan.route.size()},
                             {"strategy", planning::TourStrategyName(plan.strategy)}});
          if (hooks.observer) {
            TourInfo tour{now, {drone.Pose()}, {}, plan.tour_cost_s, planning::TourStrategyName(plan.strategy)};
            for (std::size_t i = 0; i < plan.route.size(); ++i) {
              tour.waypoints.push_back(plan.route[i].pose_W);
              tour.cluster_ids.push_back(i < plan.cluster_order.size() ? static_cast<std::int64_t>(plan.cluster_order[i]) : -1);
            }
            hooks.observer->OnTour(tour);
          }
        }
      }
      if (!goal) return;
      target_pose = *goal;
    }

    planning::ReplanTickInput tick;
    tick.now_s = now;
    tick.events.target_confirmed = replan && phase == Phase::kNavigate;
    tick.events.value_map_changed_tour = replan && phase != Phase::kNavigate;
    tick.trajectory = have_trajectory ? &trajectory.position : nullptr;
    tick.trajectory_time_s = trajectory_time(now);
    tick.goal_pending = true;
    tick.latest_field = &distance_field;
    const planning::ReplanDecision decision = planning::DecideReplan(config.replan, tick, &monitor);
    const bool finished = have_trajectory && trajectory_time(now) >= trajectory.position.Duration();
    const bool far = (drone.p_W - target_pose.p_W).norm() > config.exploration.reached_distance_m;
    if (decision.replan || (replan && monitor.mode != planning::MonitorMode::kBackingOff) || (finished && far &&
        monitor.mode == planning::MonitorMode::kFollowing && now - monitor.last_replan_time_s > 1.0)) {
      if (!plan_to(now, target_pose, goal_directed) && phase == Phase::kSearch && goal &&
          monitor.mode == planning::MonitorMode::kGaveUp) {
        banned.push_back(goal->p_W);
        goal.reset();
        planning::ResetReplanMonitor(&monitor);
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
    case Ending::kNothingToExplore: metrics_in.termination = sim::Termination::kQueryBudget; break;  // max_steps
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
  result.timing_ms["value_map"] = Median(reasoning.value_map_ms());
  result.timing_ms["frontier_viewpoint"] = Median(frontier_ms);
  result.timing_ms["frontier_detection"] = Median(frontier_scan_ms);
  // Front.+VP. per LiDAR scan: the updates run at the tour rate, each absorbing the frontier
  // changes of several scans, while a per-update budget (issue 5's, the paper's table) counts an
  // update per map update. Total update time over the scans integrated, so the two compare.
  result.timing_ms["frontier_viewpoint_per_scan"] =
      frontier_scan_ms.empty() ? 0.0
                               : std::accumulate(frontier_ms.begin(), frontier_ms.end(), 0.0) /
                                     static_cast<double>(frontier_scan_ms.size());
  result.timing_ms["global_tour"] = Median(tour_ms);
  result.timing_ms["local_refinement"] = Median(refinement_ms);
  result.timing_ms["trajectory"] = Median(trajectory_ms);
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
  result.message = msg.str();
  // Queries still in flight are counted in vlm_queries: the replay logs them too, as unanswered.
  if (dispatcher.CloseUnanswered(result.sim_time_s) > 0) {
    for (; hooks.observer && observed_queries < dispatcher.log().size(); ++observed_queries) {
      hooks.observer->OnVlmQuery(dispatcher.log()[observed_queries]);
    }
  }
  emit(result.sim_time_s, "end", {{"ending", EndingName(*ending)}, {"failure", FailureReasonName(result.failure)}});
  if (hooks.observer) hooks.observer->OnEnd(result);
  return result;
}

}  // namespace airhunt::mission
