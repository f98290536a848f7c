#include "airhunt/harness/ground_truth_detector.hpp"

namespace airhunt::harness {

Result<std::vector<perception::Detection>> GroundTruthDetector::Detect(const perception::CameraFrame& frame,
                                                                       std::span<const std::string> categories) {
  std::vector<std::uint32_t> instances;
  Result<std::vector<perception::Detection>> out = inner_->DetectWithInstances(frame, categories, &instances);
  if (!out.ok()) return out;
  for (std::size_t i = 0; i < out->size(); ++i) {
    perception::Detection& d = (*out)[i];
    d.detection_id = next_id_++;
    if (instances[i] != 0) instance_of_.emplace(d.detection_id, instances[i]);
  }
  if (observer_ != nullptr) observer_->OnDetections(frame, *out, instances);
  return out;
}

std::uint32_t GroundTruthDetector::InstanceOf(std::uint64_t detection_id) const {
  const auto it = instance_of_.find(detection_id);
  return it == instance_of_.end() ? 0 : it->second;
}

}  // namespace airhunt::harness
