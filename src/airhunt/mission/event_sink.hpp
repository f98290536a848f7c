#pragma once
/// @file
/// The one place a running episode reports what happened: every event goes to the untyped event
/// stream (RunHooks::on_event, the `--events` log) and, where there is one, to the typed observer
/// (MissionObserver, the replay recorder), in simulated-time order. Both may be absent. The
/// sink also remembers what it has already shown, so the dispatcher's log and the pathway's
/// rejections are each reported exactly once however often the runner asks.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "airhunt/reasoning/dispatcher.hpp"

namespace airhunt::mission {

class MissionObserver;  // mission_observer.hpp

/// One untyped event of a running episode.
struct EpisodeEvent {
  double t_s = 0.0;
  std::string kind;        ///< "pose", "state", "vlm_query", "vlm_answer", "tour", "detection", ...
  nlohmann::json payload;
};

class EventSink {
 public:
  using EventFn = std::function<void(const EpisodeEvent&)>;
  /// Either may be empty / null; `observer` must outlive the sink.
  EventSink(EventFn on_event, MissionObserver* observer) : on_event_(std::move(on_event)), observer_(observer) {}

  /// An untyped event (no-op without on_event).
  void Emit(double t_s, const char* kind, nlohmann::json payload) const;
  /// The typed observer, or null: for the calls that have no untyped twin.
  [[nodiscard]] MissionObserver* observer() const { return observer_; }

  /// A state-machine transition: the "state" event, then OnTransition with its reason.
  void Transition(double t_s, std::string_view from, std::string_view to, std::string_view reason) const;
  /// Dispatcher log entries not shown yet go to OnVlmQuery, in order, each once.
  void ShowNewQueries(std::span<const reasoning::QueryLogRecord> log);
  /// Rejected object ids not reported yet become "rejected" events naming `by` (the path that
  /// made them: "confirmation", "clear_views"), in order, each once.
  void ReportNewRejections(double t_s, std::span<const std::int64_t> rejected, const char* by);

 private:
  EventFn on_event_;
  MissionObserver* observer_;
  std::size_t shown_queries_ = 0;
  std::size_t reported_rejections_ = 0;
};

}  // namespace airhunt::mission
