#pragma once
/// @file
/// A local Euclidean signed distance field in a box around the drone, for trajectory
/// optimisation (DESIGN.md §5, in the manner of FIESTA/FUEL's local ESDF).
///
/// Exact Euclidean distance transform by Felzenszwalb & Huttenlocher ("Distance Transforms of
/// Sampled Functions", 2012): one 1D lower-envelope pass per axis. Signed: for a free voxel the
/// distance between its centre and the nearest occupied voxel centre minus half a voxel; for an
/// occupied voxel minus (the distance to the nearest free voxel centre minus half a voxel). The
/// half-voxel shift puts the zero crossing on the faces between free and occupied voxels (+r/2
/// just outside, -r/2 just inside), so interpolated distances and gradients are continuous across
/// the surface. Obstacles outside the box are not seen (the box must be larger than the planning
/// horizon); values are clamped to +-max_distance_m.

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/voxel_key.hpp"

namespace airhunt::map {

struct EsdfOptions {
  /// Box edge lengths [m]. 20 x 20 x 8 m: 5 s of flight at 2 m/s ahead in any direction, and
  /// the altitude band the drone plans in.
  double box_size_x_m = 20.0;
  double box_size_y_m = 20.0;
  double box_size_z_m = 8.0;
  /// The box is re-centred on the drone only when the drone is farther than this from the box
  /// centre on some axis: small moves then cost nothing when the map did not change.
  double recenter_threshold_m = 1.0;
  /// Treat unknown voxels as obstacles (conservative) instead of free (optimistic, FUEL's choice
  /// for exploration: unknown space is where the drone is going).
  bool unknown_is_occupied = false;
  /// Distances are clamped to [-max_distance_m, max_distance_m].
  double max_distance_m = 10.0;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, EsdfOptions& o);

struct EsdfUpdateResult {
  Status status;
  bool recomputed = false;  ///< false: box and map unchanged since the last update
  bool box_moved = false;
  int changed_blocks_in_box = 0;
  double duration_s = 0.0;  ///< 0 when no clock was given
};

/// Distance and its gradient at a point (trilinear interpolation of voxel-centre values).
struct EsdfSample {
  double distance_m = 0.0;
  Vec3d gradient = Vec3d::Zero();  ///< d distance / d p, ~unit length away from obstacles
  bool in_box = false;             ///< false: outside the box; distance_m = max_distance_m
};

class LocalEsdf {
 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit LocalEsdf(const EsdfOptions& options);
  LocalEsdf(const LocalEsdf&) = delete;
  LocalEsdf& operator=(const LocalEsdf&) = delete;

  /// Re-centres the box on p_drone_W if needed and recomputes the field when the box moved or
  /// a block inside it changed since the last update (the map's change log tells). Always the
  /// same map object.
  EsdfUpdateResult Update(const OccupancyMap& map, const Vec3d& p_drone_W, const Clock* clock = nullptr);

  /// Interpolated distance and gradient. Requires a successful Update().
  [[nodiscard]] EsdfSample Evaluate(const Vec3d& p_W) const;
  [[nodiscard]] double Distance(const Vec3d& p_W) const { return Evaluate(p_W).distance_m; }
  /// The stored value at a voxel centre; max_distance_m outside the box.
  [[nodiscard]] double VoxelDistance(const VoxelKey& k) const;

  /// Keys of the box's lowest voxel and its size in voxels.
  [[nodiscard]] const VoxelKey& box_origin() const { return origin_; }
  [[nodiscard]] const Index3& box_dims() const { return dims_; }
  /// The box in metres (voxel faces).
  [[nodiscard]] Aabb Box() const;
  [[nodiscard]] bool InBox(const VoxelKey& k) const {
    return k.x >= origin_.x && k.y >= origin_.y && k.z >= origin_.z && k.x < origin_.x + dims_.x &&
           k.y < origin_.y + dims_.y && k.z < origin_.z + dims_.z;
  }
  [[nodiscard]] const EsdfOptions& options() const { return options_; }

 private:
  void Recompute(const OccupancyMap& map);
  [[nodiscard]] std::size_t Linear(int x, int y, int z) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(dims_.x) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims_.y) * static_cast<std::size_t>(z));
  }

  EsdfOptions options_;
  double resolution_m_ = 0.0;
  bool valid_ = false;
  std::uint64_t map_update_ = 0;
  VoxelKey origin_;
  Index3 dims_;
  std::vector<std::uint8_t> occupied_;
  std::vector<float> pos_;  // squared distance (voxels^2) to the nearest occupied centre
  std::vector<float> neg_;  // squared distance to the nearest free centre
  std::vector<float> distance_;
  // 1D transform scratch.
  std::vector<float> batch_;
  std::vector<Index3> deep_;  // occupied voxels with no free 6-neighbour
  std::vector<float> line_out_;
  std::vector<int> hull_v_;
  std::vector<float> hull_z_;
};

}  // namespace airhunt::map
