#include "airhunt/perception/depth_scan.hpp"

#include <cmath>

#include <fmt/format.h>

namespace airhunt::perception {

std::string DepthScanOptions::Validate() const {
  if (!(range_m > 0.0) || !(range_m <= 1000.0)) return fmt::format("range_m = {}: must be in (0, 1000]", range_m);
  if (stride_px < 1 || stride_px > 4096) return fmt::format("stride_px = {}: must be in [1, 4096]", stride_px);
  return "";
}

void VisitFields(FieldVisitor& v, DepthScanOptions& o) {
  v.Field("enabled", &o.enabled, "integrate the cameras' depth into the occupancy map (false: LiDAR only, the paper)");
  v.Field("range_m", &o.range_m, "farthest depth return that marks a hit; farther ones clear the ray up to it [m]");
  v.Field("stride_px", &o.stride_px, "every stride-th pixel in u and v becomes a ray");
}

map::Scan DepthScan(const CameraFrame& frame, const DepthScanOptions& options) {
  map::Scan scan;
  const Vec3d origin = frame.X_WC.translation();
  scan.origin_W = origin.cast<float>();
  scan.max_range_m = static_cast<float>(options.range_m);
  const int s = options.stride_px;
  scan.points_W.reserve(static_cast<std::size_t>((frame.width() / s + 1) * (frame.height() / s + 1)));
  // Pixels centred in their stride cell, so a stride of 3 samples columns 1, 4, 7, ...
  for (int v = s / 2; v < frame.height(); v += s) {
    for (int u = s / 2; u < frame.width(); u += s) {
      if (const std::optional<Vec3d> p = frame.Unproject(u, v)) scan.points_W.push_back(p->cast<float>());
    }
  }
  return scan;
}

}  // namespace airhunt::perception
