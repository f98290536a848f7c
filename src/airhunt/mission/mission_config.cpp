#include "airhunt/mission/mission_config.hpp"

#include <fmt/format.h>

#include <sstream>

namespace airhunt::mission {

std::string MissionOptions::Validate() const {
  std::ostringstream s;
  if (!(success_radius_m > 0.0)) s << "success_radius_m = " << success_radius_m << ": must be > 0";
  else if (max_vlm_queries < 0) s << "max_vlm_queries = " << max_vlm_queries << ": must be >= 0";
  else if (!(sim_time_limit_s > 0.0)) s << "sim_time_limit_s = " << sim_time_limit_s << ": must be > 0";
  else if (!(planning_rate_hz > 0.0 && planning_rate_hz <= 1000.0))
    s << "planning_rate_hz = " << planning_rate_hz << ": must be in (0, 1000]";
  else if (!(initial_rotation_rad >= 0.0)) s << "initial_rotation_rad = " << initial_rotation_rad << ": must be >= 0";
  else if (!(initial_climb_to_m >= 0.0 && initial_climb_to_m <= 1000.0))
    s << "initial_climb_to_m = " << initial_climb_to_m << ": must be in [0, 1000] (0 = no climb)";
  else if (!(stop_speed_m_s > 0.0)) s << "stop_speed_m_s = " << stop_speed_m_s << ": must be > 0";
  else if (!(goal_standoff_m >= 0.0 && goal_standoff_m < success_radius_m))
    s << "goal_standoff_m = " << goal_standoff_m << ": must be in [0, success_radius_m)";
  else if (!(approach_min_altitude_m > 0.0))
    s << "approach_min_altitude_m = " << approach_min_altitude_m << ": must be > 0";
  else if (!(confirm_view_distance_m > 0.0))
    s << "confirm_view_distance_m = " << confirm_view_distance_m << ": must be > 0";
  else if (!(confirm_view_max_time_s >= 0.0))
    s << "confirm_view_max_time_s = " << confirm_view_max_time_s << ": must be >= 0";
  else if (!(nav_lookahead_m > 0.0))
    s << "nav_lookahead_m = " << nav_lookahead_m << ": must be > 0";
  else if (!(naive_async_step_m > 0.0)) s << "naive_async_step_m = " << naive_async_step_m << ": must be > 0";
  else if (!(rec_task2_period_s > 0.0)) s << "rec_task2_period_s = " << rec_task2_period_s << ": must be > 0";
  else if (!(trajectory_sample_s > 0.0)) s << "trajectory_sample_s = " << trajectory_sample_s << ": must be > 0";
  return s.str();
}

void VisitFields(FieldVisitor& v, MissionOptions& o) {
  v.Retire("stop_speed_mps", "renamed: use stop_speed_m_s");
  v.Field("success_radius_m", &o.success_radius_m, "success: stop within this distance of the target [m]");
  v.Field("max_vlm_queries", &o.max_vlm_queries, "VLM query budget per episode");
  v.Field("sim_time_limit_s", &o.sim_time_limit_s, "simulated-time limit [s]");
  v.Enum("executor", &o.executor, {{"sim", ExecutorKind::kSim}, {"realtime", ExecutorKind::kRealTime}},
         "sim: simulated time, as fast as possible; realtime: wall-clock time (real VLMs)");
  v.Field("planning_rate_hz", &o.planning_rate_hz, "planning pathway tick rate [Hz]");
  v.Field("initial_rotation_rad", &o.initial_rotation_rad, "initialisation: rotate this much in place [rad]");
  v.Field("initial_climb_to_m", &o.initial_climb_to_m,
          "initialisation: climb straight up to this altitude before rotating [m] (0 = rotate where it starts)");
  v.Field("stop_speed_m_s", &o.stop_speed_m_s, "slower than this counts as stopped [m/s]");
  v.Field("goal_standoff_m", &o.goal_standoff_m, "navigation goal distance from the target centre [m]");
  v.Field("approach_min_altitude_m", &o.approach_min_altitude_m,
          "the navigation goal beside the verified object may be this low (known free space) [m]");
  v.Field("naive_async_step_m", &o.naive_async_step_m, "naive-async: length of one VLM-commanded move [m]");
  v.Field("rec_task2_period_s", &o.rec_task2_period_s, "rec-task2: a raw frame to the VLM this often [s]");
  v.Field("confirm_on_arrival", &o.confirm_on_arrival,
          "our addition: a close-view Task 2 confirms the verified object on arrival (false = the paper)");
  v.Field("confirm_view_distance_m", &o.confirm_view_distance_m,
          "the confirmation's close frame is taken at most this far from the object [m]");
  v.Field("confirm_view_max_time_s", &o.confirm_view_max_time_s,
          "seek the confirmation viewpoint at most this long, then confirm from the final goal [s]");
  v.Field("nav_lookahead_m", &o.nav_lookahead_m,
          "toward a verified object in unknown surroundings: waypoints this far along an optimistic path [m]");
  v.Field("trajectory_sample_s", &o.trajectory_sample_s, "result trajectory sample period [s]");
}

std::string MapOptions::Validate() const {
  if (std::string w = occupancy.Validate(); !w.empty()) return "occupancy." + w;
  if (std::string w = esdf.Validate(); !w.empty()) return "esdf." + w;
  if (std::string w = value.Validate(); !w.empty()) return "value." + w;
  if (std::string w = depth_cameras.Validate(); !w.empty()) return "depth_cameras." + w;
  return "";
}

void VisitFields(FieldVisitor& v, MapOptions& o) {
  v.Section("occupancy", &o.occupancy, "occupancy map");
  v.Section("esdf", &o.esdf, "local ESDF for trajectory safety");
  v.Section("value", &o.value, "semantic value map");
  v.Section("depth_cameras", &o.depth_cameras, "the cameras' depth in the occupancy map besides the LiDAR");
}

std::string VlmOptions::Validate() const {
  if (backend != "simulated" && backend != "openai")
    return "backend = '" + backend + "': must be 'simulated' or 'openai'";
  if (std::string w = dispatcher.Validate(); !w.empty()) return "dispatcher." + w;
  // Checked whichever back end is chosen: a bad key waiting for the day `--vlm openai` is
  // given is still a bad config (issue 23).
  if (std::string w = openai.Validate(); !w.empty()) return "openai." + w;
  return "";
}

void VisitFields(FieldVisitor& v, VlmOptions& o, const ExtraFields& after_dispatcher) {
  v.Field("backend", &o.backend, "simulated | openai");
  v.Section("dispatcher", &o.dispatcher, "VLM request dispatcher");
  if (after_dispatcher) after_dispatcher(v);
  v.Section("openai", &o.openai, "OpenAI-compatible server (backend: openai)");
}

MissionCoreConfig::MissionCoreConfig() {
  // See the file comment of mission_config.hpp: these keep one simulated second within 20 ms.
  maps.esdf.box_size_x_m = 14.0;
  maps.esdf.box_size_y_m = 14.0;
  maps.esdf.box_size_z_m = 6.0;
  // In simulated time the SOP is ended by its iteration cap alone (see episode_runner.cpp); the
  // planner's defaults (50 iterations, no beam) are kept: 500 made every tour ~10x slower.
  // Frontier clusters up to 14 m across instead of the planner's 8 m: the SOP's cost grows
  // steeply with the cluster count, and at 8 m a 100 s search of a 600 m neighbourhood left ~140
  // clusters (global tour median 128 ms) against ~40 at 14 m (15 ms); a 14 m cluster is still
  // covered by one viewpoint ring of the 10 m LiDAR and the cameras.
  exploration.planner.clusters.max_cluster_extent_m = 14.0;
  // Value as far as the cameras usefully see (issue 21): d_max 50 m, where the detector's
  // probability has fallen to half; 1.6 m value voxels (4 occupancy voxels) occluded by each
  // keyframe's own depth image keep a keyframe's update at ~0.8 ms (20 m on the 0.4 m grid with
  // occupancy rays: ~4.7 ms, paper suite medians). The first Task-1 answer then reaches the
  // target's surroundings in 52 of 85 paper episodes instead of 4 (value_signal.auroc_first).
  maps.value.voxel_factor = 4;
  maps.value.occlusion = map::ValueOcclusion::kDepth;
  perception.value_d_max_m = 50.0;
  // The optimiser's default of 3 knot-span re-allocations ends with the limits a few per cent
  // exceeded on many replans from a moving start (measured: 10 of ~60 plans in 60 s rejected at
  // a = 1.56-2.1 against 1.5, each leaving the drone braking); 8 rounds left none rejected at the
  // same trajectory median time. (Stretching the spline without re-optimising was tried: the
  // start points re-fitted to the start state kink the curve and make it worse.)
  trajectory.optimizer.max_time_reallocations = 8;
  // Margins that cover the map's quantisation: an occupied 0.4 m voxel's centre can lie
  // 0.35 m (half its diagonal) beyond the surface, so the optimiser's 0.5 m to voxel centres
  // left as little as 0.15 m to the real surface for a 0.3 m drone. 0.8 m / 0.6 m keep >= 0.45 m.
  trajectory.optimizer.safety_margin_m = 0.8;
  replan.collision_distance_m = 0.6;
}

std::string MissionCoreConfig::Validate() const {
  if (std::string w = maps.Validate(); !w.empty()) return "maps." + w;
  if (std::string w = exploration.Validate(); !w.empty()) return "exploration." + w;
  if (std::string w = trajectory.Validate(); !w.empty()) return "trajectory." + w;
  if (std::string w = replan.Validate(); !w.empty()) return "replan." + w;
  if (std::string w = perception.Validate(); !w.empty()) return "perception." + w;
  if (std::string w = vlm.Validate(); !w.empty()) return "vlm." + w;
  if (std::string w = mission.Validate(); !w.empty()) return "mission." + w;
  if (exploration.nothing_to_explore_after_s * mission.planning_rate_hz < 0.5) {
    return fmt::format("exploration.nothing_to_explore_after_s = {} is shorter than one planning tick "
                       "(1 / mission.planning_rate_hz = {} s)", exploration.nothing_to_explore_after_s,
                       1.0 / mission.planning_rate_hz);
  }
  if (mission.executor == ExecutorKind::kSim && vlm.backend == "openai")
    return "vlm.backend = 'openai' needs mission.executor = 'realtime' (its answers take real seconds)";
  return "";
}

void RetireDerivedKeys(FieldVisitor& v) {
  // The vehicle (MissionSetup: its radius and limits feed every planner; issue 22).
  constexpr const char* kRadius = "removed: the vehicle's radius sets it (sim.drone.radius_m; MissionSetup::drone_radius_m)";
  constexpr const char* kSpeed = "removed: the vehicle's speed limit sets it (sim.drone.v_max_m_s; MissionSetup::v_max_m_s)";
  constexpr const char* kAcceleration =
      "removed: the vehicle's acceleration limit sets it (sim.drone.a_max_m_s2; MissionSetup::a_max_m_s2)";
  constexpr const char* kYawRate =
      "removed: the vehicle's yaw rate limit sets it (sim.drone.yaw_rate_max_rad_s; MissionSetup::omega_max_rad_s)";
  v.Retire("exploration.planner.viewpoints.drone_radius_m", kRadius);
  v.Retire("exploration.planner.costs.drone_radius_m", kRadius);
  v.Retire("exploration.planner.costs.v_max_m_s", kSpeed);
  v.Retire("exploration.planner.costs.v_max_mps", kSpeed);
  v.Retire("exploration.planner.costs.omega_max_rad_s", kYawRate);
  v.Retire("exploration.planner.costs.omega_max_radps", kYawRate);
  v.Retire("trajectory.optimizer.max_velocity_m_s", kSpeed);
  v.Retire("trajectory.optimizer.max_acceleration_m_s2", kAcceleration);
  v.Retire("trajectory.yaw.max_yaw_rate_rad_s", kYawRate);
  v.Retire("replan.max_acceleration_m_s2", kAcceleration);
  // Set by the method and by the mission section.
  v.Retire("exploration.planner.strategy",
           "removed: the method sets the tour strategy (--method: airhunt and the ablations sgcp, value-greedy, "
           "scalarization, two-stage, geometric)");
  v.Retire("vlm.dispatcher.query_budget", "removed: use mission.max_vlm_queries (the dispatcher's budget)");
  // Read by nothing: the keyframes' visible-voxel sets come from the depth images.
  v.Retire("maps.visibility",
           "removed: it had no effect (a keyframe's visible-voxel set comes from its depth image, "
           "perception.visibility_stride_px)");
}

void VisitFields(FieldVisitor& v, MissionCoreConfig& o) {
  RetireDerivedKeys(v);
  v.Section("maps", &o.maps, "maps of the planning pathway");
  v.Section("exploration", &o.exploration, "where to search next");
  v.Section("trajectory", &o.trajectory, "trajectory planning");
  v.Section("replan", &o.replan, "replanning policy");
  v.Section("perception", &o.perception, "keyframes and detection");
  v.Section("vlm", &o.vlm, "vision-language model");
  v.Section("mission", &o.mission, "the mission itself");
}

Result<MissionCoreConfig> LoadMissionCoreConfig(const std::string& path) {
  MissionCoreConfig config;
  AIRHUNT_RETURN_IF_ERROR(LoadOptionsFromYamlFile(path, &config));
  if (const std::string why = config.Validate(); !why.empty()) return InvalidArgument("config '" + path + "': " + why);
  return config;
}

}  // namespace airhunt::mission
