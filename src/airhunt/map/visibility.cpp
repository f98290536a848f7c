#include "airhunt/map/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace airhunt::map {

std::string VisibilityOptions::Validate() const {
  std::ostringstream s;
  if (rays_x < 1 || rays_x > 4096) s << "rays_x = " << rays_x << ": must be in [1, 4096]";
  else if (rays_y < 1 || rays_y > 4096) s << "rays_y = " << rays_y << ": must be in [1, 4096]";
  else if (!(max_range_m > 0.0 && max_range_m <= 1000.0)) s << "max_range_m = " << max_range_m << ": must be in (0, 1000]";
  return s.str();
}

void VisitFields(FieldVisitor& v, VisibilityOptions& o) {
  v.Field("rays_x", &o.rays_x, "ray grid columns across the image");
  v.Field("rays_y", &o.rays_y, "ray grid rows across the image");
  v.Field("max_range_m", &o.max_range_m, "ray length [m]");
}

VisibilityResult ComputeVisibility(const OccupancyMap& map, const Iso3d& X_WC, const PinholeCamera& camera,
                                   const VisibilityOptions& options) {
  VisibilityResult r;
  if (const std::string why = options.Validate(); !why.empty()) {
    r.status = InvalidArgument("VisibilityOptions: " + why);
    return r;
  }
  if (const std::string why = camera.Validate(); !why.empty()) {
    r.status = InvalidArgument("camera: " + why);
    return r;
  }
  const Mat3d R_WC = X_WC.linear();
  const Vec3d p_WC = X_WC.translation();
  if (!R_WC.allFinite() || !map.geometry().IsRepresentable(p_WC)) {
    r.status = InvalidArgument("X_WC must be finite and inside the grid");
    return r;
  }
  r.set.keys.reserve(static_cast<std::size_t>(options.rays_x) * options.rays_y);
  for (int j = 0; j < options.rays_y; ++j) {
    for (int i = 0; i < options.rays_x; ++i) {
      const double u = (i + 0.5) * camera.width / options.rays_x;
      const double v = (j + 0.5) * camera.height / options.rays_y;
      const RaycastHit hit = map.CastRay(p_WC, R_WC * camera.RayThroughPixel(u, v), options.max_range_m);
      ++r.rays_cast;
      if (!hit.hit) continue;
      ++r.rays_hit;
      r.set.keys.push_back(PackIndex(hit.key));
    }
  }
  std::sort(r.set.keys.begin(), r.set.keys.end());
  r.set.keys.erase(std::unique(r.set.keys.begin(), r.set.keys.end()), r.set.keys.end());
  return r;
}

VisibilitySet VisibilityFromPoints(const VoxelGeometry& geometry, const std::vector<Vec3f>& points_W) {
  VisibilitySet s;
  s.keys.reserve(points_W.size());
  for (const Vec3f& p : points_W) {
    const Vec3d q = p.cast<double>();
    if (!geometry.IsRepresentable(q)) continue;
    s.keys.push_back(PackIndex(geometry.KeyOf(q)));
  }
  std::sort(s.keys.begin(), s.keys.end());
  s.keys.erase(std::unique(s.keys.begin(), s.keys.end()), s.keys.end());
  return s;
}

std::size_t IntersectionSize(const VisibilitySet& a, const VisibilitySet& b) {
  std::size_t n = 0;
  auto i = a.keys.begin();
  auto j = b.keys.begin();
  while (i != a.keys.end() && j != b.keys.end()) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++n;
      ++i;
      ++j;
    }
  }
  return n;
}

double OverlapRatio(const VisibilitySet& current, const VisibilitySet& keyframe) {
  if (current.empty()) return 1.0;
  return static_cast<double>(IntersectionSize(current, keyframe)) / static_cast<double>(current.size());
}

}  // namespace airhunt::map
