#pragma once
/// @file
/// Analytic obstacle worlds for tests and benchmarks: spheres, vertical cylinders (poles, tree
/// trunks), boxes and a ground plane, with exact signed distances; plus two OccupancyQuery adapters
/// over any DistanceField (a direct one and a voxelised grid, so A* runs on a real grid).

#include <cstdint>
#include <vector>

#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/planning/map_interfaces.hpp"

namespace airhunt::planning {

/// A union of simple solids. Distance is the minimum over the solids' signed distances (exact
/// outside the solids; inside overlapping solids it is an approximation, which planning does not
/// rely on). With no solids and no ground the distance is +infinity.
class AnalyticDistanceField final : public DistanceField {
 public:
  /// Throws std::invalid_argument for a radius <= 0.
  void AddSphere(const Vec3d& center_W, double radius_m);
  /// Vertical capped cylinder with axis at (x, y) from z_min to z_max. Throws for radius <= 0 or
  /// z_min >= z_max.
  void AddCylinder(const Vec2d& axis_xy_W, double z_min_m, double z_max_m, double radius_m);
  /// Solid axis-aligned box. Throws std::invalid_argument for an empty box.
  void AddBox(const Aabb& box_W);
  /// Solid half-space z <= ground_z_m.
  void SetGround(double ground_z_m);

  [[nodiscard]] double Distance(const Vec3d& p_W, Vec3d* gradient) const override;
  [[nodiscard]] int NumSolids() const;

 private:
  struct Sphere {
    Vec3d c;
    double r;
  };
  struct Cylinder {
    Vec2d xy;
    double z_min, z_max, r;
  };
  std::vector<Sphere> spheres_;
  std::vector<Cylinder> cylinders_;
  std::vector<Aabb> boxes_;
  bool has_ground_ = false;
  double ground_z_m_ = 0.0;
};

/// OccupancyQuery straight from a DistanceField: free when the distance exceeds
/// `safety_radius_m` and the point lies in `bounds`; known inside `known_region` (default: all of
/// `bounds`). The field must outlive the adapter.
class FieldOccupancy final : public OccupancyQuery {
 public:
  /// Throws std::invalid_argument for an empty `bounds` or a negative radius.
  FieldOccupancy(const DistanceField& field, const Aabb& bounds, double safety_radius_m);
  void SetKnownRegion(const Aabb& known_region) { known_ = known_region; }

  [[nodiscard]] bool IsFree(const Vec3d& p_W) const override;
  [[nodiscard]] bool IsKnown(const Vec3d& p_W) const override;
  [[nodiscard]] Aabb Bounds() const override { return bounds_; }

 private:
  const DistanceField* field_;
  Aabb bounds_;
  Aabb known_;
  double safety_radius_m_;
};

/// A dense voxel grid sampled once from a field (test/benchmark scale only: the real map is
/// sparse). A voxel is occupied when the field distance at its centre is below
/// `safety_radius_m + half voxel diagonal`, i.e. conservatively inflated; voxels outside the known
/// region are unknown.
class VoxelGridOccupancy final : public OccupancyQuery {
 public:
  /// Throws std::invalid_argument for an empty `bounds`, resolution <= 0, a negative radius or more
  /// than 64 M voxels.
  VoxelGridOccupancy(const DistanceField& field, const Aabb& bounds, double resolution_m,
                     double safety_radius_m, const Aabb& known_region = Aabb());

  [[nodiscard]] bool IsFree(const Vec3d& p_W) const override;
  [[nodiscard]] bool IsKnown(const Vec3d& p_W) const override;
  [[nodiscard]] Aabb Bounds() const override { return bounds_; }
  [[nodiscard]] double resolution_m() const { return resolution_m_; }

 private:
  [[nodiscard]] bool Index(const Vec3d& p_W, std::int64_t* index) const;
  enum : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
  Aabb bounds_;
  double resolution_m_;
  Vec3i size_;
  std::vector<std::uint8_t> cells_;
};

/// A random outdoor-like clutter: thin poles, trees (trunk + crown), boxes and a ground plane.
/// Used by tests and benchmarks; solids never come within keep_clear_radius_m of the
/// keep-clear points (start and goal).
struct ClutterFieldOptions {
  std::vector<double> region_min_xyz_m = {-1.0, -4.0, 0.0};  ///< cluttered region, world frame
  std::vector<double> region_max_xyz_m = {11.0, 4.0, 6.0};
  int num_poles = 14;
  double pole_min_radius_m = 0.1;
  double pole_max_radius_m = 0.2;
  int num_trees = 6;
  double trunk_min_radius_m = 0.15;
  double trunk_max_radius_m = 0.5;
  double crown_min_radius_m = 0.8;
  double crown_max_radius_m = 1.5;
  int num_boxes = 2;
  double box_max_size_m = 1.5;
  double ground_z_m = 0.0;
  std::vector<double> keep_clear_points_xyz;  ///< flattened x, y, z triples
  double keep_clear_radius_m = 1.5;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ClutterFieldOptions& o);

/// Draws a clutter field. Throws std::invalid_argument when the options do not validate.
[[nodiscard]] AnalyticDistanceField MakeClutterField(const ClutterFieldOptions& options, Rng* rng);

}  // namespace airhunt::planning
