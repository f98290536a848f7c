#pragma once
/// @file
/// The `l` of SPL (paper §VI-A): the shortest collision-free 3D path from the start to within the
/// success radius of the target, on the ground-truth geometry inflated by the drone radius, inside
/// the flight volume. The drone flies, so the path may pass over low obstacles inside the
/// altitude band.
///
/// Method: (1) the straight segment to the nearest point of the goal region, when it is free, is
/// the exact answer; (2) otherwise A* over a sparse (hashed, lazily expanded) 26-connected lattice
/// anchored at the start, with the admissible heuristic max(0, distance to box - radius); (3) the
/// lattice path is string-pulled and its last leg cut where it enters the goal region. Free-space
/// tests use sphere tracing on the ray caster's exact closest-point query, so a segment is free
/// exactly when the sim's collision test would pass along it. The result is an upper bound on the
/// true optimum, tight to a few percent of a cell per turn (tests bound it).

#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::sim {

struct GroundTruthPathOptions {
  double drone_radius_m = 0.3;     ///< inflation: sim::DynamicsOptions::radius_m
  double success_radius_m = 5.0;   ///< goal region: within this of the target's box (paper: 5 m)
  /// Lattice spacing [m]. 2 m resolves 3 m streets and gaps between trees while a 750 m scene
  /// needs at most ~10^5 expanded nodes; not given in the paper.
  double cell_m = 2.0;
  /// Search budget: beyond it the result is kTimeout (deterministic, unlike a wall-clock limit).
  int max_expansions = 400000;
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, GroundTruthPathOptions& o);

struct GroundTruthPath {
  std::vector<Vec3d> waypoints_W;  ///< start first, last point inside the goal region
  double length_m = 0.0;
  bool straight = false;           ///< true when the direct segment was free (exact optimum)
  int expansions = 0;              ///< A* nodes expanded (0 when straight)
  double seconds = 0.0;            ///< on the clock given, 0 without one
};

/// True when a sphere of `radius_m` swept from a to b touches nothing (sphere tracing on
/// RayCaster::Closest; exact up to float precision).
[[nodiscard]] bool SegmentIsFree(const world::RayCaster& caster, const Vec3d& a_W, const Vec3d& b_W, double radius_m);

/// Shortest path from `start_W` to the goal region of `target`. Errors: kInvalidArgument for bad
/// options, a start outside the flight volume or in collision; kInfeasible when the lattice has no
/// path; kTimeout when max_expansions ran out.
[[nodiscard]] Result<GroundTruthPath> ShortestPathToTarget(const world::Scene& scene, const world::RayCaster& caster,
                                                           const Vec3d& start_W, const world::SceneObject& target,
                                                           const GroundTruthPathOptions& options = {},
                                                           const Clock* clock = nullptr);

}  // namespace airhunt::sim
