#include "airhunt/reasoning/dispatcher.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "fake_backends.hpp"
#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::GatedBackend;
using testing::ScriptedSimBackend;

TEST(DispatcherOptionsTest, ValidateAndYaml) {
  EXPECT_EQ(DispatcherOptions{}.Validate(), "");
  EXPECT_EQ(DispatcherOptions{}.query_budget, 50);
  DispatcherOptions o;
  o.query_budget = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("query_budget = -1"));
  o = {};
  o.worker_threads = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("worker_threads = 0"));
  ASSERT_TRUE(LoadOptionsFromYaml("query_budget: 12\nworker_threads: 3\n", "d.yaml", &o).ok());
  EXPECT_EQ(o.query_budget, 12);
  EXPECT_EQ(o.worker_threads, 3);
  SteadyClock clock;
  EXPECT_THROW(VlmDispatcher(nullptr, clock, {}), std::invalid_argument);
  DispatcherOptions bad;
  bad.worker_threads = 0;
  EXPECT_THROW(VlmDispatcher(std::make_unique<ScriptedSimBackend>(), clock, bad), std::invalid_argument);
}

TEST(DispatcherTest, BudgetCountsEveryRequestAndRefusesBeyondIt) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  ScriptedSimBackend* sim = backend.get();
  DispatcherOptions o;
  o.query_budget = 3;
  VlmDispatcher dut(std::move(backend), clock, o);
  dut.Submit(testing::MakeTask0(), 0.0);
  dut.Submit(testing::MakeTask1(1), 0.0);
  dut.Submit(testing::MakeTask2(), 0.0);
  EXPECT_EQ(dut.queries_remaining(), 0);
  const Ticket t4 = dut.Submit(testing::MakeTask1(1), 0.5);
  const Ticket t5 = dut.Submit(testing::MakeTask0(), 0.5);
  EXPECT_EQ(dut.queries_used(), 3);
  EXPECT_EQ(sim->calls(), 3);  // refused requests never reach the back end
  // Refusals are delivered at once (their receive time is their send time).
  std::vector<VlmAnswer> now = dut.Poll(0.5);
  ASSERT_EQ(now.size(), 2u);
  EXPECT_EQ(now[0].ticket, t4);
  EXPECT_EQ(now[1].ticket, t5);
  for (const VlmAnswer& a : now) {
    EXPECT_EQ(a.status, QueryStatus::kBudgetExhausted);
    EXPECT_THAT(a.error.message(), HasSubstr("query budget of 3"));
    EXPECT_EQ(a.receive_time_s, 0.5);
  }
  EXPECT_EQ(dut.Poll(5.0).size(), 3u);
}

TEST(DispatcherTest, ZeroBudgetRefusesEverything) {
  SimClock clock;
  DispatcherOptions o;
  o.query_budget = 0;
  VlmDispatcher dut(std::make_unique<ScriptedSimBackend>(), clock, o);
  dut.Submit(testing::MakeTask0(), 1.0);
  std::vector<VlmAnswer> a = dut.Poll(1.0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].status, QueryStatus::kBudgetExhausted);
  EXPECT_STREQ(QueryStatusName(a[0].status), "budget_exhausted");
}

TEST(DispatcherTest, SimulatedAnswersArriveAtTheirReceiveTimeInOrder) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->latency_s = [](int i) { return i == 0 ? 3.0 : 1.0; };
  VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
  const Ticket slow = dut.Submit(testing::MakeTask1(1), 10.0);
  const Ticket fast = dut.Submit(testing::MakeTask1(1), 10.5);
  EXPECT_TRUE(dut.Poll(11.0).empty());
  ASSERT_TRUE(dut.NextDeliveryTime().has_value());
  EXPECT_DOUBLE_EQ(*dut.NextDeliveryTime(), 11.5);
  std::vector<VlmAnswer> first = dut.Poll(11.5);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].ticket, fast);
  EXPECT_DOUBLE_EQ(first[0].send_time_s, 10.5);
  EXPECT_DOUBLE_EQ(first[0].receive_time_s, 11.5);
  std::vector<VlmAnswer> second = dut.Poll(20.0);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].ticket, slow);
  EXPECT_DOUBLE_EQ(second[0].receive_time_s, 13.0);
  EXPECT_FALSE(dut.NextDeliveryTime().has_value());
}

TEST(DispatcherTest, FailedAndInvalidAnswersAreReportedAndTheCallerCarriesOn) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->reply = [](const VlmRequest& r, int i) {
    BackendReply b;
    if (i == 0) b.status = Unavailable("POST x: HTTP 500; giving up after 3 attempts");
    if (i == 1) b.raw_text = R"({"values": [1.7]})";
    if (i == 2) b.raw_text = testing::CannedReply(r);
    return b;
  };
  VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
  dut.Submit(testing::MakeTask1(1), 0.0);
  dut.Submit(testing::MakeTask1(1), 0.1);
  dut.Submit(testing::MakeTask1(1), 0.2);
  std::vector<VlmAnswer> a = dut.Poll(100.0);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].status, QueryStatus::kFailed);
  EXPECT_EQ(a[0].error.code(), StatusCode::kUnavailable);
  EXPECT_EQ(a[1].status, QueryStatus::kInvalidAnswer);
  EXPECT_THAT(a[1].error.message(), HasSubstr("field 'values[0]': 1.7 is outside [0, 1]"));
  EXPECT_EQ(a[1].raw_text, R"({"values": [1.7]})");
  EXPECT_EQ(a[1].task1(), nullptr);
  EXPECT_TRUE(a[2].ok());
  EXPECT_EQ(dut.queries_used(), 3);  // failed queries count too
}

TEST(DispatcherTest, InvalidRequestThrowsAndDoesNotCount) {
  SimClock clock;
  VlmDispatcher dut(std::make_unique<ScriptedSimBackend>(), clock, DispatcherOptions{});
  Task1Request bad = testing::MakeTask1(2);
  bad.keyframes[1].image.rgb.clear();
  EXPECT_THROW(dut.Submit(bad, 0.0), std::invalid_argument);
  EXPECT_EQ(dut.queries_used(), 0);
  EXPECT_EQ(dut.pending(), 0);
}

TEST(DispatcherTest, LogKeepsEveryDeliveredQueryForTheReplay) {
  SimClock clock;
  VlmDispatcher dut(std::make_unique<ScriptedSimBackend>(), clock, DispatcherOptions{});
  dut.Submit(testing::MakeTask1(2), 4.0);
  dut.Submit(testing::MakeTask2(), 4.0);
  (void)dut.Poll(10.0);
  ASSERT_EQ(dut.log().size(), 2u);
  const nlohmann::json j1 = ToJson(dut.log()[0]);
  EXPECT_EQ(j1["ticket"], 1);
  EXPECT_EQ(j1["task"], "task1");
  EXPECT_EQ(j1["status"], "ok");
  EXPECT_DOUBLE_EQ(j1["send_time_s"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j1["receive_time_s"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j1["latency_s"].get<double>(), 1.0);
  EXPECT_EQ(j1["request"]["keyframe_ids"], nlohmann::json::parse("[100, 101]"));
  EXPECT_EQ(j1["answer"]["values"], nlohmann::json::parse("[0.0, 0.1]"));
  EXPECT_EQ(j1["raw_text"], testing::CannedReply(testing::MakeTask1(2)));
  const nlohmann::json j2 = ToJson(dut.log()[1]);
  EXPECT_EQ(j2["task"], "task2");
  EXPECT_EQ(j2["answer"]["found"], true);
  EXPECT_EQ(j2["answer"]["keyframe_index"], 0);
  EXPECT_EQ(j2["answer"]["object_id"], 3);
  EXPECT_EQ(j2["request"]["candidates"][1][0]["id"], 9);
  EXPECT_EQ(dut.TakeLog().size(), 2u);
  EXPECT_TRUE(dut.log().empty());
}

// An episode that ends with a query in flight: the log still holds every counted query.
TEST(DispatcherTest, CloseUnansweredLogsTheQueriesInFlightAndDropsTheirLateAnswers) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->latency_s = [](int i) { return i == 0 ? 1.0 : 5.0; };
  VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
  dut.Submit(testing::MakeTask1(1), 10.0);
  const Ticket late = dut.Submit(testing::MakeTask2(), 10.0);
  ASSERT_EQ(dut.Poll(12.0).size(), 1u);
  EXPECT_EQ(dut.pending(), 1);
  EXPECT_EQ(dut.CloseUnanswered(12.5), 1);
  EXPECT_EQ(dut.pending(), 0);
  ASSERT_EQ(dut.log().size(), 2u);
  EXPECT_EQ(static_cast<int>(dut.log().size()), dut.queries_used());
  const VlmAnswer& closed = dut.log()[1].answer;
  EXPECT_EQ(closed.ticket, late);
  EXPECT_EQ(closed.task, VlmTask::kTask2);
  EXPECT_EQ(closed.status, QueryStatus::kFailed);
  EXPECT_EQ(closed.error.code(), StatusCode::kTimeout);
  EXPECT_DOUBLE_EQ(closed.send_time_s, 10.0);
  EXPECT_DOUBLE_EQ(closed.receive_time_s, 12.5);
  EXPECT_EQ(ToJson(dut.log()[1])["request"]["candidates"][1][0]["id"], 9);
  EXPECT_TRUE(dut.Poll(20.0).empty());  // its answer, due at 15 s, is not delivered
  EXPECT_EQ(dut.log().size(), 2u);
  EXPECT_EQ(dut.CloseUnanswered(21.0), 0);
}

// Regression (issue 23): a back end failing every query had Task 0 re-sent every 0.5 s, and the
// 50-query budget was gone in 24 s. Now each failure in a row doubles the wait before the next
// request is sent (2, 4, 8, ... s, capped at 60 s); a good answer resets it.
TEST(DispatcherTest, FailuresInARowBackOffDoublingUpToTheCap) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->latency_s = [](int) { return 0.5; };
  backend->reply = [](const VlmRequest& r, int i) {
    BackendReply b;
    if (i < 8) b.status = Unavailable("POST x: HTTP 500; giving up after 3 attempts");
    else b.raw_text = testing::CannedReply(r);
    b.usage.http_status = i < 8 ? 500 : 200;
    return b;
  };
  DispatcherOptions o;
  o.failure_backoff_s = 2.0;
  o.max_failure_backoff_s = 16.0;
  VlmDispatcher dut(std::move(backend), clock, o);
  // The pathway's loop: ask again at once whenever the answer failed.
  double now = 0.0;
  std::vector<double> receive;
  while (receive.size() < 10) {
    dut.Submit(testing::MakeTask0(), now);
    const std::optional<double> t = dut.NextDeliveryTime();
    ASSERT_TRUE(t.has_value());
    now = *t;
    const std::vector<VlmAnswer> a = dut.Poll(now);
    ASSERT_EQ(a.size(), 1u);
    receive.push_back(a[0].receive_time_s);
    EXPECT_EQ(a[0].ok(), receive.size() > 8);
  }
  // Gaps: latency 0.5 s plus the back-off after 1..7 failures: 2, 4, 8, 16, 16, 16, 16.
  const std::vector<double> expected_wait = {2, 4, 8, 16, 16, 16, 16, 16};
  for (std::size_t k = 0; k < expected_wait.size(); ++k) {
    EXPECT_DOUBLE_EQ(receive[k + 1] - receive[k], expected_wait[k] + 0.5) << "after failure " << k + 1;
  }
  // After the good answer (the 9th) the next request goes out at once.
  EXPECT_DOUBLE_EQ(receive[9] - receive[8], 0.5);
  EXPECT_EQ(dut.consecutive_failures(), 0);
  EXPECT_EQ(dut.queries_used(), 10);  // failed queries count against the budget, as the paper counts queries
  EXPECT_EQ(dut.error_counts()[VlmErrorKind::kServerError], 8);
  EXPECT_EQ(dut.error_counts().total(), 8);
}

TEST(DispatcherTest, ErrorsAreCountedByKind) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->reply = [](const VlmRequest& r, int i) {
    BackendReply b;
    switch (i) {
      case 0: b.status = Timeout("no reply within 30 s"); break;
      case 1: b.status = Unavailable("connection refused"); break;
      case 2: b.status = Unavailable("HTTP 429"); b.usage.http_status = 429; break;
      case 3: b.status = Unavailable("HTTP 502"); b.usage.http_status = 502; break;
      case 4: b.status = InvalidArgument("HTTP 401"); b.usage.http_status = 401; break;
      case 5: b.status = ParseError("response body is not a JSON object"); b.usage.http_status = 200; break;
      case 6: b.raw_text = R"({"value": 0.5})"; break;
      default: b.raw_text = testing::CannedReply(r); break;
    }
    return b;
  };
  DispatcherOptions o;
  o.failure_backoff_s = 0.0;
  o.max_failure_backoff_s = 0.0;
  VlmDispatcher dut(std::move(backend), clock, o);
  for (int i = 0; i < 8; ++i) dut.Submit(testing::MakeTask0(), 0.0);
  EXPECT_EQ(dut.Poll(10.0).size(), 8u);
  const VlmErrorCounts& c = dut.error_counts();
  EXPECT_EQ(c[VlmErrorKind::kTimeout], 1);
  EXPECT_EQ(c[VlmErrorKind::kConnection], 1);
  EXPECT_EQ(c[VlmErrorKind::kRateLimited], 1);
  EXPECT_EQ(c[VlmErrorKind::kServerError], 1);
  EXPECT_EQ(c[VlmErrorKind::kClientError], 1);
  EXPECT_EQ(c[VlmErrorKind::kBadResponse], 1);
  EXPECT_EQ(c[VlmErrorKind::kInvalidAnswer], 1);
  EXPECT_EQ(c.total(), 7);
  const nlohmann::json j = ToJson(c);
  EXPECT_EQ(j["rate_limited"], 1);
  EXPECT_EQ(j["total"], 7);
  EXPECT_EQ(j["unanswered"], 0);
}

// Regression (issue 23): an exception from a back end on a worker thread ended in
// std::terminate. It is a failed query now, on worker threads and inline alike.
class ThrowingBackend final : public VlmBackend {
 public:
  explicit ThrowingBackend(bool blocking) : blocking_(blocking) {}
  [[nodiscard]] std::string Name() const override { return "throwing"; }
  [[nodiscard]] bool IsBlocking() const override { return blocking_; }
  BackendReply Answer(const VlmRequest&, double, std::stop_token) override {
    throw std::runtime_error("[json.exception.type_error.316] invalid UTF-8 byte at index 4: 0xFF");
  }

 private:
  bool blocking_;
};

TEST(DispatcherTest, AnExceptionInTheBackEndIsAFailedQuery) {
  for (const bool blocking : {false, true}) {
    SCOPED_TRACE(blocking ? "blocking" : "simulated");
    SteadyClock clock;
    VlmDispatcher dut(std::make_unique<ThrowingBackend>(blocking), clock, DispatcherOptions{});
    dut.Submit(testing::MakeTask0(), clock.NowSeconds());
    std::vector<VlmAnswer> a;
    for (int i = 0; i < 200 && a.empty(); ++i) {
      dut.WaitForReady(0.05);
      a = dut.Poll(clock.NowSeconds() + 1.0);
    }
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a[0].status, QueryStatus::kFailed);
    EXPECT_THAT(a[0].error.message(), HasSubstr("VLM back end failed"));
    EXPECT_EQ(dut.error_counts()[VlmErrorKind::kOther], 1);
  }
}

// Regression (issue 23): a reply with invalid UTF-8 went into the query log unchanged, and the
// replay's and --events' JSON writers threw on it. It is repaired where it enters.
TEST(DispatcherTest, InvalidUtf8InAReplyIsRepaired) {
  SimClock clock;
  auto backend = std::make_unique<ScriptedSimBackend>();
  backend->reply = [](const VlmRequest&, int) {
    BackendReply b;
    b.raw_text = "{\"categories\": [\"car \xff\"]}";
    return b;
  };
  VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
  dut.Submit(testing::MakeTask0(), 0.0);
  const std::vector<VlmAnswer> a = dut.Poll(10.0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].raw_text, "{\"categories\": [\"car \xEF\xBF\xBD\"]}");
  EXPECT_NO_THROW((void)ToJson(dut.log().front()).dump());
}

TEST(DispatcherOptionsTest, BackOffBounds) {
  DispatcherOptions o;
  o.failure_backoff_s = -1.0;
  EXPECT_THAT(o.Validate(), HasSubstr("failure_backoff_s = -1"));
  o = {};
  o.max_failure_backoff_s = 1.0;  // below failure_backoff_s = 2
  EXPECT_THAT(o.Validate(), HasSubstr("max_failure_backoff_s = 1"));
  o = {};
  o.max_failure_backoff_s = 1e9;
  EXPECT_THAT(o.Validate(), HasSubstr("must be in [failure_backoff_s, 3600]"));
}

}  // namespace
}  // namespace airhunt::reasoning
