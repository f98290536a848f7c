#pragma once
/// @file
/// Viewpoint generation for a frontier cluster (paper §V-B, after RACER / FUEL): candidates on
/// horizontal rings around the centroid, kept when safely free, yaw facing the centroid, ranked by
/// the semantic information gain S(u) = sum of v(c) over the cluster's frontier voxels that lie in
/// the camera's field of view and range and are not occluded (by an occupied voxel, and by default
/// also by an unknown one, see ViewpointOptions::unknown_occludes).
///
/// Cost: a gain needs one ray walk per evaluated voxel, so large clusters are evaluated on a
/// subset of about max_gain_samples voxels picked by a hash of their keys (spatially unbiased and
/// deterministic) and the sum is scaled to the whole cluster (the ranking of candidates, which is
/// all the gain decides, is preserved in expectation).

#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/planning/frontier_clusters.hpp"

namespace airhunt::planning {

struct ViewpointOptions {
  /// Ring radii around the centroid [m]. 3-7 m: inside the 10 m LiDAR / camera range with margin.
  std::vector<double> ring_radii_m = {3.0, 5.0, 7.0};
  /// Angular step between candidates on a ring [rad] (30 deg: 12 per ring).
  double angular_step_rad = kPi / 6.0;
  /// Candidate heights relative to the centroid [m].
  std::vector<double> height_offsets_m = {0.0, 2.0};
  /// Drone radius for the safely-free test [m]: the candidate's voxel is observed free and no
  /// occupied voxel lies within this radius.
  double drone_radius_m = 0.3;
  /// Candidates must lie inside this box (the flight volume) [m]. In a mission it is cut by the
  /// scene's flight volume (mission::ExplorationVolume), so it can narrow the search, e.g. to a height band.
  std::vector<double> flight_volume_min_m = {-375.0, -375.0, 0.5};
  std::vector<double> flight_volume_max_m = {375.0, 375.0, 60.0};
  /// Camera field of view and range used for the gain (the project's 90 x 60 deg camera). The
  /// camera is level (pitch 0): yaw is the only planned rotation.
  double hfov_rad = kPi / 2.0;
  double vfov_rad = kPi / 3.0;
  double max_range_m = 10.0;
  /// Whether unknown voxels between the viewpoint and a frontier voxel hide it. The paper names
  /// occupied voxels only; FUEL's implementation also stops at unknown ones, and so do we by
  /// default: an unobserved voxel is not known to be transparent, and without this the far side
  /// of a frontier shell (seen "through" the unknown region it wraps) would count as visible, so
  /// every side of a cluster would score alike.
  bool unknown_occludes = true;
  /// Gain evaluated on about this many voxels per cluster (hash-sampled), see the file comment.
  int max_gain_samples = 48;
  /// Viewpoints kept per cluster (best first); the local refinement chooses among them.
  int max_viewpoints = 5;
  /// Kept viewpoints must reach this fraction of the prime viewpoint's gain.
  double min_gain_fraction = 0.5;
  /// Added to every visible voxel's value in the gain. Before the first VLM answer all values are
  /// 0 and a pure value sum would make every cluster dormant; with a small floor the gain degrades
  /// to FUEL's visible-voxel count there, while 0.05 is too small to outweigh a value difference
  /// the VLM reports (a 0.1 gap on one voxel beats the floor on two). A viewpoint must see at
  /// least one (sampled) frontier voxel to be valid.
  double gain_value_floor = 0.05;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ViewpointOptions& o);

/// Regenerates `cluster->viewpoints` (best first) and `cluster->dormant` (no valid viewpoint: no
/// safe candidate sees a voxel of the cluster).
/// Uses cluster->cells and cluster->cell_values. Requires options.Validate() == "".
void GenerateViewpoints(const map::OccupancyMap& occupancy, const ViewpointOptions& options,
                        FrontierCluster* cluster);

/// Recomputes every viewpoint's gain from its visible_cells and the cluster's current cell
/// values, and re-sorts them best first (after a value-map change; no ray casts).
void RefreshViewpointGains(FrontierCluster* cluster, const ViewpointOptions& options);

/// The gain's field-of-view test of a direction `d` from a viewpoint with heading `yaw_rad`:
/// horizontally within half_h of the heading (AngleDistance(atan2(d.y, d.x), yaw) <= half_h) and
/// vertically within half_v of level (|atan2(d.z, horizontal)| <= half_v). Decided from a dot
/// product and a tangent — no atan2 or angle wrapping per voxel — except within a 1e-9 margin of
/// either boundary, where the angles are compared as such: the answer is exactly the angle form's.
struct FovTest {
  /// half_h_rad, half_v_rad in (0, pi/2).
  FovTest(double half_h_rad, double half_v_rad);
  /// `horizontal` = hypot(d.x, d.y); `heading` = (cos yaw, sin yaw).
  [[nodiscard]] bool Inside(const Vec3d& d, double horizontal, double yaw_rad, const Vec2d& heading) const;

  double half_h, half_v, cos_h, tan_v;
};

/// True when `p_W` is a valid viewpoint position: inside `volume`, voxel observed free, no occupied
/// voxel within `drone_radius_m`.
[[nodiscard]] bool IsSafeViewpoint(const map::OccupancyMap& occupancy, const Vec3d& p_W, const Aabb& volume,
                                   double drone_radius_m);

}  // namespace airhunt::planning
