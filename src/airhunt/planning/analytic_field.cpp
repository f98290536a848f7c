#include "airhunt/planning/analytic_field.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace airhunt::planning {
namespace {

double Sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

void AnalyticDistanceField::AddSphere(const Vec3d& center_W, double radius_m) {
  if (!(radius_m > 0.0)) throw std::invalid_argument(fmt::format("AddSphere: radius_m must be > 0, got {}", radius_m));
  spheres_.push_back({center_W, radius_m});
}

void AnalyticDistanceField::AddCylinder(const Vec2d& axis_xy_W, double z_min_m, double z_max_m, double radius_m) {
  if (!(radius_m > 0.0)) {
    throw std::invalid_argument(fmt::format("AddCylinder: radius_m must be > 0, got {}", radius_m));
  }
  if (!(z_min_m < z_max_m)) {
    throw std::invalid_argument(fmt::format("AddCylinder: need z_min_m < z_max_m, got {} and {}", z_min_m, z_max_m));
  }
  cylinders_.push_back({axis_xy_W, z_min_m, z_max_m, radius_m});
}

void AnalyticDistanceField::AddBox(const Aabb& box_W) {
  if (box_W.IsEmpty()) throw std::invalid_argument("AddBox: the box is empty (min > max on some axis)");
  boxes_.push_back(box_W);
}

void AnalyticDistanceField::SetGround(double ground_z_m) {
  has_ground_ = true;
  ground_z_m_ = ground_z_m;
}

int AnalyticDistanceField::NumSolids() const {
  return static_cast<int>(spheres_.size() + cylinders_.size() + boxes_.size()) + (has_ground_ ? 1 : 0);
}

double AnalyticDistanceField::Distance(const Vec3d& p, Vec3d* gradient) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3d best_grad = Vec3d::UnitZ();
  auto consider = [&](double d, const Vec3d& g) {
    if (d < best) {
      best = d;
      best_grad = g;
    }
  };
  if (has_ground_) consider(p.z() - ground_z_m_, Vec3d::UnitZ());
  for (const Sphere& s : spheres_) {
    const Vec3d r = p - s.c;
    const double n = r.norm();
    const double d = n - s.r;
    if (d < best) consider(d, n > 1e-12 ? Vec3d(r / n) : Vec3d(Vec3d::UnitZ()));
  }
  for (const Cylinder& c : cylinders_) {
    const Vec2d rxy = p.head<2>() - c.xy;
    const double rn = rxy.norm();
    const double zc = 0.5 * (c.z_min + c.z_max);
    const double half = 0.5 * (c.z_max - c.z_min);
    const double dr = rn - c.r;
    const double dz = std::abs(p.z() - zc) - half;
    const double lower_bound = std::max(dr, dz);
    if (lower_bound >= best) continue;
    const Vec3d e_r = rn > 1e-12 ? Vec3d(rxy.x() / rn, rxy.y() / rn, 0.0) : Vec3d(Vec3d::UnitX());
    const Vec3d e_z(0.0, 0.0, Sign(p.z() - zc));
    const double orr = std::max(dr, 0.0);
    const double oz = std::max(dz, 0.0);
    const double on = std::hypot(orr, oz);
    if (on > 0.0) {
      consider(on, (orr * e_r + oz * e_z) / on);
    } else {
      consider(lower_bound, dr > dz ? e_r : e_z);
    }
  }
  for (const Aabb& b : boxes_) {
    const Vec3d rel = p - b.Center();
    const Vec3d q = rel.cwiseAbs() - 0.5 * b.Size();
    const double lower_bound = q.maxCoeff();
    if (lower_bound >= best) continue;
    const Vec3d outside = q.cwiseMax(0.0);
    const double on = outside.norm();
    if (on > 0.0) {
      Vec3d g;
      for (int i = 0; i < 3; ++i) g[i] = Sign(rel[i]) * outside[i] / on;
      consider(on, g);
    } else {
      int axis = 0;
      q.maxCoeff(&axis);
      Vec3d g = Vec3d::Zero();
      g[axis] = Sign(rel[axis]);
      consider(lower_bound, g);
    }
  }
  if (gradient != nullptr) *gradient = best_grad;
  return best;
}

FieldOccupancy::FieldOccupancy(const DistanceField& field, const Aabb& bounds, double safety_radius_m)
    : field_(&field), bounds_(bounds), known_(bounds), safety_radius_m_(safety_radius_m) {
  if (bounds.IsEmpty()) throw std::invalid_argument("FieldOccupancy: bounds are empty");
  if (!(safety_radius_m >= 0.0)) {
    throw std::invalid_argument(fmt::format("FieldOccupancy: safety_radius_m must be >= 0, got {}", safety_radius_m));
  }
}

bool FieldOccupancy::IsFree(const Vec3d& p_W) const {
  return bounds_.Contains(p_W) && known_.Contains(p_W) && field_->Distance(p_W, nullptr) > safety_radius_m_;
}

bool FieldOccupancy::IsKnown(const Vec3d& p_W) const { return known_.Contains(p_W); }

VoxelGridOccupancy::VoxelGridOccupancy(const DistanceField& field, const Aabb& bounds, double resolution_m,
                                       double safety_radius_m, const Aabb& known_region)
    : bounds_(bounds), resolution_m_(resolution_m) {
  if (bounds.IsEmpty()) throw std::invalid_argument("VoxelGridOccupancy: bounds are empty");
  if (!(resolution_m > 0.0)) {
    throw std::invalid_argument(fmt::format("VoxelGridOccupancy: resolution_m must be > 0, got {}", resolution_m));
  }
  if (!(safety_radius_m >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("VoxelGridOccupancy: safety_radius_m must be >= 0, got {}", safety_radius_m));
  }
  const Vec3d extent = bounds.Size() / resolution_m;
  for (int i = 0; i < 3; ++i) size_[i] = std::max(1, static_cast<int>(std::ceil(extent[i] - 1e-9)));
  const double n = static_cast<double>(size_[0]) * size_[1] * size_[2];
  if (n > 64.0e6) {
    throw std::invalid_argument(fmt::format("VoxelGridOccupancy: {} voxels exceed the 64 M limit", n));
  }
  const bool all_known = known_region.IsEmpty();
  const double inflation = safety_radius_m + 0.5 * std::sqrt(3.0) * resolution_m;
  cells_.assign(static_cast<std::size_t>(n), kUnknown);
  std::size_t k = 0;
  for (int z = 0; z < size_[2]; ++z) {
    for (int y = 0; y < size_[1]; ++y) {
      for (int x = 0; x < size_[0]; ++x, ++k) {
        const Vec3d c = bounds.min + resolution_m * (Vec3d(x, y, z) + Vec3d::Constant(0.5));
        if (!all_known && !known_region.Contains(c)) continue;
        cells_[k] = field.Distance(c, nullptr) > inflation ? kFree : kOccupied;
      }
    }
  }
}

bool VoxelGridOccupancy::Index(const Vec3d& p_W, std::int64_t* index) const {
  if (!bounds_.Contains(p_W)) return false;
  Vec3i v;
  for (int i = 0; i < 3; ++i) {
    v[i] = std::min(size_[i] - 1, static_cast<int>(std::floor((p_W[i] - bounds_.min[i]) / resolution_m_)));
  }
  *index = (static_cast<std::int64_t>(v.z()) * size_.y() + v.y()) * size_.x() + v.x();
  return true;
}

bool VoxelGridOccupancy::IsFree(const Vec3d& p_W) const {
  std::int64_t i = 0;
  return Index(p_W, &i) && cells_[static_cast<std::size_t>(i)] == kFree;
}

bool VoxelGridOccupancy::IsKnown(const Vec3d& p_W) const {
  std::int64_t i = 0;
  return Index(p_W, &i) && cells_[static_cast<std::size_t>(i)] != kUnknown;
}

std::string ClutterFieldOptions::Validate() const {
  if (region_min_xyz_m.size() != 3 || region_max_xyz_m.size() != 3) {
    return fmt::format("region_min_xyz_m and region_max_xyz_m need 3 numbers, got {} and {}", region_min_xyz_m.size(),
                       region_max_xyz_m.size());
  }
  for (int i = 0; i < 3; ++i) {
    if (!(region_min_xyz_m[i] < region_max_xyz_m[i])) {
      return fmt::format("region_min_xyz_m[{}] = {}: must be below region_max_xyz_m[{}] = {}", i, region_min_xyz_m[i],
                         i, region_max_xyz_m[i]);
    }
  }
  if (num_poles < 0 || num_trees < 0 || num_boxes < 0) {
    return fmt::format("counts must be >= 0, got poles {} trees {} boxes {}", num_poles, num_trees, num_boxes);
  }
  if (!(pole_min_radius_m > 0.0 && pole_min_radius_m <= pole_max_radius_m)) {
    return fmt::format("need 0 < pole_min_radius_m <= pole_max_radius_m, got {} and {}", pole_min_radius_m, pole_max_radius_m);
  }
  if (!(trunk_min_radius_m > 0.0 && trunk_min_radius_m <= trunk_max_radius_m)) {
    return fmt::format("need 0 < trunk_min_radius_m <= trunk_max_radius_m, got {} and {}", trunk_min_radius_m,
                       trunk_max_radius_m);
  }
  if (!(crown_min_radius_m > 0.0 && crown_min_radius_m <= crown_max_radius_m)) {
    return fmt::format("need 0 < crown_min_radius_m <= crown_max_radius_m, got {} and {}", crown_min_radius_m,
                       crown_max_radius_m);
  }
  if (!(box_max_size_m > 0.0)) return FieldError("box_max_size_m", box_max_size_m, "must be > 0");
  if (keep_clear_points_xyz.size() % 3 != 0) {
    return fmt::format("keep_clear_points_xyz must hold x, y, z triples, got {} numbers", keep_clear_points_xyz.size());
  }
  if (!(keep_clear_radius_m >= 0.0)) return FieldError("keep_clear_radius_m", keep_clear_radius_m, "must be >= 0");
  return "";
}

void VisitFields(FieldVisitor& v, ClutterFieldOptions& o) {
  v.Field("region_min_xyz_m", &o.region_min_xyz_m, "lower corner of the cluttered region [m]");
  v.Field("region_max_xyz_m", &o.region_max_xyz_m, "upper corner of the cluttered region [m]");
  v.Field("num_poles", &o.num_poles, "thin vertical poles");
  v.Field("pole_min_radius_m", &o.pole_min_radius_m, "pole radius range [m]");
  v.Field("pole_max_radius_m", &o.pole_max_radius_m, "pole radius range [m]");
  v.Field("num_trees", &o.num_trees, "trees (trunk cylinder + crown sphere)");
  v.Field("trunk_min_radius_m", &o.trunk_min_radius_m, "trunk radius range [m]");
  v.Field("trunk_max_radius_m", &o.trunk_max_radius_m, "trunk radius range [m]");
  v.Field("crown_min_radius_m", &o.crown_min_radius_m, "crown radius range [m]");
  v.Field("crown_max_radius_m", &o.crown_max_radius_m, "crown radius range [m]");
  v.Field("num_boxes", &o.num_boxes, "boxes standing on the ground");
  v.Field("box_max_size_m", &o.box_max_size_m, "largest box edge [m]");
  v.Field("ground_z_m", &o.ground_z_m, "ground height [m]");
  v.Field("keep_clear_points_xyz", &o.keep_clear_points_xyz, "x, y, z triples kept free of solids");
  v.Field("keep_clear_radius_m", &o.keep_clear_radius_m, "free radius around keep-clear points [m]");
}

AnalyticDistanceField MakeClutterField(const ClutterFieldOptions& o, Rng* rng) {
  if (const std::string why = o.Validate(); !why.empty()) throw std::invalid_argument("ClutterFieldOptions: " + why);
  AnalyticDistanceField field;
  field.SetGround(o.ground_z_m);
  auto clear_of_keep_points = [&](const AnalyticDistanceField& solid) {
    for (std::size_t i = 0; i + 2 < o.keep_clear_points_xyz.size(); i += 3) {
      const Vec3d p(o.keep_clear_points_xyz[i], o.keep_clear_points_xyz[i + 1], o.keep_clear_points_xyz[i + 2]);
      if (solid.Distance(p, nullptr) < o.keep_clear_radius_m) return false;
    }
    return true;
  };
  const Vec3d lo(o.region_min_xyz_m[0], o.region_min_xyz_m[1], o.region_min_xyz_m[2]);
  const Vec3d hi(o.region_max_xyz_m[0], o.region_max_xyz_m[1], o.region_max_xyz_m[2]);
  const double top = hi.z();
  constexpr int kAttempts = 50;
  for (int i = 0; i < o.num_poles; ++i) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const Vec2d xy(rng->Uniform(lo.x(), hi.x()), rng->Uniform(lo.y(), hi.y()));
      const double r = rng->Uniform(o.pole_min_radius_m, o.pole_max_radius_m);
      AnalyticDistanceField solid;
      solid.AddCylinder(xy, o.ground_z_m - 1.0, top + 2.0, r);
      if (!clear_of_keep_points(solid)) continue;
      field.AddCylinder(xy, o.ground_z_m - 1.0, top + 2.0, r);
      break;
    }
  }
  for (int i = 0; i < o.num_trees; ++i) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const Vec2d xy(rng->Uniform(lo.x(), hi.x()), rng->Uniform(lo.y(), hi.y()));
      const double trunk_r = rng->Uniform(o.trunk_min_radius_m, o.trunk_max_radius_m);
      const double crown_r = rng->Uniform(o.crown_min_radius_m, o.crown_max_radius_m);
      const double trunk_top = o.ground_z_m + rng->Uniform(2.0, 3.5);
      const Vec3d crown_c(xy.x(), xy.y(), trunk_top + 0.6 * crown_r);
      AnalyticDistanceField solid;
      solid.AddCylinder(xy, o.ground_z_m - 1.0, trunk_top, trunk_r);
      solid.AddSphere(crown_c, crown_r);
      if (!clear_of_keep_points(solid)) continue;
      field.AddCylinder(xy, o.ground_z_m - 1.0, trunk_top, trunk_r);
      field.AddSphere(crown_c, crown_r);
      break;
    }
  }
  for (int i = 0; i < o.num_boxes; ++i) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const Vec3d c(rng->Uniform(lo.x(), hi.x()), rng->Uniform(lo.y(), hi.y()), o.ground_z_m);
      const Vec3d size(rng->Uniform(0.3, o.box_max_size_m), rng->Uniform(0.3, o.box_max_size_m),
                       rng->Uniform(0.5, 2.0 * o.box_max_size_m));
      const Aabb box(Vec3d(c.x() - 0.5 * size.x(), c.y() - 0.5 * size.y(), o.ground_z_m - 0.5),
                     Vec3d(c.x() + 0.5 * size.x(), c.y() + 0.5 * size.y(), o.ground_z_m + size.z()));
      AnalyticDistanceField solid;
      solid.AddBox(box);
      if (!clear_of_keep_points(solid)) continue;
      field.AddBox(box);
      break;
    }
  }
  return field;
}

}  // namespace airhunt::planning
