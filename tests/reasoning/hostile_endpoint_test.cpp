// The dispatcher driving the real OpenAI-compatible client against hostile loopback endpoints
// started by the test itself (issue 23): HTTP 500, 429 with Retry-After, a non-JSON body, the
// wrong shape, invalid UTF-8, a dropped connection and a stall. Whatever the endpoint does, every
// query comes back as an answer of the right error kind, the caller's re-submissions back off
// (growing, capped) instead of spending the budget, and everything the log holds is JSON-safe.
// Labelled concurrency: `make test-tsan` runs it under ThreadSanitizer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "fake_vlm_server.hpp"
#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::HasSubstr;

struct Outcome {
  std::vector<VlmAnswer> answers;
  int queries_used = 0;
  VlmErrorCounts errors;
  double elapsed_s = 0.0;
};

OpenAiClientOptions FastClient(const std::string& base_url) {
  OpenAiClientOptions o;
  o.base_url = base_url;
  o.model = "test-model";
  o.max_attempts = 2;
  o.initial_backoff_s = 0.01;
  o.max_backoff_s = 1.5;  // honours a Retry-After of 1 s
  o.connect_timeout_s = 1.0;
  o.request_timeout_s = 0.4;
  o.retry_on_timeout = false;
  return o;
}

// What the reasoning pathway does with Task 0: ask, and ask again as soon as an answer failed,
// for `seconds` of wall time or until `max_answers` answers came back.
Outcome AskAgainAndAgain(const std::string& base_url, double seconds, int max_answers,
                         DispatcherOptions dispatcher = {}) {
  Result<PromptSet> prompts = LoadPromptSet(testing::PromptDir());
  EXPECT_TRUE(prompts.ok()) << prompts.status().ToString();
  SteadyClock clock;
  VlmDispatcher dut(std::make_unique<OpenAiCompatibleVlm>(FastClient(base_url), *prompts, "key", clock), clock,
                    dispatcher);
  Outcome out;
  const double start_s = clock.NowSeconds();
  while (clock.NowSeconds() - start_s < seconds && static_cast<int>(out.answers.size()) < max_answers) {
    if (dut.pending() == 0 && dut.queries_remaining() > 0) dut.Submit(testing::MakeTask0(), clock.NowSeconds());
    dut.WaitForReady(0.01);
    for (VlmAnswer& a : dut.Poll(clock.NowSeconds())) out.answers.push_back(std::move(a));
  }
  out.elapsed_s = clock.NowSeconds() - start_s;
  out.queries_used = dut.queries_used();
  out.errors = dut.error_counts();
  // Every log record is JSON that a strict writer can write (replays, --events).
  for (const QueryLogRecord& r : dut.log()) EXPECT_NO_THROW((void)ToJson(r).dump());
  return out;
}

// An endpoint failing from the first request: the re-sent queries back off (0.05, 0.1, 0.2,
// 0.2 ... s) and the budget lasts. Before the back-off the same loop sent the whole budget of
// 50 queries in well under a second (the issue's 50 queries in 24 s at the runner's pace).
TEST(HostileEndpointTest, Http500BacksOffInsteadOfBurningTheBudget) {
  testing::FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.status = 500;
    res.set_content("internal error", "text/plain");
  });
  DispatcherOptions d;
  d.failure_backoff_s = 0.05;
  d.max_failure_backoff_s = 0.2;
  const Outcome out = AskAgainAndAgain(server.base_url(), 1.2, 1000, d);
  // 1.2 s of back-off 0.05 + 0.1 + 0.2 + 0.2 + ... allows at most ~8 queries.
  EXPECT_LE(out.queries_used, 10);
  EXPECT_GE(out.queries_used, 3);
  EXPECT_LE(server.calls(), 2 * out.queries_used);  // max_attempts per query, no more
  for (const VlmAnswer& a : out.answers) {
    EXPECT_EQ(a.status, QueryStatus::kFailed);
    EXPECT_THAT(a.error.message(), HasSubstr("HTTP 500"));
  }
  EXPECT_EQ(out.errors[VlmErrorKind::kServerError], static_cast<int>(out.answers.size()));
  // The waits grow and stop at the cap: 0.05 s after the first failure, 0.1 s, then 0.2 s.
  ASSERT_GE(out.answers.size(), 4u);
  EXPECT_GE(out.answers[1].receive_time_s - out.answers[0].receive_time_s, 0.05 - 1e-3);
  EXPECT_GE(out.answers[2].receive_time_s - out.answers[1].receive_time_s, 0.1 - 1e-3);
  EXPECT_GE(out.answers[3].receive_time_s - out.answers[2].receive_time_s, 0.2 - 1e-3);
}

TEST(HostileEndpointTest, WithoutBackOffTheSameLoopSpendsTheBudget) {
  testing::FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) { res.status = 500; });
  DispatcherOptions d;
  d.query_budget = 20;
  d.failure_backoff_s = 0.0;
  d.max_failure_backoff_s = 0.0;
  const Outcome out = AskAgainAndAgain(server.base_url(), 5.0, 20, d);
  EXPECT_EQ(out.queries_used, 20);  // the behaviour the back-off prevents, kept as a contrast
}

TEST(HostileEndpointTest, RateLimitWithRetryAfterIsHonouredAndCounted) {
  testing::FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.status = 429;
    res.set_header("Retry-After", "1");
    res.set_content("slow down", "text/plain");
  });
  const Outcome out = AskAgainAndAgain(server.base_url(), 10.0, 1);
  ASSERT_EQ(out.answers.size(), 1u);
  EXPECT_EQ(out.answers[0].status, QueryStatus::kFailed);
  EXPECT_EQ(out.answers[0].usage.attempts, 2);
  // The second attempt waited for the Retry-After second, not the 10 ms back-off.
  EXPECT_GE(out.answers[0].receive_time_s - out.answers[0].send_time_s, 0.95);
  EXPECT_EQ(out.errors[VlmErrorKind::kRateLimited], 1);
}

// Bodies that are not a chat completion, and chat completions that are not an answer.
TEST(HostileEndpointTest, MalformedRepliesAreFailuresOfTheirKind) {
  struct Case {
    std::string name;
    std::function<void(httplib::Response&)> reply;
    QueryStatus status;
    VlmErrorKind kind;
  };
  const std::vector<Case> cases = {
      {"html", [](httplib::Response& r) { r.set_content("<html><body>Bad gateway</body></html>", "text/html"); },
       QueryStatus::kFailed, VlmErrorKind::kBadResponse},
      {"wrong_shape", [](httplib::Response& r) { r.set_content(R"({"value": 0.5})", "application/json"); },
       QueryStatus::kFailed, VlmErrorKind::kBadResponse},
      {"empty_choices", [](httplib::Response& r) { r.set_content(R"({"choices": []})", "application/json"); },
       QueryStatus::kFailed, VlmErrorKind::kBadResponse},
      {"invalid_utf8_body",
       [](httplib::Response& r) { r.set_content("{\"choices\": [{\"message\": {\"content\": \"car \xff\"}}]}", "application/json"); },
       QueryStatus::kFailed, VlmErrorKind::kBadResponse},
      {"answer_of_wrong_shape",
       [](httplib::Response& r) { r.set_content(testing::ChatResponse(R"({"value": 0.5})"), "application/json"); },
       QueryStatus::kInvalidAnswer, VlmErrorKind::kInvalidAnswer},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::FakeVlmServer server([&c](const httplib::Request&, httplib::Response& res, int) { c.reply(res); });
    const Outcome out = AskAgainAndAgain(server.base_url(), 10.0, 1);
    ASSERT_EQ(out.answers.size(), 1u);
    EXPECT_EQ(out.answers[0].status, c.status) << out.answers[0].error.ToString();
    EXPECT_EQ(out.errors[c.kind], 1);
    EXPECT_EQ(out.errors.total(), 1);
    // Whatever came back is valid UTF-8 now (a strict dump throws on anything else).
    EXPECT_NO_THROW((void)nlohmann::json(out.answers[0].raw_text).dump());
    EXPECT_NO_THROW((void)nlohmann::json(out.answers[0].error.ToString()).dump());
  }
}

TEST(HostileEndpointTest, DroppedConnectionsAreConnectionErrors) {
  testing::DroppingServer server;
  const Outcome out = AskAgainAndAgain(server.base_url(), 10.0, 1);
  ASSERT_EQ(out.answers.size(), 1u);
  EXPECT_EQ(out.answers[0].status, QueryStatus::kFailed);
  EXPECT_EQ(out.errors[VlmErrorKind::kConnection], 1);
  EXPECT_EQ(server.connections(), 2);  // max_attempts
}

// A server that accepts and never answers: the per-attempt timeout ends the query, and the
// dispatcher's destructor does not wait for the stalled handler.
TEST(HostileEndpointTest, StalledServerTimesOut) {
  testing::FakeVlmServer server([&](const httplib::Request&, httplib::Response& res, int) {
    server.WaitForRelease(30.0);
    res.set_content(testing::ChatResponse(R"({"categories": ["tent"]})"), "application/json");
  });
  const Outcome out = AskAgainAndAgain(server.base_url(), 10.0, 1);
  ASSERT_EQ(out.answers.size(), 1u);
  EXPECT_EQ(out.answers[0].status, QueryStatus::kFailed);
  EXPECT_EQ(out.answers[0].error.code(), StatusCode::kTimeout);
  EXPECT_EQ(out.errors[VlmErrorKind::kTimeout], 1);
  EXPECT_LT(out.elapsed_s, 5.0);
  server.Release();
}

// A good answer after failures resets the back-off.
TEST(HostileEndpointTest, RecoveryResetsTheBackOff) {
  testing::FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int call) {
    if (call < 4) {
      res.status = 503;
      return;
    }
    res.set_content(testing::ChatResponse(R"({"categories": ["tent", "canopy"]})"), "application/json");
  });
  DispatcherOptions d;
  d.failure_backoff_s = 0.05;
  d.max_failure_backoff_s = 0.1;
  const Outcome out = AskAgainAndAgain(server.base_url(), 10.0, 3, d);
  ASSERT_EQ(out.answers.size(), 3u);
  EXPECT_FALSE(out.answers[0].ok());
  EXPECT_FALSE(out.answers[1].ok());
  EXPECT_TRUE(out.answers[2].ok()) << out.answers[2].error.ToString();
  EXPECT_EQ(out.errors[VlmErrorKind::kServerError], 2);
}

}  // namespace
}  // namespace airhunt::reasoning
