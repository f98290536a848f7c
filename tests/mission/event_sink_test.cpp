#include "airhunt/mission/event_sink.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "airhunt/mission/mission_observer.hpp"

namespace airhunt::mission {
namespace {

class RecordingObserver final : public MissionObserver {
 public:
  void OnTransition(double t_s, std::string_view from, std::string_view to, std::string_view reason) override {
    transitions.push_back(std::to_string(t_s) + " " + std::string(from) + ">" + std::string(to) + " " + std::string(reason));
  }
  void OnVlmQuery(const reasoning::QueryLogRecord& record) override { queries.push_back(record.answer.ticket.id); }
  std::vector<std::string> transitions;
  std::vector<std::uint64_t> queries;
};

reasoning::QueryLogRecord Record(std::uint64_t ticket) {
  reasoning::QueryLogRecord r;
  r.answer.ticket.id = ticket;
  return r;
}

TEST(EventSink, WithoutHooksEverythingIsANoOp) {
  EventSink dut({}, nullptr);
  dut.Emit(1.0, "pose", {{"p", 1}});
  dut.Transition(1.0, "search", "navigate", "target verified");
  const std::vector<reasoning::QueryLogRecord> log{Record(1)};
  dut.ShowNewQueries(log);
  const std::vector<std::int64_t> rejected{7};
  dut.ReportNewRejections(1.0, rejected, "confirmation");
  EXPECT_EQ(dut.observer(), nullptr);
}

// Each rejection is one "rejected" event naming the path that made it, however often the
// runner asks (it asks after every camera tick and every answer poll).
TEST(EventSink, EachRejectionIsReportedOnceWithThePathThatMadeIt) {
  std::vector<EpisodeEvent> seen;
  EventSink dut([&](const EpisodeEvent& e) { seen.push_back(e); }, nullptr);
  std::vector<std::int64_t> rejected{4};
  dut.ReportNewRejections(1.0, rejected, "clear_views");
  dut.ReportNewRejections(1.5, rejected, "confirmation");
  rejected.push_back(9);
  dut.ReportNewRejections(2.0, rejected, "confirmation");
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].kind, "rejected");
  EXPECT_EQ(seen[0].payload["object_id"], 4);
  EXPECT_EQ(seen[0].payload["by"], "clear_views");
  EXPECT_EQ(seen[1].t_s, 2.0);
  EXPECT_EQ(seen[1].payload["object_id"], 9);
  EXPECT_EQ(seen[1].payload["by"], "confirmation");
}

TEST(EventSink, TransitionGoesToTheEventStreamAndTheObserver) {
  std::vector<EpisodeEvent> seen;
  RecordingObserver observer;
  EventSink dut([&](const EpisodeEvent& e) { seen.push_back(e); }, &observer);
  dut.Transition(3.0, "search", "navigate", "target verified");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].kind, "state");
  EXPECT_EQ(seen[0].payload, (nlohmann::json{{"from", "search"}, {"to", "navigate"}}));
  ASSERT_EQ(observer.transitions.size(), 1u);
  EXPECT_EQ(observer.transitions[0], std::to_string(3.0) + " search>navigate target verified");
}

TEST(EventSink, EachQueryIsShownToTheObserverOnceInOrder) {
  RecordingObserver observer;
  EventSink dut({}, &observer);
  std::vector<reasoning::QueryLogRecord> log{Record(1), Record(2)};
  dut.ShowNewQueries(log);
  dut.ShowNewQueries(log);
  log.push_back(Record(3));
  dut.ShowNewQueries(log);
  EXPECT_EQ(observer.queries, (std::vector<std::uint64_t>{1, 2, 3}));
}

}  // namespace
}  // namespace airhunt::mission
