#pragma once
/// @file
/// Travel-time costs between viewpoints (paper eq. cost): C(u_i, u_j) = max(d(p_i, p_j) / v_max,
/// |theta_i - theta_j| / omega_max), with d the collision-free path length.
///
/// d: a pair closer than astar_max_distance_m whose straight segment is safe (no occupied voxel
/// within the drone radius; unknown space counts as free, as exploration does) gets the straight
/// distance, which is what A* finds after line-of-sight shortening, at a fraction of the cost; a
/// blocked near pair runs A* (path_search.hpp) on the inflated map, and gets the straight distance
/// times detour_factor when A* fails within its budget. Pairs farther apart get the straight
/// distance unchecked: checking (let alone searching) a 100 m segment costs ~0.1-10 ms, which
/// hundreds of pairs cannot afford at 10 Hz, outdoor long-range paths are close to straight, and
/// the estimate of a far pair is replaced by a checked one once the drone is near.
///
/// TourCostCache keeps the symmetric cluster-to-cluster costs keyed by cluster id and the
/// cluster's viewpoint_version, so only pairs involving a changed cluster are recomputed.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/planning/path_search.hpp"

namespace airhunt::planning {

struct CostOptions {
  double v_max_m_s = 2.0;         ///< v_max of the cost (paper)
  double omega_max_rad_s = 0.9;   ///< omega_max of the cost (paper)
  double drone_radius_m = 0.3;    ///< inflation of the straight-segment check and of A*
  /// Pairs farther apart than this skip A* (see the file comment) [m].
  double astar_max_distance_m = 20.0;
  /// TourCostCache: a cluster whose viewpoints were regenerated (new version) but whose prime
  /// viewpoint moved less than this, and turned less than cache_reuse_yaw_rad, keeps its cached
  /// costs [m]. Clusters near the drone are regrown at every update and their prime viewpoint
  /// barely moves; recomputing all their pair costs (A* on blocked near pairs) was measured at
  /// ~45 % of an episode's wall time. 1 m changes a cost by at most 0.5 s at v_max = 2 m/s.
  double cache_reuse_distance_m = 1.0;
  double cache_reuse_yaw_rad = 0.5;
  /// Path length estimate for blocked near pairs without an A* path: straight distance times this.
  double detour_factor = 1.5;
  /// Our addition (FUEL's motion-consistency term; the paper's C has none): the cost from the
  /// current pose to a viewpoint grows by this many seconds per radian between the drone's
  /// velocity and the straight direction to the viewpoint, scaled by speed / v_max (0 when
  /// hovering). Without it the tour's first viewpoint flipped between near-equal candidates on
  /// either side of the drone at most re-plans (measured on paper venice-00: 304 of 386 goal
  /// changes moved the goal > 3 m, net progress 0.4 m/s at 1 m/s flown).
  double direction_change_s_per_rad = 1.5;
  /// A* settings (unknown-space policy, budget); 5000 expansions bound one call to ~1 ms. Edges
  /// are checked every 0.2 m (the path search's default is 0.1 m): these paths only estimate a
  /// travel time, the flight path is searched again by the trajectory planner, and 0.2 m still
  /// resolves the 0.4 m map voxels (a 0.3 m ball every 0.2 m covers a 0.28 m capsule).
  PathSearchOptions path_search = [] {
    PathSearchOptions o;
    o.max_expansions = 5000;
    o.search_margin_m = 5.0;
    o.line_of_sight_step_m = 0.2;
    return o;
  }();

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, CostOptions& o);

struct PathCost {
  double time_s = 0.0;      ///< C(u_i, u_j)
  double length_m = 0.0;    ///< d used
  bool straight = false;    ///< straight segment was safe
  bool astar = false;       ///< A* found the path
  bool estimated = false;   ///< unchecked far pair, or detour estimate after a failed A*
};

/// C(a, b) on `occupancy`. `clock` (may be null) only feeds A*'s time budget.
[[nodiscard]] PathCost ViewpointCost(const map::OccupancyMap& occupancy, const PoseYaw& a, const PoseYaw& b,
                                     const CostOptions& options, const Clock* clock = nullptr);

/// The cost from the current pose: ViewpointCost plus the direction-change term of
/// `options.direction_change_s_per_rad` for the current velocity `velocity_W`.
[[nodiscard]] PathCost CostFromCurrent(const map::OccupancyMap& occupancy, const PoseYaw& current_W,
                                       const Vec3d& velocity_W, const PoseYaw& b, const CostOptions& options,
                                       const Clock* clock = nullptr);

/// direction_change_s_per_rad x angle(velocity, b - a) x min(1, |velocity| / v_max); 0 at rest.
[[nodiscard]] double DirectionChangeCost(const Vec3d& a_W, const Vec3d& velocity_W, const Vec3d& b_W,
                                         const CostOptions& options);

/// The straight-line cost max(|p_a - p_b| / v_max, |dyaw| / omega_max), no map.
[[nodiscard]] double StraightLineCost(const PoseYaw& a, const PoseYaw& b, double v_max_m_s, double omega_max_rad_s);

/// Cache of symmetric cluster-pair costs.
class TourCostCache {
 public:
  struct Entry {
    std::uint64_t version_a = 0;
    std::uint64_t version_b = 0;
    PoseYaw pose_a;  ///< the poses the cost was computed for
    PoseYaw pose_b;
    PathCost cost;
  };

  /// The cost between the prime viewpoints of clusters a and b (ids, viewpoint versions, poses),
  /// computed on a miss or when either version changed and its pose moved by more than
  /// options.cache_reuse_distance_m / cache_reuse_yaw_rad. `*computed` (may be null) counts misses.
  PathCost Get(std::uint64_t id_a, std::uint64_t version_a, const PoseYaw& pose_a, std::uint64_t id_b,
               std::uint64_t version_b, const PoseYaw& pose_b, const map::OccupancyMap& occupancy,
               const CostOptions& options, const Clock* clock, int* computed);
  /// Drops every entry involving a cluster not in `live_ids` (sorted). Costs O(clusters with
  /// entries + entries dropped), not O(entries): it is called at every plan, over up to ~10^5 pairs.
  void Prune(const std::vector<std::uint64_t>& live_ids);
  void Clear() {
    entries_.clear();
    partners_.clear();
  }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  /// Whether the pair (either order) has an entry.
  [[nodiscard]] bool Contains(std::uint64_t id_a, std::uint64_t id_b) const {
    return entries_.count({std::min(id_a, id_b), std::max(id_a, id_b)}) != 0;
  }

 private:
  struct PairHash {
    std::size_t operator()(const std::pair<std::uint64_t, std::uint64_t>& p) const {
      return static_cast<std::size_t>(map::MixKey(p.first * 0x9E3779B97F4A7C15ULL ^ p.second));
    }
  };
  std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, Entry, PairHash> entries_;
  // id -> the ids it was paired with when an entry was made (entries dropped since may remain
  // listed: erasing them again is a no-op).
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> partners_;
};

}  // namespace airhunt::planning
