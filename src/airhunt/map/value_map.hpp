#pragma once
/// @file
/// The 3D value map of paper §IV-C: two channels per voxel, semantic value v in [0, 1] and
/// confidence c in [0, 1], on the same voxel grid (keys) as the occupancy map.
///
/// An update (one Task-1 answer v_i for one keyframe) touches every voxel whose centre lies in
/// the keyframe camera's view frustum at Euclidean distance d < d_max from the camera centre
/// (the paper: d_k = ||x_k - p_t||_2) and is not occluded by an occupied voxel, with
///   c     = max(0, 1 - d / d_max)
///   v_new = (c_old v_old + c v_i) / (c_old + c)
///   c_new = (c_old^2 + c^2) / (c_old + c).
/// Voxels with c == 0 (d >= d_max) are skipped, so c > 0 and the denominators are > 0 for every
/// voxel written: no division by zero can happen. A never-observed voxel has c_old = 0, so its
/// first update gives v = v_i, c = c.
///
/// Occlusion, one of two sources (ValueMapOptions::occlusion):
///  - occupancy: a coarse grid of rays through the image is cast against the occupancy map; a
///    voxel counts as visible when its distance is at most the distance at which its grid cell's
///    ray entered the first occupied voxel, plus a margin (so the surface voxel itself is
///    included). The occupancy map knows only what the 10 m LiDAR has seen, so beyond that
///    nothing occludes.
///  - depth: the keyframe's own depth image is the z-buffer: a voxel is visible when its centre's
///    depth along the optical axis is at most the depth of the pixel it projects to plus the
///    margin (pixels without depth, sky, hide nothing). Exact out to the camera's range, and no
///    ray is cast, so value can reach as far as the cameras see at little cost.
///
/// Value voxels may be coarser than the occupancy voxels (ValueMapOptions::voxel_factor): keys
/// passed to At() and Reader::At() are occupancy-grid keys (geometry()), the voxel they fall in
/// is read; ForEachObserved visits the stored voxels with keys of storage_geometry().

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/block_hash_map.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

enum class ValueOcclusion { kOccupancy, kDepth };

struct ValueMapOptions {
  /// Value voxel edge in occupancy voxels: 1, 2, 4 or 8 (1 = the occupancy grid itself). The
  /// frustum holds (d_max / edge)^3 voxels, so long range needs coarse voxels.
  int voxel_factor = 1;
  /// What hides voxels from a keyframe (see the file comment).
  ValueOcclusion occlusion = ValueOcclusion::kOccupancy;
  /// Occlusion grid: rays cast across the image (columns x rows). 48 x 32 over 90 deg x 60 deg
  /// is ~1.9 deg per ray: one 0.4 m voxel at 12 m.
  int occlusion_rays_x = 48;
  int occlusion_rays_y = 32;
  /// A voxel at most this many voxel edges beyond its ray's first occupied-voxel entry is still
  /// visible (1: the occupied surface voxel is updated, the voxels behind it are not).
  double occlusion_margin_voxels = 1.0;
  /// Whether voxels the occupancy map has never observed get values. True: a keyframe's image
  /// shows regions the LiDAR has not mapped yet, and frontier voxels border exactly those.
  bool update_unknown_voxels = true;
  /// Value reported for voxels never observed (confidence 0). It never enters the fusion: a
  /// first observation overwrites it (c_old = 0).
  double unobserved_value = 0.0;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ValueMapOptions& o);

/// One Task-1 answer to fuse.
struct ValueObservation {
  Iso3d X_WC = Iso3d::Identity();  ///< keyframe camera pose (camera.hpp gives the axes)
  PinholeCamera camera;
  double value = 0.0;              ///< v_i in [0, 1]
  double d_max_m = 10.0;           ///< maximum sensing range (paper: d_max)
  /// The keyframe's z-depth image (camera.width x camera.height, row-major, 0 = no depth), needed
  /// when ValueMapOptions::occlusion is kDepth; must outlive the call.
  std::span<const float> depth_m;
};

struct ValueUpdateResult {
  Status status;            ///< invalid_argument for a bad observation or resolution mismatch
  int voxels_updated = 0;
  int voxels_occluded = 0;  ///< in the frustum and range but behind an occupied voxel
  int occlusion_rays = 0;
  double duration_s = 0.0;  ///< 0 when no clock was given
};

struct ValueVoxel {
  float value = 0.0f;
  float confidence = 0.0f;  ///< 0 = never observed
};

class ValueMap {
  struct ValueBlock {
    std::array<ValueVoxel, kBlockVoxels> voxels;
  };

 public:
  /// Throws std::invalid_argument when `options` are invalid or the resolution is not in
  /// [0.01, 10] m. `resolution_m` is the occupancy map's (the key grid); value voxels are
  /// options.voxel_factor times larger.
  ValueMap(const ValueMapOptions& options, double resolution_m);
  ValueMap(const ValueMap&) = delete;
  ValueMap& operator=(const ValueMap&) = delete;

  /// Fuses one observation; `occupancy` (same resolution) provides occlusion.
  ValueUpdateResult Update(const ValueObservation& obs, const OccupancyMap& occupancy, const Clock* clock = nullptr);

  /// Stored channels; {unobserved_value, 0} for never-observed voxels.
  [[nodiscard]] ValueVoxel At(const VoxelKey& k) const;
  /// At() through a one-block cache, for spatially coherent reads (a cluster's voxels, a region
  /// growing's neighbours). Valid until the map's next Update().
  class Reader {
   public:
    explicit Reader(const ValueMap& map) : map_(&map), blocks_(map.blocks_) {}
    [[nodiscard]] ValueVoxel At(const VoxelKey& k) {
      const VoxelKey s = map_->StorageKey(k);
      return map_->Stored(blocks_.Find(BlockOf(s)), s);
    }

   private:
    const ValueMap* map_;
    BlockHashMap<ValueBlock>::Cursor blocks_;
  };

  /// Counts the Update() calls that changed at least one voxel: while it stays the same, every
  /// At() answers the same.
  [[nodiscard]] std::uint64_t update_counter() const { return update_counter_; }
  [[nodiscard]] double Value(const Vec3d& p_W) const { return At(geometry_.KeyOf(p_W)).value; }
  [[nodiscard]] double Confidence(const Vec3d& p_W) const { return At(geometry_.KeyOf(p_W)).confidence; }

  /// Calls fn(const VoxelKey&, const ValueVoxel&) for every observed voxel (confidence > 0), in
  /// block creation order (the replay log snapshots the map this way).
  template <class Fn>
  void ForEachObserved(Fn&& fn) const {
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const ValueBlock& block = blocks_.BlockAt(b);
      for (int i = 0; i < kBlockVoxels; ++i) {
        if (block.voxels[static_cast<std::size_t>(i)].confidence > 0.0f) {
          fn(VoxelOf(blocks_.KeyAt(b), i), block.voxels[static_cast<std::size_t>(i)]);
        }
      }
    }
  }

  /// The key grid (the occupancy map's): what At() takes.
  [[nodiscard]] const VoxelGeometry& geometry() const { return geometry_; }
  /// The stored voxels' grid (voxel_factor times coarser): what ForEachObserved() yields.
  [[nodiscard]] const VoxelGeometry& storage_geometry() const { return storage_; }
  [[nodiscard]] std::size_t NumBlocks() const { return blocks_.size(); }
  [[nodiscard]] std::size_t MemoryBytes() const { return sizeof(*this) + blocks_.MemoryBytes(); }
  [[nodiscard]] const ValueMapOptions& options() const { return options_; }

 private:
  // The stored voxel a key-grid voxel falls in (floor division by voxel_factor).
  [[nodiscard]] VoxelKey StorageKey(const VoxelKey& k) const {
    return {k.x >> factor_log2_, k.y >> factor_log2_, k.z >> factor_log2_};
  }
  // The stored voxel `k` of `block` (nullptr: never created), unobserved voxels as unobserved_value.
  [[nodiscard]] ValueVoxel Stored(const ValueBlock* block, const VoxelKey& k) const {
    if (block == nullptr) return {static_cast<float>(options_.unobserved_value), 0.0f};
    ValueVoxel v = block->voxels[static_cast<std::size_t>(LocalIndex(k))];
    if (v.confidence == 0.0f) v.value = static_cast<float>(options_.unobserved_value);
    return v;
  }

  ValueMapOptions options_;
  VoxelGeometry geometry_;
  int factor_log2_ = 0;
  VoxelGeometry storage_;
  std::uint64_t update_counter_ = 0;
  BlockHashMap<ValueBlock> blocks_;
  std::vector<float> depth_;  // occlusion grid scratch
};

/// How well the value map singles out a region (the value signal the benchmark reports): the
/// AUROC of the values of observed voxels whose centres lie within `radius_m` of `region` (an
/// axis-aligned box, e.g. the target's) against the values of every other observed voxel, i.e.
/// the probability that a voxel of the region outranks one outside it (ties count half). 0.5 is
/// no signal, 1 a perfect ranking. Values are binned to 1/1024, so the AUROC is exact to ~1e-3.
struct ValueRanking {
  std::optional<double> auroc;  ///< nullopt when either side has no observed voxel
  std::int64_t inside = 0;      ///< observed voxels within radius_m of the region
  std::int64_t outside = 0;
};
[[nodiscard]] ValueRanking RankRegion(const ValueMap& map, const Aabb& region, double radius_m);
/// The same AUROC for any region: the observed voxels whose centres `inside` accepts against
/// all others (RankRegion is RankWhere with "within radius_m of the box").
[[nodiscard]] ValueRanking RankWhere(const ValueMap& map, const std::function<bool(const Vec3d&)>& inside);

}  // namespace airhunt::map
