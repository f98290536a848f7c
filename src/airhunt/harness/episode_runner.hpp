#pragma once
/// @file
/// One episode end to end (paper §III-B, DESIGN.md §3-§4): a world, a start pose, an instruction,
/// a method; the two pathways run under an executor until the drone stops near an object, collides,
/// runs out of VLM queries or of simulated time. The result carries the paper's metrics.
///
/// RunEpisode is the simulator harness: world, target, spawn, ground truth, physics, LiDAR,
/// cameras, the simulated VLM and detector, metrics. It feeds the mission core (mission::Mission,
/// which knows nothing of the simulator) the way a robot would, under an executor, and flies the
/// simulated drone from the mission's setpoints.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/harness/episode_config.hpp"
#include "airhunt/mission/event_sink.hpp"
#include "airhunt/mission/method_profile.hpp"
#include "airhunt/mission/state_machine.hpp"
#include "airhunt/planning/exploration_planner.hpp"
#include "airhunt/sim/metrics.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::harness {

using mission::EpisodeEvent;
using mission::Method;
using mission::MethodName;

class EpisodeObserver;  // episode_observer.hpp

/// Why an episode ended (paper §VI failure analysis): the simulator's metric type, so the harness,
/// the benchmark store and the report share one enum and one set of names. kMaxSteps also covers
/// "the planner gave up: nowhere left to go".
using FailureReason = sim::FailureReason;
using sim::FailureReasonName;

/// What to run.
struct EpisodeSpec {
  std::string family = "downtown";  ///< world family (world::FamilyNames())
  std::uint64_t world_seed = 1;
  /// "" → generated from the target object. When set without target_id, the target is the
  /// scene's object the instruction describes (kInvalidArgument when none matches).
  std::string instruction;
  /// Target object instance id; nullopt → picked from the world's objects by run_seed.
  std::optional<std::uint32_t> target_id;
  /// Start pose; nullopt → sim::FindSpawnPose with run_seed.
  std::optional<PoseYaw> start_W;
  Method method = Method::kAirHunt;
  std::uint64_t run_seed = 1;  ///< VLM noise, detector noise, spawn, target pick
};

/// One sample of the flown trajectory.
struct TrajectorySample {
  double t_s = 0.0;
  PoseYaw pose_W;
  double speed_mps = 0.0;
};

/// How informative the value map and the tours were (issue 21: measure the signal, not only the
/// outcome). Ground truth is used only here, after the fact: nothing of it reaches the mission.
struct ValueSignal {
  /// Voxels within this distance of the target's box are "the target's surroundings" [m].
  static constexpr double kTargetRadiusM = 10.0;
  /// AUROC of the values at the target's surroundings against every other observed voxel
  /// (map::RankRegion), right after the first Task-1 answer was fused (what the initial rotation's
  /// keyframes told) and at the end; nullopt when no voxel of the surroundings was observed.
  std::optional<double> auroc_first;
  std::optional<double> auroc_end;
  /// The direction the map points to: the AUROC of the voxels whose bearing from the start (in
  /// x/y) lies within kBearingHalfAngleDeg of the target's bearing against all others, at
  /// kInitTimeS (the initial rotation's answers fused: does the map point the right way before
  /// the search has seen the target's surroundings?) and at the end. The target's own
  /// surroundings are far from the start in the paper suite and rarely observed that early, so
  /// auroc_first often cannot be taken; this can.
  static constexpr double kInitTimeS = 30.0;
  static constexpr double kBearingHalfAngleDeg = 30.0;
  std::optional<double> bearing_auroc_init;
  std::optional<double> bearing_auroc_end;
  double first_t_s = -1.0;        ///< when auroc_first was taken (-1: never)
  std::int64_t target_voxels_first = 0;
  std::int64_t target_voxels_end = 0;
  int plans = 0;                  ///< exploration plans with at least one cluster
  /// Share of those plans whose cluster values differ by more than rho, i.e. in which SGCP's
  /// value-gap precedence constrains the tour (for every method: what SGCP would have had).
  double precedence_share = 0.0;
  double value_spread_median = 0.0;  ///< median over plans of max - min of the clusters' values
  double value_std_median = 0.0;     ///< median over plans of their standard deviation
  /// Task 1 answers that came from ground truth (diagnostics.oracle_value); 0 in every real run.
  int oracle_value_answers = 0;
};
[[nodiscard]] nlohmann::json ToJson(const ValueSignal& signal);

/// The outcome and the metrics of one episode.
struct EpisodeResult {
  bool success = false;
  bool oracle_success = false;   ///< came within the success radius of the target at some time
  double spl = 0.0;              ///< success * shortest / max(path, shortest)
  double dtg_m = 0.0;            ///< distance to the target (its bounds) at the end
  double flight_time_s = 0.0;    ///< take-off to stop, VLM waits included (FT)
  double path_length_m = 0.0;
  double shortest_path_m = 0.0;  ///< start to within success radius of the target
  /// How shortest_path_m was obtained: "ground_truth" (collision-free search on the scene) or
  /// "straight_line" (a lower bound: the straight distance minus the success radius).
  std::string shortest_path_source = "straight_line";
  int vlm_queries = 0;
  /// The dispatcher's failed queries by kind (each also counted in vlm_queries).
  reasoning::VlmErrorCounts vlm_errors;
  /// The fallback when the VLM failed (ReasoningOptions::vlm_failures_to_fall_back; result.json
  /// "vlm_fallback", written only when one happened): the time Task 0 gave way to the
  /// instruction's own words and those words, and the simulated seconds a method that hovers
  /// while a query is pending kept flying because the VLM was failing.
  struct VlmFallback {
    std::optional<double> task0_t_s;
    std::vector<std::string> categories;
    double flew_while_failing_s = 0.0;
    [[nodiscard]] bool happened() const { return task0_t_s.has_value() || flew_while_failing_s > 0.0; }
  };
  VlmFallback vlm_fallback;
  FailureReason failure = FailureReason::kTimeout;
  double sim_time_s = 0.0;
  double sim_speed = 0.0;        ///< simulated seconds per wall second
  double wall_time_s = 0.0;      ///< episode loop only (world generation excluded)
  /// Medians per update [ms]: value_map, frontier_viewpoint (clusters + viewpoints, the paper's
  /// "Front.+VP."), global_tour, local_refinement, trajectory (the paper's computation-time
  /// table), and frontier_detection (the frontier tracker's per-LiDAR-scan update, not in the paper).
  std::map<std::string, double> timing_ms;
  /// Total wall time per component [s] (lidar, cameras, integration, planning, ...): where the
  /// episode's time went.
  std::map<std::string, double> wall_breakdown_s;
  ValueSignal value_signal;
  std::string instruction;
  std::uint32_t target_id = 0;
  std::string target_description;
  std::optional<std::uint32_t> verified_object_id;  ///< the object the mission navigated to
  PoseYaw start_W;
  std::vector<TrajectorySample> trajectory;
  std::string method;
  std::string family;
  std::uint64_t world_seed = 0;
  std::uint64_t run_seed = 0;
  std::string message;           ///< what ended the episode, for people
};
/// Every field above (trajectory as [[t, x, y, z, yaw], ...]).
[[nodiscard]] nlohmann::json ToJson(const EpisodeResult& result);

/// Observers of a running episode (EpisodeEvent: event_sink.hpp). The replay writer plugs into on_event.
struct RunHooks {
  /// Called for every event (in simulated-time order); may be empty.
  std::function<void(const EpisodeEvent&)> on_event;
  /// Typed observer (episode_observer.hpp; the replay recorder), called in simulated-time order;
  /// may be null. It must outlive the call.
  EpisodeObserver* observer = nullptr;
  /// Called after every exploration plan (sim time, the plan); may be empty.
  std::function<void(double t_s, const planning::ExplorationPlan& plan)> on_plan;
  /// Called about once per simulated second with (sim time, limit); may be empty.
  std::function<void(double t_s, double limit_s)> progress;
  /// A scene (and its caster) generated earlier for this spec's family and seed: reused instead
  /// of generating the world again. Both or neither; they must outlive the call.
  const world::Scene* cached_scene = nullptr;
  const world::RayCaster* cached_caster = nullptr;
  /// Wall clock for sim_speed and timings; nullptr → an internal SteadyClock.
  const Clock* wall_clock = nullptr;
  /// Real-time executor only: the VLM back end to use instead of the configured one (tests).
  std::function<std::unique_ptr<reasoning::VlmBackend>()> make_backend;
};

/// The simulator's side of an episode before it flies: the world (generated, or the cached one),
/// the target, the instruction, the start pose, and the result's fields known so far (target,
/// start, shortest path for SPL). RunEpisode and the ROS simulator bridge both start here.
struct PreparedEpisode {
  std::unique_ptr<world::Scene> own_scene;  ///< null when a cached scene is used
  std::unique_ptr<world::RayCaster> own_caster;
  const world::Scene* scene = nullptr;
  const world::RayCaster* caster = nullptr;
  const world::SceneObject* target = nullptr;
  std::string instruction;
  PoseYaw start_W;
  EpisodeResult result;
};
/// `config.world` must already name the spec's family and seed. Errors as RunEpisode's.
[[nodiscard]] Result<PreparedEpisode> PrepareEpisode(const EpisodeSpec& spec, const EpisodeConfig& config,
                                                     const world::Scene* cached_scene = nullptr,
                                                     const world::RayCaster* cached_caster = nullptr);

/// The paper's metrics of a flown episode (sim::ComputeMetrics): success, OSR, SPL, DTG, path
/// length and failure into `*result`, whose flight_time_s and shortest_path_m are set.
[[nodiscard]] Status ScoreEpisode(const world::SceneObject& target, std::vector<Vec3d> flown_W, mission::Ending ending,
                                  double success_radius_m, EpisodeResult* result);

/// Runs one episode. Errors: kInvalidArgument (bad config, unknown family, no such target,
/// instruction matching no object), kInfeasible (no start pose). A failed mission is not an
/// error: it is a result with success == false and the failure reason.
[[nodiscard]] Result<EpisodeResult> RunEpisode(const EpisodeSpec& spec, const EpisodeConfig& config,
                                               const RunHooks& hooks = {});

}  // namespace airhunt::harness
