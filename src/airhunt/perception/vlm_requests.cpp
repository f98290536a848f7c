#include "airhunt/perception/vlm_requests.hpp"

#include <algorithm>

namespace airhunt::perception {

reasoning::Task1Request MakeTask1Request(const std::string& instruction, std::span<const CoverageKeyframe> batch) {
  reasoning::Task1Request request;
  request.instruction = instruction;
  request.keyframes.reserve(batch.size());
  for (const CoverageKeyframe& k : batch) {
    request.keyframes.push_back(reasoning::Keyframe{k.id, k.frame.t_s, ToVlmImage(k.frame)});
  }
  return request;
}

reasoning::Task2Request MakeTask2Request(const std::string& instruction, std::span<const TaskKeyframe> batch) {
  reasoning::Task2Request request;
  request.instruction = instruction;
  request.keyframes.reserve(batch.size());
  for (const TaskKeyframe& k : batch) {
    reasoning::TaskKeyframe out;
    out.keyframe = reasoning::Keyframe{k.id, k.frame.t_s, ToVlmImage(k.frame)};
    for (std::size_t i = 0; i < k.detections.size(); ++i) {
      const Detection& d = k.detections[i];
      auto same = std::find_if(out.candidates.begin(), out.candidates.end(),
                               [&](const reasoning::CandidateObject& c) { return c.id == k.object_ids[i]; });
      reasoning::CandidateObject c{k.object_ids[i], d.category, d.box, std::clamp(d.score, 0.0, 1.0)};
      if (same == out.candidates.end()) {
        out.candidates.push_back(std::move(c));
      } else if (c.score > same->score) {
        *same = std::move(c);
      }
    }
    request.keyframes.push_back(std::move(out));
  }
  return request;
}

}  // namespace airhunt::perception
