#pragma once
/// @file
/// Every setting of one simulated episode, as one YAML document (STYLE.md habit 4): the mission
/// core's (mission::MissionCoreConfig) plus the simulator's — the world generator, the drone and
/// its sensors, the simulated detector (YAML `perception.detector`) and the simulated VLM (YAML
/// `vlm.simulated`, `vlm.affinity_file`). The YAML layout and the config hash are those of the
/// single config the mission had before the harness was split from it.

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/harness/oracle_value_vlm.hpp"
#include "airhunt/mission/mission.hpp"
#include "airhunt/mission/mission_config.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/ground_truth_path.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::harness {

/// Simulated sensors and the drone.
struct SimSensorOptions {
  sim::DroneOptions drone;
  sim::LidarOptions lidar;
  sim::CameraOptions camera;
  sim::SpawnOptions spawn;
  /// Ground-truth shortest path for SPL (its drone and success radii are drone.radius_m and
  /// mission.success_radius_m: GroundTruthOptionsOf).
  sim::GroundTruthPathOptions ground_truth;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, SimSensorOptions& o);

/// Everything one episode needs. `world.family` / `world.seed` are overridden by the episode spec.
struct EpisodeConfig : mission::MissionCoreConfig {
  world::GeneratorOptions world;
  SimSensorOptions sim;
  /// The simulated open-vocabulary detector (YAML: perception.detector).
  sim::SimulatedDetectorOptions detector;
  /// The in-process simulated VLM (YAML: vlm.simulated), used when vlm.backend = simulated.
  sim::SimulatedVlmOptions simulated_vlm;
  /// Affinity table of the simulated VLM (YAML: vlm.affinity_file); "" = the project's
  /// data/affinity/affinity.yaml.
  std::string affinity_file;
  /// Ground-truth instruments for diagnosing the search (YAML: diagnostics); off by default.
  DiagnosticsOptions diagnostics;

  /// The episode defaults (mission/mission_config.hpp's file comment); differs from a
  /// value-initialised config.
  EpisodeConfig();
  /// "" when valid, else "section.field = value: why".
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, EpisodeConfig& o);

/// The vehicle of the mission core from the simulated drone (sim.drone: radius and limits) and
/// cameras (sim.camera.vfov_deg): the one place an episode's vehicle reaches the mission.
void SetVehicle(const EpisodeConfig& config, mission::MissionSetup* setup);

/// The ground-truth path options with the drone's radius (sim.drone.radius_m) and the success
/// radius (mission.success_radius_m) applied.
[[nodiscard]] sim::GroundTruthPathOptions GroundTruthOptionsOf(const EpisodeConfig& config);

/// Reads a YAML file over the defaults; unknown keys and bad values are errors naming the key and
/// line; Validate() failures are kInvalidArgument.
[[nodiscard]] Result<EpisodeConfig> LoadEpisodeConfig(const std::string& path);

}  // namespace airhunt::harness
