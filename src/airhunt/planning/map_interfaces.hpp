#pragma once
/// @file
/// The two small views of the map that trajectory planning needs. The occupancy map / ESDF of
/// module map/ is adapted to these later; planning never depends on map/ directly, and tests and
/// benchmarks use the analytic implementations in analytic_field.hpp.

#include "airhunt/core/geometry.hpp"

namespace airhunt::planning {

/// Signed Euclidean distance to the nearest obstacle surface (negative inside obstacles), in metres.
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  /// Distance at world point `p_W`; writes the gradient of the distance (unit length where the
  /// field is smooth) into `*gradient` when it is not null.
  [[nodiscard]] virtual double Distance(const Vec3d& p_W, Vec3d* gradient) const = 0;
};

/// Voxel-level occupancy for graph search (the A* front end).
class OccupancyQuery {
 public:
  virtual ~OccupancyQuery() = default;
  /// True when `p_W` is known and a drone centred there keeps its safety radius from every
  /// obstacle (i.e. the map is already inflated by the drone radius).
  [[nodiscard]] virtual bool IsFree(const Vec3d& p_W) const = 0;
  /// True when the map has observed `p_W` (free or occupied).
  [[nodiscard]] virtual bool IsKnown(const Vec3d& p_W) const = 0;
  /// The volume the map covers; search never leaves it.
  [[nodiscard]] virtual Aabb Bounds() const = 0;
};

}  // namespace airhunt::planning
