#pragma once
/// @file
/// Amanatides–Woo voxel traversal ("A Fast Voxel Traversal Algorithm for Ray Tracing", 1987).
///
/// The walk is driven by the integer L1 distance between the start and end voxels: it takes exactly
/// that many face steps and only steps along an axis that still has steps left, so rounding in the
/// t comparisons can never make it overshoot, loop, or miss the end voxel.

#include <cmath>
#include <cstdint>
#include <limits>

#include "airhunt/core/geometry.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

/// Visits the voxels pierced by the segment a -> b, both given in voxel units (metres divided by
/// the resolution), in order: `visit(const VoxelKey& key, double t_entry)` where t_entry in [0, 1]
/// is the fraction of the segment at which the voxel is entered (0 for the start voxel). The start
/// voxel is always visited; the end voxel only when `include_end`. The visitor returns false to
/// stop. Returns false iff the visitor stopped the walk. Requires finite a and b.
template <class Visit>
bool TraverseSegment(const Vec3d& a, const Vec3d& b, bool include_end, Visit&& visit) {
  std::int32_t cur[3];
  int step[3];
  double t_max[3];
  double t_delta[3];
  std::int32_t remaining[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::int64_t total = 0;
  for (int i = 0; i < 3; ++i) {
    cur[i] = static_cast<std::int32_t>(std::floor(a[i]));
    const auto end = static_cast<std::int32_t>(std::floor(b[i]));
    const double d = b[i] - a[i];
    if (end > cur[i]) {
      step[i] = 1;
      remaining[i] = end - cur[i];
      t_delta[i] = 1.0 / d;
      t_max[i] = (cur[i] + 1.0 - a[i]) * t_delta[i];
    } else if (end < cur[i]) {
      step[i] = -1;
      remaining[i] = cur[i] - end;
      t_delta[i] = -1.0 / d;
      t_max[i] = (a[i] - cur[i]) * t_delta[i];
    } else {
      step[i] = 0;
      remaining[i] = 0;
      t_delta[i] = kInf;
      t_max[i] = kInf;
    }
    total += remaining[i];
  }
  double t = 0.0;
  for (std::int64_t n = 0; n < total; ++n) {
    if (!visit(VoxelKey{cur[0], cur[1], cur[2]}, t)) return false;
    int axis = (t_max[0] < t_max[1]) ? 0 : 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    t = t_max[axis];
    cur[axis] += step[axis];
    if (--remaining[axis] == 0) {
      t_max[axis] = kInf;
    } else {
      t_max[axis] += t_delta[axis];
    }
  }
  if (include_end) return visit(VoxelKey{cur[0], cur[1], cur[2]}, t);
  return true;
}

}  // namespace airhunt::map
