// Whole episodes against hostile OpenAI-compatible endpoints started by the test itself (issue 23):
// timeouts, 429 with Retry-After, 500, dropped connections, HTML, non-JSON, the wrong shape,
// invalid UTF-8, empty choices and long stalls. The real client runs under the real-time
// executor with the dispatcher's worker threads (the `--vlm openai` path), each case on its own
// loopback server, all cases at once on one small world. Whatever the endpoint does, the episode
// ends with a clear ending at its time limit, the drone keeps flying and planning tours while
// every query fails, every event is JSON a strict writer can write, and the queries, the HTTP
// requests and the errors stay bounded. Client timeouts and back-offs are short, so the whole
// test takes seconds of wall time. Labelled concurrency: `make test-tsan` runs it under
// ThreadSanitizer.
#include <gtest/gtest.h>

#include <httplib.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "airhunt/core/data_path.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "airhunt/world/generator.hpp"
#include "fake_vlm_server.hpp"

namespace airhunt::harness {
using namespace airhunt::mission;
namespace {

namespace rt = reasoning::testing;
using reasoning::VlmErrorKind;

constexpr double kEpisodeS = 8.0;  // wall (= simulated) seconds per episode

#if defined(__SANITIZE_THREAD__)
constexpr bool kUnderThreadSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kUnderThreadSanitizer = true;
#else
constexpr bool kUnderThreadSanitizer = false;
#endif
#else
constexpr bool kUnderThreadSanitizer = false;
#endif

// Under ThreadSanitizer an episode costs several times its Release CPU: ten real-time episodes at
// once on two cores left no time to plan a tour (0 plans, measured), and even two at a time fall
// behind on a loaded machine (measured: 0.03-0.95 m flown in 8 s with a fuzzer on the other core).
// So there the episodes run two at a time, and what TSan is for is checked: no race, a clean
// ending, bounded queries and errors of their kind, JSON events. The real-time checks (the search
// went on, the drone kept flying) are the Release run's (label integration).
constexpr std::size_t kEpisodesAtOnce = kUnderThreadSanitizer ? 2 : 100;
constexpr bool kCheckRealTimeProgress = !kUnderThreadSanitizer;
constexpr int kMaxAttempts = 2;

reasoning::OpenAiClientOptions FastClient(const std::string& base_url) {
  reasoning::OpenAiClientOptions o;
  o.base_url = base_url;
  o.model = "test-model";
  o.api_key_env = "";
  o.max_attempts = kMaxAttempts;
  o.initial_backoff_s = 0.02;
  o.max_backoff_s = 1.0;  // honours the Retry-After of 1 s
  o.connect_timeout_s = 0.5;
  o.request_timeout_s = 0.3;
  o.retry_on_timeout = true;
  return o;
}

using Gate = rt::ReleaseGate;

struct Case {
  std::string name;
  // Fills the reply; empty = a server that drops every connection.
  std::function<void(Gate&, httplib::Response&)> reply;
  VlmErrorKind kind;  // what every answered query fails as
};

struct Outcome {
  Result<EpisodeResult> result = Status(StatusCode::kInternal, "not run");
  int http_calls = 0;
  int plans = 0;
  int plans_after_first_failure = 0;
  std::optional<double> first_failure_s;
  int events_not_json = 0;
};

class HostileEpisodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = std::make_unique<EpisodeConfig>();
    config_->world.family = "neighborhood";
    config_->world.seed = 3;
    config_->world.size_m = 120.0;
    config_->mission.executor = ExecutorKind::kRealTime;
    config_->mission.sim_time_limit_s = kEpisodeS;
    config_->mission.initial_rotation_rad = 0.5;  // planning starts within the first second
    config_->sim.spawn.min_distance_to_target_m = 20.0;
    config_->sim.spawn.max_distance_to_target_m = 35.0;
    config_->vlm.backend = "openai";
    config_->vlm.dispatcher.failure_backoff_s = 0.2;
    config_->vlm.dispatcher.max_failure_backoff_s = 0.8;
    Result<world::Scene> scene = world::GenerateScene(config_->world);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    scene_ = std::make_unique<world::Scene>(std::move(*scene));
    Result<std::unique_ptr<world::RayCaster>> caster = world::RayCaster::Create(*scene_);
    ASSERT_TRUE(caster.ok());
    caster_ = std::move(*caster);
    Result<reasoning::PromptSet> prompts = reasoning::LoadPromptSet(std::string(AIRHUNT_SOURCE_DIR) + "/data/prompts");
    ASSERT_TRUE(prompts.ok()) << prompts.status().ToString();
    prompts_ = std::make_unique<reasoning::PromptSet>(std::move(*prompts));
  }
  static void TearDownTestSuite() {
    prompts_.reset();
    caster_.reset();
    scene_.reset();
    config_.reset();
  }

  // One episode against `base_url`; the callbacks run on the episode's thread.
  static Outcome RunAgainst(const std::string& base_url) {
    Outcome out;
    RunHooks hooks;
    hooks.cached_scene = scene_.get();
    hooks.cached_caster = caster_.get();
    const reasoning::OpenAiClientOptions client = FastClient(base_url);
    hooks.make_backend = [client]() -> std::unique_ptr<reasoning::VlmBackend> {
      return std::make_unique<reasoning::OpenAiCompatibleVlm>(client, *prompts_, "", client_clock_);
    };
    hooks.on_event = [&out](const EpisodeEvent& e) {
      try {
        (void)e.payload.dump();
      } catch (const nlohmann::json::exception&) {
        ++out.events_not_json;
      }
      if (e.kind == "vlm_answer" && !out.first_failure_s && e.payload.value("status", "") != "ok") {
        out.first_failure_s = e.t_s;
      }
    };
    hooks.on_plan = [&out](double t_s, const planning::ExplorationPlan&) {
      ++out.plans;
      if (out.first_failure_s && t_s > *out.first_failure_s) ++out.plans_after_first_failure;
    };
    EpisodeSpec spec;
    spec.family = config_->world.family;
    spec.world_seed = config_->world.seed;
    spec.run_seed = 3;
    spec.method = Method::kAirHunt;
    out.result = RunEpisode(spec, *config_, hooks);
    return out;
  }

  static inline std::unique_ptr<EpisodeConfig> config_;
  static inline std::unique_ptr<world::Scene> scene_;
  static inline std::unique_ptr<world::RayCaster> caster_;
  static inline std::unique_ptr<reasoning::PromptSet> prompts_;
  static inline SteadyClock client_clock_;
};

TEST_F(HostileEpisodeTest, EveryFaultEndsTheEpisodeCleanlyWithBoundedQueries) {
  const auto content = [](httplib::Response& r, const std::string& body, const std::string& type) {
    r.set_content(body, type);
  };
  const std::vector<Case> cases = {
      {"timeout", [](Gate& g, httplib::Response& r) {
         g.Wait(1.0);  // answers after 1 s; the client waits 0.3 s
         r.set_content(rt::ChatResponse(R"({"categories": ["picnic_table"]})"), "application/json");
       }, VlmErrorKind::kTimeout},
      {"rate_limited", [](Gate&, httplib::Response& r) {
         r.status = 429;
         r.set_header("Retry-After", "1");
         r.set_content("slow down", "text/plain");
       }, VlmErrorKind::kRateLimited},
      {"http_500", [](Gate&, httplib::Response& r) { r.status = 500; }, VlmErrorKind::kServerError},
      {"dropped_connection", nullptr, VlmErrorKind::kConnection},
      {"html", [&](Gate&, httplib::Response& r) { content(r, "<html><body>Bad gateway</body></html>", "text/html"); },
       VlmErrorKind::kBadResponse},
      {"non_json", [&](Gate&, httplib::Response& r) { content(r, "OK then", "application/json"); },
       VlmErrorKind::kBadResponse},
      {"wrong_shape", [&](Gate&, httplib::Response& r) {
         content(r, rt::ChatResponse(R"({"value": 0.5})"), "application/json");
       }, VlmErrorKind::kInvalidAnswer},
      {"invalid_utf8", [&](Gate&, httplib::Response& r) {
         content(r, "{\"choices\": [{\"message\": {\"content\": \"car \xff\xfe\"}}]}", "application/json");
       }, VlmErrorKind::kBadResponse},
      {"empty_choices", [&](Gate&, httplib::Response& r) { content(r, R"({"choices": []})", "application/json"); },
       VlmErrorKind::kBadResponse},
      {"long_stall", [](Gate& g, httplib::Response& r) {
         g.Wait(30.0);  // released when the episode is over
         r.set_content(rt::ChatResponse(R"({"categories": ["picnic_table"]})"), "application/json");
       }, VlmErrorKind::kTimeout},
  };

  // Every case at once (kEpisodesAtOnce under TSan), each with its own server: the episodes are
  // real time, so this keeps the test at about one episode's length.
  Gate gate;
  std::vector<std::unique_ptr<rt::FakeVlmServer>> servers(cases.size());
  std::vector<std::unique_ptr<rt::DroppingServer>> droppers(cases.size());
  std::vector<std::string> urls(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].reply) {
      const auto& reply = cases[i].reply;
      servers[i] = std::make_unique<rt::FakeVlmServer>(
          [&reply, &gate](const httplib::Request&, httplib::Response& res, int) { reply(gate, res); });
      urls[i] = servers[i]->base_url();
    } else {
      droppers[i] = std::make_unique<rt::DroppingServer>();
      urls[i] = droppers[i]->base_url();
    }
  }
  std::vector<Outcome> outcomes(cases.size());
  for (std::size_t first = 0; first < cases.size(); first += kEpisodesAtOnce) {
    std::vector<std::thread> episodes;
    for (std::size_t i = first; i < std::min(cases.size(), first + kEpisodesAtOnce); ++i) {
      episodes.emplace_back([&, i] { outcomes[i] = RunAgainst(urls[i]); });
    }
    for (std::thread& t : episodes) t.join();
  }
  gate.Release();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (servers[i]) {
      outcomes[i].http_calls = servers[i]->calls();
    } else {
      outcomes[i].http_calls = droppers[i]->connections();
    }
  }

  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const Outcome& o = outcomes[i];
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(o.result.ok()) << o.result.status().ToString();
    const EpisodeResult& r = *o.result;
    std::cout << c.name << ": " << r.vlm_queries << " queries, " << o.http_calls << " HTTP requests, " << o.plans
              << " plans (" << o.plans_after_first_failure << " after the first failure), path " << r.path_length_m
              << " m, errors " << nlohmann::json(reasoning::ToJson(r.vlm_errors)).dump() << ", task-0 fallback "
              << (r.vlm_fallback.task0_t_s ? std::to_string(*r.vlm_fallback.task0_t_s) + " s" : "none") << "\n";
    // A clear ending: the time limit, no success, no crash, no collision.
    EXPECT_EQ(r.failure, FailureReason::kTimeout) << r.message;
    EXPECT_EQ(r.message.rfind("ended by time_limit", 0), 0u) << r.message;
    EXPECT_FALSE(r.success);
    EXPECT_EQ(o.events_not_json, 0);
    // Every query failed, each counted by its kind (the last ones may be cut off by the end).
    ASSERT_GT(r.vlm_queries, 0);
    EXPECT_EQ(r.vlm_errors.total(), r.vlm_queries);
    EXPECT_GE(r.vlm_errors[c.kind], 1) << nlohmann::json(reasoning::ToJson(r.vlm_errors)).dump();
    EXPECT_EQ(r.vlm_errors[c.kind] + r.vlm_errors[VlmErrorKind::kUnanswered], r.vlm_errors.total())
        << nlohmann::json(reasoning::ToJson(r.vlm_errors)).dump();
    // Bounded: the dispatcher's back-off (0.2 s doubling to 0.8 s) holds the queries to a few per
    // second (without it the pathway re-sends Task 0 at every frame: hundreds), and the client
    // makes at most max_attempts requests per query.
    EXPECT_LE(r.vlm_queries, 15) << nlohmann::json(reasoning::ToJson(r.vlm_errors)).dump();
    EXPECT_LE(o.http_calls, kMaxAttempts * r.vlm_queries);
    // The planning pathway kept its rate: tours were planned while the queries failed, and the
    // physics (trajectory samples every 0.5 s) ran to the end.
    ASSERT_TRUE(o.first_failure_s.has_value());
    if (!kCheckRealTimeProgress) continue;
    EXPECT_GE(o.plans_after_first_failure, 2) << o.plans << " plans in all";
    // The mission's fallback: after three failed Task-0 answers the instruction's words are the
    // detector's categories (measured 1.4 s in; the slow faults take 1-1.5 s per query and may
    // not fail three times in the episode under a sanitizer, so only the fast ones are held to it).
    if (c.kind != VlmErrorKind::kTimeout && c.kind != VlmErrorKind::kRateLimited) {
      EXPECT_TRUE(r.vlm_fallback.task0_t_s.has_value());
    }
    EXPECT_GT(r.path_length_m, 1.0) << "the drone kept flying";
    EXPECT_GE(r.trajectory.size(), static_cast<std::size_t>(0.8 * kEpisodeS / config_->mission.trajectory_sample_s));
  }
}

}  // namespace
}  // namespace airhunt::harness
