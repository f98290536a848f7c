#include "airhunt/planning/frontier_clusters.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace airhunt::planning {
namespace {

using map::VoxelKey;

// Neighbour offsets: the 6 face neighbours first, then the 20 edge/corner ones.
std::vector<VoxelKey> NeighbourOffsets(int neighbourhood) {
  std::vector<VoxelKey> out = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  if (neighbourhood == 26) {
    for (int z = -1; z <= 1; ++z) {
      for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
          if (std::abs(x) + std::abs(y) + std::abs(z) >= 2) out.push_back({x, y, z});
        }
      }
    }
  }
  return out;
}

void SplitRecursive(std::vector<VoxelKey> cells, const map::VoxelGeometry& geometry, double max_extent_m,
                    std::vector<std::vector<VoxelKey>>* out) {
  if (cells.size() < 2) {
    out->push_back(std::move(cells));
    return;
  }
  Vec3d mean = Vec3d::Zero();
  for (const VoxelKey& k : cells) mean += geometry.Center(k);
  mean /= static_cast<double>(cells.size());
  Mat3d cov = Mat3d::Zero();
  for (const VoxelKey& k : cells) {
    const Vec3d d = geometry.Center(k) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3d> eig(cov);
  const Vec3d axis = eig.eigenvectors().col(2);  // eigenvalues ascend: col 2 is the principal axis
  double lo = 0.0;
  double hi = 0.0;
  std::vector<double> proj(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    proj[i] = (geometry.Center(cells[i]) - mean).dot(axis);
    lo = std::min(lo, proj[i]);
    hi = std::max(hi, proj[i]);
  }
  if (hi - lo <= max_extent_m) {
    out->push_back(std::move(cells));
    return;
  }
  std::vector<VoxelKey> below;
  std::vector<VoxelKey> above;
  for (std::size_t i = 0; i < cells.size(); ++i) (proj[i] < 0.0 ? below : above).push_back(cells[i]);
  if (below.empty() || above.empty()) {  // cannot happen with a positive extent; guards recursion
    out->push_back(std::move(cells));
    return;
  }
  SplitRecursive(std::move(below), geometry, max_extent_m, out);
  SplitRecursive(std::move(above), geometry, max_extent_m, out);
}

}  // namespace

std::string ClusterOptions::Validate() const {
  if (!(tau_s > 0.0) || !std::isfinite(tau_s)) return fmt::format("tau_s = {}: must be finite and > 0", tau_s);
  if (min_cluster_size < 1) return fmt::format("min_cluster_size = {}: must be >= 1", min_cluster_size);
  if (!(max_cluster_extent_m > 0.0) || !std::isfinite(max_cluster_extent_m)) {
    return fmt::format("max_cluster_extent_m = {}: must be finite and > 0", max_cluster_extent_m);
  }
  if (neighbourhood != 6 && neighbourhood != 26) return fmt::format("neighbourhood = {}: must be 6 or 26", neighbourhood);
  return "";
}

void VisitFields(FieldVisitor& v, ClusterOptions& o) {
  v.Field("tau_s", &o.tau_s, "semantic similarity threshold of the region growing");
  v.Field("min_cluster_size", &o.min_cluster_size, "smaller groups of frontier voxels are no cluster");
  v.Field("max_cluster_extent_m", &o.max_cluster_extent_m, "clusters longer than this along their PCA axis split [m]");
  v.Field("neighbourhood", &o.neighbourhood, "growth connectivity: 6 or 26");
}

std::vector<std::vector<VoxelKey>> SplitByPrincipalAxis(const std::vector<VoxelKey>& cells,
                                                        const map::VoxelGeometry& geometry, double max_extent_m) {
  std::vector<std::vector<VoxelKey>> out;
  SplitRecursive(cells, geometry, max_extent_m, &out);
  return out;
}

FrontierClusterer::FrontierClusterer(const ClusterOptions& options) : options_(options) {
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("ClusterOptions: " + why);
  }
}

std::uint64_t FrontierClusterer::ClusterOf(const VoxelKey& k) const { return owner_.Get(k); }

ClusterUpdateResult FrontierClusterer::Update(const map::FrontierTracker& frontiers, const map::ValueMap& values,
                                              const Clock* clock) {
  const double t0 = clock != nullptr ? clock->NowSeconds() : 0.0;
  ClusterUpdateResult result;
  std::vector<VoxelKey> seeds;
  std::vector<bool> remove(clusters_.size(), false);

  OwnerLabels::Cursor owner(&owner_);
  map::FrontierDelta delta;
  if (initialised_ && frontiers.map_update() != seen_map_update_) {
    delta = frontiers.ChangesSince(seen_map_update_);
  }
  if (!initialised_ || !delta.complete) {
    result.full_rebuild = true;
    for (std::size_t i = 0; i < clusters_.size(); ++i) remove[i] = true;
    seeds = frontiers.Frontiers();
  } else {
    // Clusters touched by the frontier change: they lost a voxel, or a new voxel borders them.
    std::unordered_set<std::uint64_t> touched;
    for (const VoxelKey& k : delta.removed) {
      if (const std::uint64_t id = owner.Get(k); id != 0) touched.insert(id);
    }
    const std::vector<VoxelKey> offsets = NeighbourOffsets(options_.neighbourhood);
    for (const VoxelKey& k : delta.added) {
      seeds.push_back(k);
      for (const VoxelKey& o : offsets) {
        if (const std::uint64_t id = owner.Get(k + o); id != 0) touched.insert(id);
      }
    }
    for (std::size_t i = 0; i < clusters_.size(); ++i) {
      if (touched.count(clusters_[i].id) != 0) remove[i] = true;
    }
  }

  // Value refresh of the clusters that survive the frontier change (see the file comment). Every
  // cluster's cell_values were read from the value map as it is now when nothing changed it since.
  const bool values_changed = values.update_counter() != seen_value_update_;
  map::ValueMap::Reader value_reader(values);
  for (std::size_t i = 0; values_changed && i < clusters_.size(); ++i) {
    if (remove[i]) continue;
    FrontierCluster& c = clusters_[i];
    const double seed_value = value_reader.At(c.seed).value;
    bool changed = false;
    bool violates = false;
    double sum = 0.0;
    for (std::size_t j = 0; j < c.cells.size(); ++j) {
      const float v = value_reader.At(c.cells[j]).value;
      if (v != c.cell_values[j]) {
        changed = true;
        c.cell_values[j] = v;
      }
      sum += v;
      if (std::abs(v - seed_value) >= options_.tau_s) violates = true;
    }
    if (!changed) continue;
    c.mean_value = sum / static_cast<double>(c.cells.size());
    if (violates || std::abs(c.mean_value - c.grown_mean_value) >= options_.tau_s) {
      remove[i] = true;
    } else {
      c.gains_stale = true;
      ++result.clusters_value_refreshed;
    }
  }

  // Remove the touched and drifted clusters; their voxels seed the regrowth.
  std::vector<FrontierCluster> kept;
  kept.reserve(clusters_.size());
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    if (!remove[i]) {
      kept.push_back(std::move(clusters_[i]));
      continue;
    }
    ++result.clusters_removed;
    result.removed_ids.push_back(clusters_[i].id);
    for (const VoxelKey& k : clusters_[i].cells) {
      owner.Set(k, 0);
      seeds.push_back(k);
    }
  }
  clusters_ = std::move(kept);
  if (result.full_rebuild) {
    owner_.Clear();
    owner = OwnerLabels::Cursor(&owner_);
  }

  Regrow(seeds, frontiers, values, &owner, &result);
  initialised_ = true;
  seen_map_update_ = frontiers.map_update();
  seen_value_update_ = values.update_counter();
  if (clock != nullptr) result.duration_s = clock->NowSeconds() - t0;
  return result;
}

void FrontierClusterer::Regrow(const std::vector<VoxelKey>& seeds_in, const map::FrontierTracker& frontiers,
                               const map::ValueMap& values, OwnerLabels::Cursor* owner, ClusterUpdateResult* result) {
  // Sorted seeds: the clusters do not depend on hash-table order.
  std::vector<VoxelKey> seeds = seeds_in;
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  const std::vector<VoxelKey> offsets = NeighbourOffsets(options_.neighbourhood);
  // Every test of a neighbour reads one of the few blocks around the voxel grown: cursors.
  map::VoxelLabels<std::uint8_t> visited_labels;
  map::VoxelLabels<std::uint8_t>::Cursor visited(&visited_labels);
  map::FrontierTracker::Reader frontier(frontiers);
  map::ValueMap::Reader value(values);
  // Cheapest and most selective test first: most neighbours of a frontier voxel are no frontier.
  const auto free_frontier = [&](const VoxelKey& k) {
    return frontier.IsFrontier(k) && visited.Get(k) == 0 && owner->Get(k) == 0;
  };
  std::deque<VoxelKey> queue;
  std::vector<VoxelKey> group;
  for (const VoxelKey& seed : seeds) {
    if (!free_frontier(seed)) continue;
    const double seed_value = value.At(seed).value;
    visited.Set(seed, 1);
    queue.assign(1, seed);
    group.clear();
    while (!queue.empty()) {
      const VoxelKey k = queue.front();
      queue.pop_front();
      group.push_back(k);
      for (const VoxelKey& o : offsets) {
        const VoxelKey n = k + o;
        if (!free_frontier(n)) continue;
        // Paper §V-A: c_j joins when |v(c_j) - v(c_s)| < tau_s. A voxel refused here stays
        // unvisited, so a later seed of similar value can still take it.
        if (!(std::abs(value.At(n).value - seed_value) < options_.tau_s)) continue;
        visited.Set(n, 1);
        queue.push_back(n);
      }
    }
    if (static_cast<int>(group.size()) < options_.min_cluster_size) continue;
    for (auto& part : SplitByPrincipalAxis(group, values.geometry(), options_.max_cluster_extent_m)) {
      AddCluster(std::move(part), seed, values, owner, result);
    }
  }
}

void FrontierClusterer::AddCluster(std::vector<VoxelKey> cells, const VoxelKey& seed, const map::ValueMap& values,
                                   OwnerLabels::Cursor* owner, ClusterUpdateResult* result) {
  FrontierCluster c;
  c.id = next_id_++;
  AIRHUNT_CHECK(c.id <= std::numeric_limits<std::uint32_t>::max());  // 4e9 clusters: never in practice
  c.seed = seed;
  const map::VoxelGeometry& g = values.geometry();
  map::ValueMap::Reader value(values);
  c.cell_values.resize(cells.size());
  double sum = 0.0;
  Vec3d centroid = Vec3d::Zero();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    c.cell_values[i] = value.At(cells[i]).value;
    sum += c.cell_values[i];
    const Vec3d corner = g.Corner(cells[i]);
    centroid += g.Center(cells[i]);
    c.box_W.Extend(corner);
    c.box_W.Extend(corner + Vec3d::Constant(g.resolution_m()));
    owner->Set(cells[i], static_cast<std::uint32_t>(c.id));
  }
  c.mean_value = sum / static_cast<double>(cells.size());
  c.grown_mean_value = c.mean_value;
  c.centroid_W = centroid / static_cast<double>(cells.size());
  c.cells = std::move(cells);
  c.viewpoints_stale = true;
  result->added_ids.push_back(c.id);
  ++result->clusters_added;
  clusters_.push_back(std::move(c));
}

}  // namespace airhunt::planning
