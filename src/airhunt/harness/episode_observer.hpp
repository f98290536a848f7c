#pragma once
/// @file
/// Typed observer of a simulated episode: the mission's observer (mission/mission_observer.hpp)
/// plus what only the simulator harness knows — the episode's world and target, the drone's pose
/// at every physics step, the ground truth of each detection, and the finished result. The replay
/// recorder (replay::EpisodeRecorder) implements it. Ground truth reaches the replay this way and
/// never passes through the mission.

#include <cstdint>
#include <span>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/mission/mission_observer.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::harness {

struct EpisodeResult;  // episode_runner.hpp

/// What the episode is, known once the target, instruction and start pose are chosen.
struct EpisodeStartInfo {
  std::string family;             ///< world family
  std::uint64_t world_seed = 0;
  double world_size_m = 0.0;      ///< generator size_m (0 = the family default)
  std::string instruction;
  std::string method;             ///< MethodName()
  std::uint64_t run_seed = 0;
  std::uint32_t target_id = 0;    ///< scene instance id of the target
  std::string target_description;
  Aabb target_box;                ///< ground-truth bounds of the target
  PoseYaw start_W;
  double value_resolution_m = 0.0;  ///< voxel edge of the value map
  std::string config_hash;          ///< HashOptions(EpisodeConfig) as hex
  /// The episode's world (valid during the call only): an observer may record its geometry.
  const world::Scene* scene = nullptr;
};

class EpisodeObserver : public mission::MissionObserver {
 public:
  /// Once, before the first simulated step.
  virtual void OnStart(const EpisodeStartInfo& /*info*/) {}
  /// Every physics step (100 Hz): decimation is the observer's job.
  virtual void OnPose(double /*t_s*/, const PoseYaw& /*pose_W*/, const Vec3d& /*velocity_W*/) {}
  /// Every detector call with its output (possibly empty) on `frame`, and the ground truth of each
  /// detection (same order): the scene instance it came from, 0 for a hallucination or look-alike.
  virtual void OnDetections(const perception::CameraFrame& /*frame*/,
                            std::span<const perception::Detection> /*detections*/,
                            std::span<const std::uint32_t> /*instance_ids*/) {}
  /// Once, with the finished result (metrics, failure reason).
  virtual void OnEnd(const EpisodeResult& /*result*/) {}
};

}  // namespace airhunt::harness
