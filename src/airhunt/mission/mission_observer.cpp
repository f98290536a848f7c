#include "airhunt/mission/mission_observer.hpp"

namespace airhunt::mission {

std::string TransitionReason(Phase from, const PhaseStep& step) {
  if (step.ending) return EndingName(*step.ending);
  if (from == Phase::kInitialise && step.phase == Phase::kSearch) return "initial rotation done";
  if (step.phase == Phase::kNavigate) return "target verified";
  return std::string(PhaseName(from)) + " -> " + PhaseName(step.phase);
}

reasoning::BackendReply ObservedVlmBackend::Answer(const reasoning::VlmRequest& request, double send_time_s,
                                                   std::stop_token stop) {
  if (observer_ != nullptr) observer_->OnVlmRequest(send_time_s, request);
  return inner_->Answer(request, send_time_s, std::move(stop));
}

}  // namespace airhunt::mission
