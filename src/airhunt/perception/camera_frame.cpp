#include "airhunt/perception/camera_frame.hpp"

#include <fmt/format.h>

namespace airhunt::perception {

std::optional<Vec3d> CameraFrame::Unproject(int u, int v) const {
  if (u < 0 || v < 0 || u >= intrinsics.width || v >= intrinsics.height) return std::nullopt;
  const std::size_t i = Index(u, v);
  if (i >= depth_m.size()) return std::nullopt;
  const double z = depth_m[i];
  if (!(z > 0.0) || !std::isfinite(z)) return std::nullopt;
  const Vec3d p_C = intrinsics.RayThroughPixel(u + 0.5, v + 0.5) * z;
  return X_WC * p_C;
}

std::string CameraFrame::Validate() const {
  if (std::string why = intrinsics.Validate(); !why.empty()) return "intrinsics: " + why;
  const std::size_t n = PixelCount();
  if (depth_m.size() != n) {
    return fmt::format("depth_m has {} values, expected width*height = {}x{} = {}", depth_m.size(), width(), height(), n);
  }
  if (!rgb.empty() && rgb.size() != 3 * n) {
    return fmt::format("rgb has {} bytes, expected 3*width*height = {}", rgb.size(), 3 * n);
  }
  if (labels) {
    if (labels->class_ids.size() != n) {
      return fmt::format("labels.class_ids has {} values, expected {}", labels->class_ids.size(), n);
    }
    if (labels->instance_ids.size() != n) {
      return fmt::format("labels.instance_ids has {} values, expected {}", labels->instance_ids.size(), n);
    }
  }
  return "";
}

reasoning::Image ToVlmImage(const CameraFrame& frame) {
  reasoning::Image image;
  image.width = frame.width();
  image.height = frame.height();
  if (frame.rgb.size() == 3 * frame.PixelCount()) {
    image.rgb = frame.rgb;
  } else {
    image.rgb.assign(3 * frame.PixelCount(), 128);
  }
  if (frame.labels) {
    image.labels = reasoning::PixelLabels{frame.labels->class_ids, frame.labels->instance_ids};
  }
  return image;
}

}  // namespace airhunt::perception
