#pragma once
/// @file
/// A depth image as a range scan for the occupancy map: the authors' release maps occupancy from
/// its three depth cameras (25 m) besides the LiDAR; the paper names only the 10 m LiDAR. The
/// cameras see farther and wider than the LiDAR's -40°..+19° cone, so the known-free space
/// grows faster and the frontiers stand where the map really ends.
///
/// Pixels without depth (sky, nothing within the camera's depth range) are skipped: a real
/// stereo or ToF camera reports nothing there, which is no evidence of free space. Returns
/// beyond `range_m` clear the ray up to `range_m` and mark no hit (map::Scan's no-return rule).

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/perception/camera_frame.hpp"

namespace airhunt::perception {

struct DepthScanOptions {
  /// Integrate the cameras' depth into the occupancy map (false: LiDAR only, the paper).
  bool enabled = false;
  /// Farthest return that marks a hit [m]; farther returns only clear the ray up to it. 25 m: the
  /// authors' release.
  double range_m = 25.0;
  /// Every stride-th pixel in u and v becomes a ray. 3 on the 96 x 56 mission cameras: 32 x 19
  /// rays per image, 1824 per rig frame, at 2 Hz about half the LiDAR's rays per second.
  int stride_px = 3;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, DepthScanOptions& o);

/// The scan of `frame`'s depth at `options` (origin: the camera centre). Requires
/// options.Validate() == "" and frame.Validate() == "".
[[nodiscard]] map::Scan DepthScan(const CameraFrame& frame, const DepthScanOptions& options);

}  // namespace airhunt::perception
