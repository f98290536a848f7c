#pragma once
/// @file
/// The detector the ROS node gives the mission: the detections an external open-vocabulary
/// detector node published for a frame (conversions.hpp: the JSON convention), looked up by
/// camera and stamp. The node sets a frame's detections before it hands the frame to the mission.

#include <map>
#include <span>
#include <string>
#include <vector>

#include "airhunt/perception/detection.hpp"

namespace airhunt::ros1 {

class TopicDetector final : public perception::Detector {
 public:
  /// Detections for `camera`'s frame at mission time `t_s` (replaces earlier ones of the camera).
  void Set(const std::string& camera, double t_s, std::vector<perception::Detection> detections);
  /// The detections set for the frame's camera at the frame's time (within 1 ms), of the
  /// requested categories (all when none are requested); none for an unknown frame.
  Result<std::vector<perception::Detection>> Detect(const perception::CameraFrame& frame,
                                                    std::span<const std::string> categories) override;

 private:
  struct Entry {
    double t_s = 0.0;
    std::vector<perception::Detection> detections;
  };
  std::map<std::string, Entry> latest_;
};

}  // namespace airhunt::ros1
