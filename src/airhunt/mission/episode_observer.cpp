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

reasoning::BackendReply ObservedVlmBackend::Answer(const reasoning::VlmRequest& request, double send_time_s,
                                                   std::stop_token stop) {
  if (observer_ != nullptr) observer_->OnVlmRequest(send_time_s, request);
  return inner_->Answer(request, send_time_s, std::move(stop));
}

}  // namespace airhunt::mission
