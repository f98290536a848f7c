#pragma once
// Hand-made camera frames for perception tests: a camera at p_W looking horizontally along +x
// (image right = -y, image down = -z), so a pixel's z-depth is its world x distance.

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/map/camera.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"

namespace airhunt::perception::testing {

inline CameraFrame FlatFrame(int width, int height, float depth_m, const Vec3d& p_W = Vec3d(0, 0, 10), double t_s = 0.0,
                             double f_px = 100.0) {
  CameraFrame frame;
  frame.camera = "front";
  frame.t_s = t_s;
  frame.intrinsics.width = width;
  frame.intrinsics.height = height;
  frame.intrinsics.fx = f_px;
  frame.intrinsics.fy = f_px;
  frame.intrinsics.cx = 0.5 * width;
  frame.intrinsics.cy = 0.5 * height;
  frame.X_WC = map::CameraPoseLookingAlong(p_W, 0.0);
  frame.depth_m.assign(static_cast<std::size_t>(width) * height, depth_m);
  frame.rgb.assign(3 * static_cast<std::size_t>(width) * height, 100);
  return frame;
}

// The pixel indices of the block [u0, u1) x [v0, v1).
inline std::vector<std::uint32_t> Block(const CameraFrame& frame, int u0, int v0, int u1, int v1) {
  std::vector<std::uint32_t> mask;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) mask.push_back(static_cast<std::uint32_t>(frame.Index(u, v)));
  }
  return mask;
}

inline Detection MakeDetection(const CameraFrame& frame, std::string category, std::vector<std::uint32_t> mask,
                               double score) {
  Detection d;
  d.category = std::move(category);
  d.box = BoxOfMask(mask, frame.width());
  d.mask = std::move(mask);
  d.score = score;
  d.camera = frame.camera;
  d.stamp_s = frame.t_s;
  return d;
}

}  // namespace airhunt::perception::testing
