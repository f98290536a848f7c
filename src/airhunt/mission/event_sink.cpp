#include "airhunt/mission/event_sink.hpp"

#include "airhunt/mission/mission_observer.hpp"

namespace airhunt::mission {

void EventSink::Emit(double t_s, const char* kind, nlohmann::json payload) const {
  if (on_event_) on_event_(EpisodeEvent{t_s, kind, std::move(payload)});
}

void EventSink::Transition(double t_s, std::string_view from, std::string_view to, std::string_view reason) const {
  Emit(t_s, "state", {{"from", from}, {"to", to}});
  if (observer_ != nullptr) observer_->OnTransition(t_s, from, to, reason);
}

void EventSink::ShowNewQueries(std::span<const reasoning::QueryLogRecord> log) {
  // Without an observer nothing is shown, and nothing counts as shown (as before the sink).
  for (; observer_ != nullptr && shown_queries_ < log.size(); ++shown_queries_) observer_->OnVlmQuery(log[shown_queries_]);
}

void EventSink::ReportNewRejections(double t_s, std::span<const std::int64_t> rejected, const char* by) {
  for (; reported_rejections_ < rejected.size(); ++reported_rejections_) {
    Emit(t_s, "rejected", {{"object_id", rejected[reported_rejections_]}, {"by", by}});
  }
}

}  // namespace airhunt::mission
