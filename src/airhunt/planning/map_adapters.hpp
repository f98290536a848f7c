#pragma once
/// @file
/// Adapters from the map module's occupancy map and local ESDF to the two small views that
/// trajectory planning uses (map_interfaces.hpp). They hold references: the map must outlive them.

#include "airhunt/core/geometry.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/planning/map_interfaces.hpp"

namespace airhunt::planning {

/// The occupancy map inflated by the drone radius, as the A* front end sees it.
///
/// IsFree(p): the voxel at p is observed free and no occupied voxel lies within `drone_radius_m`.
/// IsKnown(p): the voxel at p is observed, or the drone ball at p touches an occupied voxel — a
/// point next to a known obstacle is known to be blocked even when its own voxel was never seen,
/// so an "unknown is free" search policy cannot cut corners around observed obstacles.
class OccupancyMapView final : public OccupancyQuery {
 public:
  /// Throws std::invalid_argument for a negative radius or an empty `bounds_W`.
  OccupancyMapView(const map::OccupancyMap& map, double drone_radius_m, const Aabb& bounds_W);

  [[nodiscard]] bool IsFree(const Vec3d& p_W) const override;
  [[nodiscard]] bool IsKnown(const Vec3d& p_W) const override;
  [[nodiscard]] Aabb Bounds() const override { return bounds_W_; }
  [[nodiscard]] double drone_radius_m() const { return drone_radius_m_; }

 private:
  const map::OccupancyMap* map_;
  double drone_radius_m_;
  Aabb bounds_W_;
};

/// The local ESDF as a DistanceField. Outside the ESDF's box the distance is the ESDF's
/// `max_distance_m` with zero gradient: the optimiser sees no obstacle there, and the final
/// trajectory check against the occupancy map remains the safety authority.
class EsdfDistanceField final : public DistanceField {
 public:
  explicit EsdfDistanceField(const map::LocalEsdf& esdf) : esdf_(&esdf) {}
  [[nodiscard]] double Distance(const Vec3d& p_W, Vec3d* gradient) const override;

 private:
  const map::LocalEsdf* esdf_;
};

}  // namespace airhunt::planning
