#include "airhunt/mission/episode_observer.hpp"

namespace airhunt::mission {

std::string TransitionReason(Phase from, const PhaseStep& step) {
  if (step.ending) return EndingName(*step.ending);
  if (from == Phase::kInitialise && step.phase == Phase::kSearch) return "initial rotation done";
  if (step.phase == Phase::kNavigate) return "target verified";
  return std::string(PhaseName(from)) + " -> " + PhaseName(step.phase);
}

Result<std::vector<perception::Detection>> ObservedDetector::Detect(const perception::CameraFrame& frame,
                                                                    std::span<const std::string> categories) {
  Result<std::vector<perception::Detection>> out = inner_->Detect(frame, categories);
  if (observer_ != nullptr && out.ok()) observer_->OnDetections(frame, *out);
  return out;
}

}  // namespace airhunt::mission
