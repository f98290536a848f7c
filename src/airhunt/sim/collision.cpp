#include "airhunt/sim/collision.hpp"

#include <algorithm>
#include <cmath>

namespace airhunt::sim {

CollisionResult CheckSphere(const world::RayCaster& caster, const Vec3d& p_W, double radius_m, double margin_m) {
  CollisionResult out;
  const auto c = caster.Closest(p_W.cast<float>(), static_cast<float>(radius_m + std::max(0.0, margin_m)));
  if (!c) return out;
  out.clearance_m = c->distance_m;
  out.contact_W = c->point_W.cast<double>();
  out.label = c->label;
  out.instance = c->instance;
  out.collided = c->distance_m <= radius_m;
  return out;
}

CollisionResult CheckSweep(const world::RayCaster& caster, const Vec3d& a_W, const Vec3d& b_W, double radius_m) {
  const double len = (b_W - a_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * radius_m))));
  CollisionResult best;
  for (int k = 0; k <= steps; ++k) {
    const Vec3d p = a_W + (b_W - a_W) * (static_cast<double>(k) / steps);
    const CollisionResult r = CheckSphere(caster, p, radius_m, 0.0);
    if (r.collided) return r;
    if (r.clearance_m < best.clearance_m) best = r;
  }
  return best;
}

}  // namespace airhunt::sim
