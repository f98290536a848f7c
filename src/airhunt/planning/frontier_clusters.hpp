#pragma once
/// @file
/// Semantic frontier clusters (paper §V-A): frontier voxels grouped breadth-first from a seed c_s,
/// a neighbour c_j joining only when |v(c_j) - v(c_s)| < tau_s; groups smaller than a minimum are
/// not clusters; groups wider than a maximum are split recursively at their centroid across their
/// principal (PCA) axis (FUEL, Zhou et al. 2021).
///
/// Incremental: FrontierClusterer::Update reads FrontierTracker::ChangesSince(the last update it
/// saw). A cluster is *touched* when it lost a frontier voxel or a new frontier voxel lies next to
/// one of its voxels; touched clusters are removed and their voxels, with the new ones, regrown.
/// Untouched clusters keep their id, voxels and viewpoints.
///
/// Value-map changes (a VLM answer re-values voxels without changing any frontier): an Update
/// that finds the value map changed (ValueMap::update_counter) re-reads the value of every
/// clustered voxel (the value map keeps no change log) and refreshes each cluster's mean. A cluster whose voxels no longer satisfy the
/// growth rule against its seed (|v(c) - v(c_s)| >= tau_s), or whose mean drifted by >= tau_s
/// since it was grown, is regrown like a touched one: its voxels may now belong with a neighbour,
/// or split into a high- and a low-value part. Smaller drifts only refresh the mean and the
/// viewpoint gains (from each viewpoint's cached visible-voxel list, without new ray casts).

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/map/voxel_key.hpp"
#include "airhunt/map/voxel_labels.hpp"

namespace airhunt::planning {

/// A candidate observation pose of a cluster.
struct Viewpoint {
  PoseYaw pose_W;
  /// Information gain S(u) = sum of the semantic values of the cluster's frontier voxels inside
  /// the camera FoV and not occluded (paper §V-B).
  double gain = 0;
  /// Indices into FrontierCluster::cells of the voxels counted in `gain` (so value-map changes
  /// refresh the gain without new ray casts).
  std::vector<std::uint32_t> visible_cells;
};

struct FrontierCluster {
  /// Stable while the cluster is untouched; a regrown cluster gets a new id.
  std::uint64_t id = 0;
  std::vector<map::VoxelKey> cells;
  Vec3d centroid_W = Vec3d::Zero();
  /// s_i: mean semantic value of the cells.
  double mean_value = 0.0;
  Aabb box_W;
  /// Valid viewpoints, best (prime) first; empty when dormant.
  std::vector<Viewpoint> viewpoints;
  /// No valid viewpoint right now: kept (not lost) and retried later, never put in a tour.
  bool dormant = false;

  // --- bookkeeping (read-only for users) ---
  std::vector<float> cell_values;   ///< v(c) per cell, as last read from the value map
  map::VoxelKey seed;               ///< c_s of the growth
  double grown_mean_value = 0.0;    ///< s_i when the cluster was grown
  /// Incremented whenever the viewpoints (hence the prime viewpoint) are regenerated, so that
  /// cached tour costs know when to refresh.
  std::uint64_t viewpoint_version = 0;
  bool viewpoints_stale = true;     ///< viewpoints must be (re)generated
  bool gains_stale = false;         ///< cell values changed: viewpoint gains need a refresh
};

struct ClusterOptions {
  /// tau_s: semantic similarity threshold of the growth rule. The paper gives no value; 0.2 keeps
  /// voxels from one Task-1 answer (values in [0, 1] fused with confidence weights) together while
  /// separating regions the VLM rated "relevant" and "irrelevant".
  double tau_s = 0.2;
  /// Groups with fewer voxels are not clusters (noise at the fringe of a LiDAR sweep); they stay
  /// unclustered until a change next to them regrows them. FUEL uses 20 voxels at 0.1 m; at the
  /// project's 0.4 m voxels 8 is a ~1.3 m^2 patch.
  int min_cluster_size = 8;
  /// A cluster whose extent along its principal axis exceeds this is split in two there
  /// (recursively). 8 m: one viewpoint's camera still sees the whole cluster from a few metres.
  double max_cluster_extent_m = 8.0;
  /// Growth neighbourhood: 6 (paper) or 26. 26 by default: LiDAR frontiers are thin slanted
  /// surfaces whose voxels often touch only at edges or corners; 6-connectivity splits them into
  /// fragments below min_cluster_size.
  int neighbourhood = 26;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ClusterOptions& o);

struct ClusterUpdateResult {
  bool full_rebuild = false;          ///< first call or the frontier history was too short
  int clusters_removed = 0;           ///< touched or drifted clusters removed before regrowth
  int clusters_added = 0;
  int clusters_value_refreshed = 0;   ///< untouched clusters whose mean value changed
  std::vector<std::uint64_t> removed_ids;
  std::vector<std::uint64_t> added_ids;
  double duration_s = 0.0;            ///< 0 when no clock was given
};

/// Splits `cells` recursively across the principal axis until every part's extent along its own
/// principal axis is <= max_extent_m. Parts keep the input's relative order of cells.
[[nodiscard]] std::vector<std::vector<map::VoxelKey>> SplitByPrincipalAxis(const std::vector<map::VoxelKey>& cells,
                                                                           const map::VoxelGeometry& geometry,
                                                                           double max_extent_m);

/// Keeps the semantic frontier clusters of one FrontierTracker / ValueMap pair up to date.
class FrontierClusterer {
 public:
  /// Throws std::invalid_argument with Validate()'s message when `options` are invalid.
  explicit FrontierClusterer(const ClusterOptions& options);

  /// Brings the clusters up to date with the tracker's latest Update() and the current values.
  /// Always the same tracker and value map (it follows the tracker's change history).
  ClusterUpdateResult Update(const map::FrontierTracker& frontiers, const map::ValueMap& values,
                             const Clock* clock = nullptr);

  [[nodiscard]] const std::vector<FrontierCluster>& clusters() const { return clusters_; }
  /// Mutable access for the viewpoint stage (viewpoints, dormant, gains); cells must not change.
  [[nodiscard]] std::vector<FrontierCluster>& mutable_clusters() { return clusters_; }
  /// Id of the cluster holding frontier voxel `k`, 0 when none.
  [[nodiscard]] std::uint64_t ClusterOf(const map::VoxelKey& k) const;
  [[nodiscard]] const ClusterOptions& options() const { return options_; }

 private:
  using OwnerLabels = map::VoxelLabels<std::uint32_t>;  // voxel -> cluster id, 0 = none
  void Regrow(const std::vector<map::VoxelKey>& seeds, const map::FrontierTracker& frontiers,
              const map::ValueMap& values, OwnerLabels::Cursor* owner, ClusterUpdateResult* result);
  void AddCluster(std::vector<map::VoxelKey> cells, const map::VoxelKey& seed, const map::ValueMap& values,
                  OwnerLabels::Cursor* owner, ClusterUpdateResult* result);

  ClusterOptions options_;
  std::vector<FrontierCluster> clusters_;
  OwnerLabels owner_;  // ids fit 32 bits: AddCluster checks
  std::uint64_t next_id_ = 1;
  std::uint64_t seen_map_update_ = 0;
  std::uint64_t seen_value_update_ = 0;  // ValueMap::update_counter at the latest Update
  bool initialised_ = false;
};

}  // namespace airhunt::planning
