#pragma once
/// @file
/// A LiDAR scan as the occupancy map consumes it: world-frame points and the sensor origin.

#include <vector>

#include "airhunt/core/geometry.hpp"

namespace airhunt::map {

/// One sweep of a range sensor, already transformed into the world frame W.
///
/// Each point is the end of a ray from `origin_W`. Points no farther than `max_range_m` are
/// returns (the voxel holding the point is a hit, voxels before it misses). Points beyond it are
/// no-return rays: free space up to `max_range_m` along the ray, and no hit (a simulator or driver
/// reports a ray that hit nothing as any point in that direction beyond the range). Non-finite
/// points and points at the origin are skipped and counted.
struct Scan {
  Vec3f origin_W = Vec3f::Zero();
  std::vector<Vec3f> points_W;
  float max_range_m = 10.0f;
};

}  // namespace airhunt::map
