#include "airhunt/harness/episode_config.hpp"

namespace airhunt::harness {

std::string SimSensorOptions::Validate() const {
  if (std::string w = drone.Validate(); !w.empty()) return "drone." + w;
  if (std::string w = lidar.Validate(); !w.empty()) return "lidar." + w;
  if (std::string w = camera.Validate(); !w.empty()) return "camera." + w;
  if (std::string w = spawn.Validate(); !w.empty()) return "spawn." + w;
  if (std::string w = ground_truth.Validate(); !w.empty()) return "ground_truth." + w;
  return "";
}

void VisitFields(FieldVisitor& v, SimSensorOptions& o) {
  v.Section("drone", &o.drone, "the drone: dynamics, and the radius and limits every planner uses");
  v.Section("lidar", &o.lidar, "simulated LiDAR");
  v.Section("camera", &o.camera, "the three simulated RGB-D cameras");
  v.Section("spawn", &o.spawn, "start pose selection");
  v.Section("ground_truth", &o.ground_truth, "ground-truth shortest path (SPL)");
}

EpisodeConfig::EpisodeConfig() {
  // See the file comment of mission/mission_config.hpp: these keep one simulated second within 20 ms.
  sim.lidar.rays_per_scan = 1500;
  sim.lidar.rate_hz = 5.0;
  sim.camera.width_px = 96;
  sim.camera.height_px = 56;
  sim.camera.rate_hz = 2.0;
  sim.camera.shadows = false;
  sim.camera.max_depth_m = 120.0;
  world.family = "downtown";
  // Task 1 answered comparatively, as data/prompts/task1.txt asks the real model to.
  simulated_vlm.comparative_weight = 0.5;
  // The LiDAR tilted down 33 deg (a Mid-360's 59 deg band, [-40, 19] instead of [-7, 52]), as
  // ground-search drones mount it. Level, its lowest beam never reached the ground within 10 m
  // below 1.2 m of altitude and never saw a roof under the drone: such surfaces were only
  // carved free by grazing rays. Measured on 24 paper episodes: collisions 4 → 3 with the margins
  // of MissionCoreConfig() (the remaining three hit roofs or a bicycle whose voxels the map had as
  // free) → 1 with the tilt too, and OSR 12.5 → 21.7 % (more ground seen per metre flown).
  sim.lidar.min_elevation_deg = -40.0;
  sim.lidar.max_elevation_deg = 19.0;
}

std::string EpisodeConfig::Validate() const {
  if (std::string w = world.Validate(); !w.empty()) return "world." + w;
  if (std::string w = sim.Validate(); !w.empty()) return "sim." + w;
  if (std::string w = detector.Validate(); !w.empty()) return "perception.detector." + w;
  if (std::string w = simulated_vlm.Validate(); !w.empty()) return "vlm.simulated." + w;
  if (std::string w = mission::MissionCoreConfig::Validate(); !w.empty()) return w;
  if (std::string w = diagnostics.Validate(); !w.empty()) return "diagnostics." + w;
  return "";
}

namespace {

// The harness's keys inside the mission's `perception:` and `vlm:` sections (one YAML section
// each, as before the split).
struct PerceptionSection {
  mission::ReasoningOptions* core;
  sim::SimulatedDetectorOptions* detector;
};
void VisitFields(FieldVisitor& v, PerceptionSection& s) {
  mission::VisitFields(v, *s.core, [&s](FieldVisitor& w) {
    w.Section("detector", s.detector, "simulated open-vocabulary detector");
  });
}

struct VlmSection {
  mission::VlmOptions* core;
  sim::SimulatedVlmOptions* simulated;
  std::string* affinity_file;
};
void VisitFields(FieldVisitor& v, VlmSection& s) {
  mission::VisitFields(v, *s.core, [&s](FieldVisitor& w) {
    w.Section("simulated", s.simulated, "in-process simulated VLM");
    w.Field("affinity_file", s.affinity_file, "simulated VLM affinity table; empty = data/affinity/affinity.yaml");
  });
}

}  // namespace

void SetVehicle(const EpisodeConfig& config, mission::MissionSetup* setup) {
  setup->drone_radius_m = config.sim.drone.radius_m;
  setup->v_max_m_s = config.sim.drone.v_max_m_s;
  setup->a_max_m_s2 = config.sim.drone.a_max_m_s2;
  setup->omega_max_rad_s = config.sim.drone.yaw_rate_max_rad_s;
  setup->camera_vfov_deg = config.sim.camera.vfov_deg;
}

sim::GroundTruthPathOptions GroundTruthOptionsOf(const EpisodeConfig& config) {
  sim::GroundTruthPathOptions gt = config.sim.ground_truth;
  gt.drone_radius_m = config.sim.drone.radius_m;
  gt.success_radius_m = config.mission.success_radius_m;
  return gt;
}

void VisitFields(FieldVisitor& v, EpisodeConfig& o) {
  mission::RetireDerivedKeys(v);
  v.Retire("sim.ground_truth.drone_radius_m", "removed: sim.drone.radius_m sets it (one radius for the drone)");
  v.Retire("sim.ground_truth.success_radius_m", "removed: mission.success_radius_m sets it");
  PerceptionSection perception{&o.perception, &o.detector};
  VlmSection vlm{&o.vlm, &o.simulated_vlm, &o.affinity_file};
  v.Section("world", &o.world, "world generator (family and seed come from the episode)");
  v.Section("sim", &o.sim, "simulated drone and sensors");
  v.Section("maps", &o.maps, "maps of the planning pathway");
  v.Section("exploration", &o.exploration, "where to search next");
  v.Section("trajectory", &o.trajectory, "trajectory planning");
  v.Section("replan", &o.replan, "replanning policy");
  v.Section("perception", &perception, "keyframes and detection");
  v.Section("vlm", &vlm, "vision-language model");
  v.Section("mission", &o.mission, "the mission itself");
  v.Section("diagnostics", &o.diagnostics, "ground-truth instruments for diagnosing the search; off in every method comparison");
}

Result<EpisodeConfig> LoadEpisodeConfig(const std::string& path) {
  EpisodeConfig config;
  AIRHUNT_RETURN_IF_ERROR(LoadOptionsFromYamlFile(path, &config));
  if (const std::string why = config.Validate(); !why.empty()) return InvalidArgument("config '" + path + "': " + why);
  return config;
}

}  // namespace airhunt::harness
