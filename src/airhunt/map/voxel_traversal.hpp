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
namespace internal {
/// One axis of the walk (kept in named locals, not an array indexed by the axis, so the walk
/// state stays in registers).
struct TraversalAxis {
  std::int32_t c;       // current voxel coordinate
  std::int32_t step;    // -1, 0, +1
  std::int32_t left;    // steps still to take on this axis
  double t_max;         // segment fraction at which the next step on this axis happens
  double t_delta;       // fraction per voxel on this axis
};
inline TraversalAxis MakeTraversalAxis(double a, double b) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  TraversalAxis ax{static_cast<std::int32_t>(std::floor(a)), 0, 0, kInf, kInf};
  const auto end = static_cast<std::int32_t>(std::floor(b));
  const double d = b - a;
  if (end > ax.c) {
    ax.step = 1;
    ax.left = end - ax.c;
    ax.t_delta = 1.0 / d;
    ax.t_max = (ax.c + 1.0 - a) * ax.t_delta;
  } else if (end < ax.c) {
    ax.step = -1;
    ax.left = ax.c - end;
    ax.t_delta = -1.0 / d;
    ax.t_max = (a - ax.c) * ax.t_delta;
  }
  return ax;
}
}  // namespace internal

template <class Visit>
bool TraverseSegment(const Vec3d& a, const Vec3d& b, bool include_end, Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  internal::TraversalAxis x = internal::MakeTraversalAxis(a.x(), b.x());
  internal::TraversalAxis y = internal::MakeTraversalAxis(a.y(), b.y());
  internal::TraversalAxis z = internal::MakeTraversalAxis(a.z(), b.z());
  std::int64_t total = std::int64_t{x.left} + y.left + z.left;
  double t = 0.0;
  const auto advance = [&t, kInf](internal::TraversalAxis& ax) {
    t = ax.t_max;
    ax.c += ax.step;
    ax.t_max = --ax.left == 0 ? kInf : ax.t_max + ax.t_delta;
  };
  for (; total > 0; --total) {
    if (!visit(VoxelKey{x.c, y.c, z.c}, t)) return false;
    if (x.t_max < y.t_max) {
      if (x.t_max < z.t_max) {
        advance(x);
      } else {
        advance(z);
      }
    } else if (y.t_max < z.t_max) {
      advance(y);
    } else {
      advance(z);
    }
  }
  if (include_end) return visit(VoxelKey{x.c, y.c, z.c}, t);
  return true;
}

}  // namespace airhunt::map
