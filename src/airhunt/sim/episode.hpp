#pragma once
/// @file
/// Ground-truth helpers for episodes: where the target is, how far the drone is from it, and a
/// collision-free start pose at a chosen distance from it.

#include <functional>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::sim {

/// Distance from a point to the target's bounding box (0 inside). The success test "stops
/// within 5 m of the target" uses this, so large targets (buses, pools) are fair.
[[nodiscard]] double DistanceToObject(const Vec3d& p_W, const world::SceneObject& object);

struct SpawnOptions {
  double altitude_m = 2.5;                 ///< height above the ground surface below the spawn
  double min_distance_to_target_m = 40.0;  ///< not given in the paper; far enough to need search
  double max_distance_to_target_m = 150.0;
  double clearance_m = 2.0;                ///< free radius around the spawn point
  int max_attempts = 2000;
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, SpawnOptions& o);

/// Decides whether a candidate start pose is acceptable beyond the geometric rules (e.g. the
/// benchmark's "target hidden from the start"); empty = every geometric candidate is.
using SpawnFilter = std::function<bool(const PoseYaw&)>;

/// A start pose: inside the flight volume, above open ground (not a roof, tree or water),
/// `clearance_m` from any geometry, at a horizontal distance in [min, max] from the target,
/// heading random, and accepted by `accept` when given. Errors: kInfeasible when no pose is found
/// in max_attempts; invalid options.
[[nodiscard]] Result<PoseYaw> FindSpawnPose(const world::Scene& scene, const world::RayCaster& caster,
                                            const world::SceneObject& target, const SpawnOptions& options, Rng& rng,
                                            const SpawnFilter& accept = {});

/// How the initial in-place rotation is seen by the cameras.
struct RotationViewOptions {
  double rotation_rad = 2.0 * kPi;  ///< how far the drone turns (MissionOptions::initial_rotation_rad)
  double yaw_step_rad = 0.2;        ///< yaw between rendered rig poses (finer than 0.9 rad/s at 2 Hz)
  /// Stop at the first frame whose probability reaches this (the caller only needs to know that
  /// the threshold is crossed); > 1 = look at every frame.
  double stop_at_probability = 2.0;
};

/// The highest probability with which the simulated detector would detect object `target` in
/// any camera frame of the initial rotation at `start` (every rig pose from start.yaw_rad on, in
/// steps of yaw_step_rad, through rotation_rad). The benchmark's paper regime keeps only starts
/// where this stays below 1 %: the target is not seen from the start, so the search has to find
/// it. Frames whose view frustum misses the target's box cannot show it and are not rendered;
/// the rest are rendered and judged by the detector's own model (SimulatedDetector::InstanceProbability).
[[nodiscard]] double MaxDetectionProbabilityDuringRotation(const world::RayCaster& caster, const PoseYaw& start,
                                                           const std::array<CameraMount, 3>& rig,
                                                           const SimulatedDetector& detector,
                                                           const world::SceneObject& target,
                                                           const RotationViewOptions& options = {});

}  // namespace airhunt::sim
