#pragma once
/// @file
/// The mission core's settings, as one YAML document (STYLE.md habit 4). Sections map 1:1 onto
/// the Options structs of the modules the mission assembles; `mission:` holds the mission's own.
/// The simulator harness extends it (harness/episode_config.hpp) with the world and sensors.
///
/// Mission-level sensor defaults differ from the sensor modules' defaults on purpose: the
/// benchmark needs sim_speed >= 50 on one core, and at the modules' defaults a LiDAR scan
/// (20 000 rays at 10 Hz) and three 160 x 92 shaded cameras at 5 Hz alone cost more than the
/// 20 ms of wall time one simulated second may take. MissionCoreConfig() and harness::EpisodeConfig() therefore set (see
/// mission_config.cpp and harness/episode_config.cpp, and benchmarks/mission for the measurements):
///   * LiDAR 1 500 rays per scan at 5 Hz: at 2 m/s the drone moves 0.4 m (one voxel) between scans,
///     and the non-repetitive pattern keeps filling the gaps from scan to scan;
///   * cameras 96 x 56 px at 2 Hz without shadow rays: keyframes need labels and depth, the
///     simulated VLM and detector read labels, and a drone at 2 m/s moves 1 m between frames.
///     RGB shading without shadows is still rendered (the replay and a real VLM get images).
///   * a 14 x 14 x 6 m local ESDF (7 s of flight at 2 m/s each way) instead of 20 x 20 x 8 m.

#include <cstdint>
#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/planning/replan_monitor.hpp"
#include "airhunt/planning/trajectory_planner.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "airhunt/mission/exploration.hpp"
#include "airhunt/mission/reasoning_pathway.hpp"
#include "airhunt/perception/depth_scan.hpp"

namespace airhunt::mission {

/// Which executor drives the pathways (DESIGN.md §4).
enum class ExecutorKind { kSim, kRealTime };

/// The mission's own settings.
struct MissionOptions {
  double success_radius_m = 5.0;    ///< paper §VI-A: stop within 5 m of the target
  int max_vlm_queries = 50;         ///< paper §VI: at most 50 VLM queries per episode
  /// Simulated-time limit [s]. The paper gives none; 600 s of flight at 2 m/s covers 1.2 km,
  /// more than any start-target distance the spawner picks (<= 150 m) needs.
  double sim_time_limit_s = 600.0;
  ExecutorKind executor = ExecutorKind::kSim;
  double planning_rate_hz = 10.0;   ///< planning pathway tick (DESIGN.md §4)
  /// Initialisation: rotate this much in place before searching (paper §III-B: 360°).
  double initial_rotation_rad = 6.283185307179586;
  /// Initialisation: climb straight up to this altitude before the rotation, so the first look
  /// around sees over what hides the ground from the start's height [m]; 0 = rotate where it
  /// starts (the default). Ours (session 14): not in the paper.
  double initial_climb_to_m = 0.0;
  /// The drone has "stopped" when slower than this [m/s] (success is tested on a stop).
  double stop_speed_m_s = 0.1;
  /// Navigation goal: a viewpoint this far from the verified object's centre [m], well inside
  /// the success radius so tracking error cannot spoil a success.
  double goal_standoff_m = 2.5;
  /// The navigation goal beside the verified object may come down to this altitude [m] (in known
  /// free space only), below the exploration band (exploration.min_goal_altitude_m, 3 m): the
  /// cameras look level with ±30° vertical field of view, so from 3 m a ground object within the
  /// 5 m success radius is below the image, and the confirmation's close frame could not show it.
  double approach_min_altitude_m = 1.5;
  /// Sequential mode: the drone hovers while any VLM query is in flight.
  /// Naive-async mode: an answer turns into a straight move of this length [m] along the
  /// best-valued keyframe's viewing direction, from the pose the keyframe was taken at.
  double naive_async_step_m = 12.0;
  /// rec-task2: a raw frame goes to the VLM this often [s].
  double rec_task2_period_s = 5.0;
  /// Confirmation on arrival: OUR ADDITION to the paper's pipeline, which stops at the first
  /// "found". When the drone holds at the viewpoint beside the verified object, one more Task 2 on
  /// a close frame must agree before the mission declares success; a "no" rejects the object
  /// (never verified again) and the search resumes (ReasoningPathway::RequestConfirmation). The
  /// query counts against max_vlm_queries. false = the paper's behaviour.
  bool confirm_on_arrival = true;
  /// The confirmation's close frame is taken from a viewpoint at most this far from the object
  /// [m] from which the level cameras see it (it may lie outside the success radius: a ground
  /// object is below the ±30° view from most points within 5 m and 3 m up); without one, from
  /// where the drone stops inside the radius.
  double confirm_view_distance_m = 7.5;
  /// Seeking that viewpoint ends after this long [s] (it may be unreachable or keep moving
  /// as the map grows); the close frame is then taken where the drone stops inside the radius.
  double confirm_view_max_time_s = 30.0;
  /// Navigating toward a verified object whose surroundings are still unknown: waypoints along an
  /// optimistic path at most this far ahead [m] (about the LiDAR's 10 m range: what lies beyond
  /// is unknown anyway, and the next waypoint is chosen as the map fills in).
  double nav_lookahead_m = 10.0;
  /// Trajectory samples kept in the result (every this many seconds).
  double trajectory_sample_s = 0.5;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, MissionOptions& o);

/// The maps of the planning pathway (and the value map, the pathways' meeting point).
struct MapOptions {
  map::OccupancyOptions occupancy;
  map::EsdfOptions esdf;
  map::ValueMapOptions value;
  /// The cameras' depth in the occupancy map besides the LiDAR (the authors' release; off = the paper).
  perception::DepthScanOptions depth_cameras;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, MapOptions& o);

/// Which VLM answers, and the dispatcher in front of it.
struct VlmOptions {
  /// "simulated" (in-process, deterministic latency model) or "openai" (an OpenAI-compatible
  /// server; needs the real-time executor, since its answers take real seconds).
  std::string backend = "simulated";
  reasoning::DispatcherOptions dispatcher;
  reasoning::OpenAiClientOptions openai;
  [[nodiscard]] std::string Validate() const;
};
/// `after_dispatcher` visits the fields a caller adds to the section (the simulator harness: the
/// simulated VLM's), so the YAML layout and the config hash stay those of one `vlm:` section.
void VisitFields(FieldVisitor& v, VlmOptions& o, const ExtraFields& after_dispatcher);
inline void VisitFields(FieldVisitor& v, VlmOptions& o) { VisitFields(v, o, {}); }

/// Everything the mission core needs, whatever feeds it (the simulator harness adds its world,
/// sensors and simulated VLM/detector in harness::EpisodeConfig; the ROS node reads this alone).
/// The vehicle's radius and limits and the cameras' field of view come with MissionSetup
/// (mission.hpp): they describe the vehicle, not the mission, and the module Options fields they
/// set have no keys here (RetireDerivedKeys).
struct MissionCoreConfig {
  MapOptions maps;
  ExplorationSettings exploration;
  planning::TrajectoryPlannerOptions trajectory;
  planning::ReplanMonitorOptions replan;
  ReasoningOptions perception;
  VlmOptions vlm;
  MissionOptions mission;

  /// The mission defaults (see the file comment); differs from a value-initialised config.
  MissionCoreConfig();
  /// "" when valid, else "section.field = value: why".
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, MissionCoreConfig& o);

/// Retires (FieldVisitor::Retire) the keys of the module Options inside the mission config that
/// the mission sets itself (EffectiveConfig in mission.hpp: the vehicle's radius and limits, the
/// method's tour strategy, the dispatcher's budget) and the keys that were removed for having no
/// effect. Reading one is an error naming what replaces it. Call at the config's top level.
void RetireDerivedKeys(FieldVisitor& v);

/// Reads a YAML file over the defaults; unknown keys and bad values are errors naming the key and
/// line; Validate() failures are kInvalidArgument.
[[nodiscard]] Result<MissionCoreConfig> LoadMissionCoreConfig(const std::string& path);

}  // namespace airhunt::mission
