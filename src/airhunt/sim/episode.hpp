#pragma once
/// @file
/// Ground-truth helpers for episodes: where the target is, how far the drone is from it, and a
/// collision-free start pose at a chosen distance from it.

#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/core/status.hpp"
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

/// A start pose: inside the flight volume, above open ground (not a roof, tree or water),
/// `clearance_m` from any geometry, at a horizontal distance in [min, max] from the target,
/// heading random. Errors: kInfeasible when no pose is found in max_attempts; invalid options.
[[nodiscard]] Result<PoseYaw> FindSpawnPose(const world::Scene& scene, const world::RayCaster& caster,
                                            const world::SceneObject& target, const SpawnOptions& options, Rng& rng);

}  // namespace airhunt::sim
