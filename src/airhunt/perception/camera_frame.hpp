#pragma once
/// @file
/// A camera frame as the perception pathway sees it: RGB, z-depth, intrinsics and pose, and —
/// when the source knows them (the simulator) — per-pixel class and instance labels. This type
/// knows nothing of the simulator; `sim::ToCameraFrame` converts a rendered `sim::CameraImage`.
///
/// Frames follow map/camera.hpp: camera C is OpenCV-style (x right, y down, z forward), X_WC maps
/// C into the z-up world W. Arrays are row-major (index v * width + u), row 0 at the top.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::perception {

/// Per-pixel labels of a frame, each width*height long: the semantic class of the surface seen
/// (world::Label values: surface classes below 64, object categories from 64 on; 0 = sky) and the
/// object instance id (0 = terrain / sky / nothing).
struct FrameLabels {
  std::vector<std::uint32_t> class_ids;
  std::vector<std::uint32_t> instance_ids;
};

/// One image of one camera.
struct CameraFrame {
  std::string camera;              ///< "front", "left", "right"
  double t_s = 0.0;                ///< when it was taken
  map::PinholeCamera intrinsics;   ///< width/height are the image size
  Iso3d X_WC = Iso3d::Identity();  ///< camera pose in the world
  std::vector<float> depth_m;      ///< z-depth [m]; 0 = no return (sky, beyond range)
  std::vector<std::uint8_t> rgb;   ///< width * height * 3
  std::optional<FrameLabels> labels;

  [[nodiscard]] int width() const { return intrinsics.width; }
  [[nodiscard]] int height() const { return intrinsics.height; }
  [[nodiscard]] std::size_t PixelCount() const {
    return static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  }
  [[nodiscard]] std::size_t Index(int u, int v) const { return static_cast<std::size_t>(v) * intrinsics.width + u; }

  /// World point seen at pixel (u, v) through its centre, using its depth; nullopt for no depth
  /// or a pixel outside the image.
  [[nodiscard]] std::optional<Vec3d> Unproject(int u, int v) const;

  /// "" when the arrays agree with the intrinsics (depth and labels width*height, rgb 3x that,
  /// rgb may be empty), else what is wrong, quoting the sizes.
  [[nodiscard]] std::string Validate() const;
};

/// The frame as a VLM image: RGB plus its labels (a simulated VLM reads those; a real one ignores
/// them). An empty rgb becomes a mid-grey image so the request stays valid.
[[nodiscard]] reasoning::Image ToVlmImage(const CameraFrame& frame);

}  // namespace airhunt::perception
