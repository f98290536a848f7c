#pragma once
/// @file
/// Collision of the drone's sphere with the scene: exact sphere-triangle test through the ray
/// caster's closest-point query, so thin lamp posts, fence panels and tree trunks count.

#include <cstdint>

#include "airhunt/core/geometry.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::sim {

struct CollisionResult {
  bool collided = false;
  /// Distance from the centre to the nearest surface; +inf when nothing is within the query
  /// radius (radius + margin).
  double clearance_m = std::numeric_limits<double>::infinity();
  Vec3d contact_W = Vec3d::Zero();
  world::Label label = 0;
  std::uint32_t instance = world::kNoInstance;
};

/// Sphere of `radius_m` at `p_W`: collided when any triangle is within the radius. Clearance is
/// reported for anything within radius + `margin_m`.
[[nodiscard]] CollisionResult CheckSphere(const world::RayCaster& caster, const Vec3d& p_W, double radius_m,
                                          double margin_m = 1.0);

/// Sphere swept from a to b, sampled every radius / 2 (so no surface can slip between
/// samples): the first colliding sample, or the clearest miss.
[[nodiscard]] CollisionResult CheckSweep(const world::RayCaster& caster, const Vec3d& a_W, const Vec3d& b_W,
                                         double radius_m);

}  // namespace airhunt::sim
