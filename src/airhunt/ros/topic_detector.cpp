#include "airhunt/ros/topic_detector.hpp"

#include <algorithm>
#include <cmath>

namespace airhunt::ros1 {

void TopicDetector::Set(const std::string& camera, double t_s, std::vector<perception::Detection> detections) {
  latest_[camera] = Entry{t_s, std::move(detections)};
}

Result<std::vector<perception::Detection>> TopicDetector::Detect(const perception::CameraFrame& frame,
                                                                 std::span<const std::string> categories) {
  std::vector<perception::Detection> out;
  const auto it = latest_.find(frame.camera);
  if (it == latest_.end() || std::abs(it->second.t_s - frame.t_s) > 1e-3) return out;
  for (const perception::Detection& d : it->second.detections) {
    if (!categories.empty() && std::find(categories.begin(), categories.end(), d.category) == categories.end()) continue;
    perception::Detection copy = d;
    copy.camera = frame.camera;
    copy.stamp_s = frame.t_s;
    // A box without a mask (a plain box detector): the box's pixels stand in for the mask.
    if (copy.mask.empty()) {
      const int x0 = std::clamp(static_cast<int>(std::floor(copy.box.x_min)), 0, frame.width());
      const int x1 = std::clamp(static_cast<int>(std::ceil(copy.box.x_max)), 0, frame.width());
      const int y0 = std::clamp(static_cast<int>(std::floor(copy.box.y_min)), 0, frame.height());
      const int y1 = std::clamp(static_cast<int>(std::ceil(copy.box.y_max)), 0, frame.height());
      for (int v = y0; v < y1; ++v) {
        for (int u = x0; u < x1; ++u) copy.mask.push_back(static_cast<std::uint32_t>(frame.Index(u, v)));
      }
    } else {
      const std::uint32_t n = static_cast<std::uint32_t>(frame.PixelCount());
      copy.mask.erase(std::remove_if(copy.mask.begin(), copy.mask.end(), [n](std::uint32_t i) { return i >= n; }),
                      copy.mask.end());
    }
    if (copy.mask.empty()) continue;
    out.push_back(std::move(copy));
  }
  return out;
}

}  // namespace airhunt::ros1
