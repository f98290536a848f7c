#pragma once
/// @file
/// Visible-voxel sets V(I) for coverage-aware keyframes (paper §IV-A) and their overlap ratio.
///
/// V(I) here is the set of surface voxels the image shows: for a regular grid of rays across the
/// image, the first occupied voxel each ray meets within range (rays that meet nothing — sky, or
/// space the map has not observed — add nothing). Stored as sorted packed keys so that
/// intersections are one linear merge.

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/map/occupancy_map.hpp"

namespace airhunt::map {

struct VisibilityOptions {
  /// Ray grid across the image (columns x rows). 64 x 43 over 90 deg x 60 deg is ~1.4 deg per
  /// ray: adjacent rays land in adjacent 0.4 m voxels at ~16 m.
  int rays_x = 64;
  int rays_y = 43;
  /// Rays stop here [m]. 20 m: beyond it the drone's 10 m LiDAR map is mostly unknown anyway.
  double max_range_m = 20.0;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, VisibilityOptions& o);

/// A set of voxels, as sorted unique PackIndex() keys.
struct VisibilitySet {
  std::vector<std::uint64_t> keys;
  [[nodiscard]] std::size_t size() const { return keys.size(); }
  [[nodiscard]] bool empty() const { return keys.empty(); }
};

struct VisibilityResult {
  Status status;  ///< invalid_argument for a bad camera or pose
  VisibilitySet set;
  int rays_cast = 0;
  int rays_hit = 0;
};

/// V(I) of a camera at X_WC (camera.hpp: +z optical axis) against `map`.
[[nodiscard]] VisibilityResult ComputeVisibility(const OccupancyMap& map, const Iso3d& X_WC, const PinholeCamera& camera,
                                                 const VisibilityOptions& options);

/// V(I) from surface points seen in the image (e.g. its depth image back-projected into W): the
/// set of voxels holding them. Non-finite points are ignored.
[[nodiscard]] VisibilitySet VisibilityFromPoints(const VoxelGeometry& geometry, const std::vector<Vec3f>& points_W);

/// |current ∩ other|, by a linear merge of the sorted keys.
[[nodiscard]] std::size_t IntersectionSize(const VisibilitySet& a, const VisibilitySet& b);

/// The paper's overlap ratio R(I_t, I_i) = |V(I_t) ∩ V(I_i)| / |V(I_t)| (normalised by the
/// *current* frame's set, so it is not symmetric). An empty V(I_t) gives 1: a frame that shows
/// nothing adds no coverage, so it should never become a keyframe.
[[nodiscard]] double OverlapRatio(const VisibilitySet& current, const VisibilitySet& keyframe);

}  // namespace airhunt::map
