#include "airhunt/perception/object_position.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace airhunt::perception {
namespace {

double MedianInPlace(std::vector<double>& values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

std::string ObjectPositionOptions::Validate() const {
  if (min_points < 1) return fmt::format("min_points = {}: must be >= 1", min_points);
  if (!(max_depth_m > 0.0) || !std::isfinite(max_depth_m)) {
    return fmt::format("max_depth_m = {}: must be finite and > 0", max_depth_m);
  }
  return "";
}

void VisitFields(FieldVisitor& v, ObjectPositionOptions& o) {
  v.Field("min_points", &o.min_points, "fewest mask pixels with depth that give a position");
  v.Field("max_depth_m", &o.max_depth_m, "mask pixels deeper than this are ignored [m]");
}

Result<ObjectPosition> EstimateObjectPosition(const Detection& detection, const CameraFrame& frame,
                                              const ObjectPositionOptions& options) {
  const std::size_t n = frame.PixelCount();
  if (frame.depth_m.size() != n) {
    return InvalidArgument(fmt::format("frame '{}': depth_m has {} values, expected {}", frame.camera,
                                       frame.depth_m.size(), n));
  }
  std::vector<double> xs, ys, zs;
  xs.reserve(detection.mask.size());
  ys.reserve(detection.mask.size());
  zs.reserve(detection.mask.size());
  std::vector<Vec3d> points;
  points.reserve(detection.mask.size());
  const int w = frame.width();
  for (std::uint32_t i : detection.mask) {
    if (i >= n) {
      return InvalidArgument(fmt::format("detection '{}': mask pixel index {} is outside the {}x{} frame",
                                         detection.category, i, frame.width(), frame.height()));
    }
    const float z = frame.depth_m[i];
    if (!(z > 0.0f) || z > options.max_depth_m) continue;
    const std::optional<Vec3d> p = frame.Unproject(static_cast<int>(i % w), static_cast<int>(i / w));
    if (!p) continue;
    points.push_back(*p);
    xs.push_back(p->x());
    ys.push_back(p->y());
    zs.push_back(p->z());
  }
  if (static_cast<int>(points.size()) < options.min_points) {
    return NotFound(fmt::format("detection '{}': {} mask pixels with depth, need {}", detection.category,
                                points.size(), options.min_points));
  }
  ObjectPosition out;
  out.p_W = Vec3d(MedianInPlace(xs), MedianInPlace(ys), MedianInPlace(zs));
  out.points_used = static_cast<int>(points.size());
  std::vector<double> distances;
  distances.reserve(points.size());
  for (const Vec3d& p : points) distances.push_back((p - out.p_W).norm());
  out.spread_m = MedianInPlace(distances);
  out.range_m = (out.p_W - frame.X_WC.translation()).norm();
  return out;
}

}  // namespace airhunt::perception
