// Whole episodes on a small world (integration: a few seconds each in Release).
#include "airhunt/harness/episode_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "airhunt/reasoning/vlm_backend.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::harness {
using namespace airhunt::mission;  // the mission core the harness drives
namespace {

// One small world shared by the tests (generation and the BVH are built once).
class EpisodeRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = std::make_unique<EpisodeConfig>();
    config_->world.family = kFamily;
    config_->world.seed = kSeed;
    config_->world.size_m = 150.0;
    config_->mission.sim_time_limit_s = 150.0;  // bounded: keeps the suite ~40 s (episodes run at 30-45x real time)
    config_->sim.spawn.min_distance_to_target_m = 20.0;
    config_->sim.spawn.max_distance_to_target_m = 35.0;
    Result<world::Scene> scene = world::GenerateScene(config_->world);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    scene_ = std::make_unique<world::Scene>(std::move(*scene));
    Result<std::unique_ptr<world::RayCaster>> caster = world::RayCaster::Create(*scene_);
    ASSERT_TRUE(caster.ok());
    caster_ = std::move(*caster);
  }
  static void TearDownTestSuite() {
    caster_.reset();
    scene_.reset();
    config_.reset();
  }
  static EpisodeSpec Spec(Method m, std::uint64_t run_seed = kRunSeed) {
    EpisodeSpec spec;
    spec.family = kFamily;
    spec.world_seed = kSeed;
    spec.run_seed = run_seed;
    spec.method = m;
    return spec;
  }
  static Result<EpisodeResult> Run(Method m, std::uint64_t run_seed = kRunSeed) {
    RunHooks hooks;
    hooks.cached_scene = scene_.get();
    hooks.cached_caster = caster_.get();
    return RunEpisode(Spec(m, run_seed), *config_, hooks);
  }
  static constexpr const char* kFamily = "neighborhood";
  static constexpr std::uint64_t kSeed = 3;
  static constexpr std::uint64_t kRunSeed = 3;
  static inline std::unique_ptr<EpisodeConfig> config_;
  static inline std::unique_ptr<world::Scene> scene_;
  static inline std::unique_ptr<world::RayCaster> caster_;
};

TEST_F(EpisodeRunnerTest, AirHuntFindsTheTargetOnASmallWorld) {
  Result<EpisodeResult> r = Run(Method::kAirHunt);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  nlohmann::json j = ToJson(*r);
  j.erase("trajectory");
  EXPECT_TRUE(r->success) << j.dump(1);
  EXPECT_EQ(r->failure, FailureReason::kSuccess);
  EXPECT_LE(r->dtg_m, 5.0);
  EXPECT_TRUE(r->oracle_success);
  EXPECT_GT(r->spl, 0.0);
  EXPECT_LE(r->spl, 1.0);
  EXPECT_GT(r->vlm_queries, 0);
  EXPECT_GT(r->path_length_m, r->shortest_path_m * 0.99);
  EXPECT_FALSE(r->instruction.empty());
  // The value signal: the drone came within 5 m of the target, so the value map holds voxels of
  // its surroundings at the end; the first Task-1 answer came after take-off.
  const ValueSignal& v = r->value_signal;
  EXPECT_GT(v.first_t_s, 0.0);
  ASSERT_TRUE(v.auroc_end.has_value()) << j.dump(1);
  EXPECT_GE(*v.auroc_end, 0.0);
  EXPECT_LE(*v.auroc_end, 1.0);
  EXPECT_GT(v.target_voxels_end, 0);
  EXPECT_GT(v.plans, 0);
  EXPECT_GE(v.precedence_share, 0.0);
  EXPECT_LE(v.precedence_share, 1.0);
  EXPECT_GE(v.value_spread_median, v.value_std_median);
  EXPECT_TRUE(j.at("value_signal").contains("auroc_first"));
  // The bearing AUROCs: at the end the map holds voxels toward the target and away from it; the
  // 30 s one is taken only by an episode that lasts that long.
  ASSERT_TRUE(v.bearing_auroc_end.has_value()) << j.dump(1);
  EXPECT_GE(*v.bearing_auroc_end, 0.0);
  EXPECT_LE(*v.bearing_auroc_end, 1.0);
  EXPECT_TRUE(j.at("value_signal").contains("bearing_auroc_init"));
  if (r->flight_time_s < ValueSignal::kInitTimeS) {
    EXPECT_FALSE(v.bearing_auroc_init.has_value());
  }
}

TEST_F(EpisodeRunnerTest, SameSeedGivesTheSameResult) {
  Result<EpisodeResult> a = Run(Method::kAirHunt);
  Result<EpisodeResult> b = Run(Method::kAirHunt);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->success, b->success);
  EXPECT_EQ(a->flight_time_s, b->flight_time_s);
  EXPECT_EQ(a->path_length_m, b->path_length_m);
  EXPECT_EQ(a->vlm_queries, b->vlm_queries);
  ASSERT_EQ(a->trajectory.size(), b->trajectory.size());
  for (std::size_t i = 0; i < a->trajectory.size(); ++i) {
    ASSERT_EQ(a->trajectory[i].pose_W.p_W, b->trajectory[i].pose_W.p_W) << "sample " << i;
  }
}

// Seconds after the initial rotation in which the drone stood still (below 0.1 m/s at two
// consecutive trajectory samples).
double StillSeconds(const EpisodeResult& r) {
  double still = 0.0;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const TrajectorySample& a = r.trajectory[i - 1];
    const TrajectorySample& b = r.trajectory[i];
    if (a.t_s < 15.0) continue;  // the initial 360 deg rotation turns in place for every method
    if (a.speed_mps < 0.1 && b.speed_mps < 0.1) still += b.t_s - a.t_s;
  }
  return still;
}

// Stop-and-infer (the paper's Fig. 2): the sequential method hovers while each query is pending,
// AirHunt keeps flying. Whether that makes the sequential episode longer depends on the route the
// answers lead to (on this small world it often does not: the paper suite's FT ratio is reported by
// `airhunt bench`, docs/bench.md), so the test checks the hovering itself, episode by episode.
TEST_F(EpisodeRunnerTest, SequentialHoversWhileQueriesArePendingAndAirHuntDoesNot) {
  std::string log;
  double still_async = 0.0, still_sequential = 0.0;
  int queries = 0;
  for (const std::uint64_t run_seed : {kRunSeed, kRunSeed + 1, kRunSeed + 2}) {
    Result<EpisodeResult> async = Run(Method::kAirHunt, run_seed);
    Result<EpisodeResult> sequential = Run(Method::kSequential, run_seed);
    ASSERT_TRUE(async.ok() && sequential.ok());
    const double a = StillSeconds(*async);
    const double s = StillSeconds(*sequential);
    log += "\nrun seed " + std::to_string(run_seed) + ": still " + std::to_string(s) + " s of " +
           std::to_string(sequential->flight_time_s) + " s (sequential, " + std::to_string(sequential->vlm_queries) +
           " queries), " + std::to_string(a) + " s of " + std::to_string(async->flight_time_s) + " s (airhunt)";
    EXPECT_GT(s, a) << log;  // every episode
    still_async += a;
    still_sequential += s;
    queries += sequential->vlm_queries;
  }
  // Overall by at least half a second per query: a query keeps the sequential drone in place for
  // its latency (3.5-4.5 s) less the braking to a hold, and queries pending together share a hover.
  EXPECT_GT(still_sequential - still_async, 0.5 * queries) << log;
}

TEST_F(EpisodeRunnerTest, EveryMethodRunsToAnEnding) {
  for (Method m : AllMethods()) {
    Result<EpisodeResult> r = Run(m);
    ASSERT_TRUE(r.ok()) << MethodName(m) << ": " << r.status().ToString();
    EXPECT_EQ(r->method, MethodName(m));
    EXPECT_GT(r->flight_time_s, 0.0) << MethodName(m);
    EXPECT_LE(r->flight_time_s, config_->mission.sim_time_limit_s + 1.0) << MethodName(m);
    EXPECT_EQ(r->timing_ms.count("trajectory"), 1u);
    ASSERT_EQ(r->timing_ms.count("frontier_viewpoint_per_scan"), 1u);
    // Positive whenever cluster/viewpoint updates took time (methods without them: 0).
    EXPECT_EQ(r->timing_ms.at("frontier_viewpoint_per_scan") > 0.0, r->timing_ms.at("frontier_viewpoint") > 0.0)
        << MethodName(m);
  }
}

TEST_F(EpisodeRunnerTest, BadSpecsAreInvalidArgumentsNamingTheProblem) {
  EpisodeSpec spec = Spec(Method::kAirHunt);
  spec.family = "atlantis";
  Result<EpisodeResult> r = RunEpisode(spec, *config_);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("atlantis"), std::string::npos);

  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  spec = Spec(Method::kAirHunt);
  spec.target_id = 999999;
  r = RunEpisode(spec, *config_, hooks);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("999999"), std::string::npos);

  spec = Spec(Method::kAirHunt);
  spec.instruction = "find the spaceship";
  r = RunEpisode(spec, *config_, hooks);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("spaceship"), std::string::npos);
}

// Regression (issue 23): sim.lidar.range_noise_m had no effect (the runner cast the LiDAR's rays
// itself and never applied the noise model): with noise the map, and so the flight, differ.
TEST_F(EpisodeRunnerTest, LidarRangeNoiseChangesTheFlight) {
  EpisodeConfig config = *config_;
  config.mission.sim_time_limit_s = 40.0;
  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  Result<EpisodeResult> exact = RunEpisode(Spec(Method::kAirHunt), config, hooks);
  config.sim.lidar.range_noise_m = 0.3;
  Result<EpisodeResult> noisy = RunEpisode(Spec(Method::kAirHunt), config, hooks);
  ASSERT_TRUE(exact.ok() && noisy.ok());
  ASSERT_FALSE(exact->trajectory.empty());
  ASSERT_FALSE(noisy->trajectory.empty());
  bool differ = exact->trajectory.size() != noisy->trajectory.size();
  for (std::size_t i = 0; !differ && i < exact->trajectory.size(); ++i) {
    differ = exact->trajectory[i].pose_W.p_W != noisy->trajectory[i].pose_W.p_W;
  }
  EXPECT_TRUE(differ) << "a LiDAR with 0.3 m range noise flew exactly the noiseless trajectory";
  // The same noisy configuration is still deterministic (the noise has its own seeded stream).
  Result<EpisodeResult> again = RunEpisode(Spec(Method::kAirHunt), config, hooks);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->path_length_m, noisy->path_length_m);
}

TEST(Methods, NamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (Method m : AllMethods()) {
    Result<Method> parsed = ParseMethod(MethodName(m));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, m);
  }
  Result<Method> bad = ParseMethod("teleport");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("teleport"), std::string::npos);
  EXPECT_NE(bad.status().message().find("naive-async"), std::string::npos);
  EXPECT_STREQ(FailureReasonName(FailureReason::kMaxSteps), "max_steps");
  EXPECT_STREQ(FailureReasonName(FailureReason::kWrongObject), "wrong_object");
}

// diagnostics.oracle_value: every Task 1 answer comes from the target's bearing, so 30 s in the
// value map ranks the voxels toward the target far above the rest, higher than the simulated
// VLM's map does on this episode; the rest of the VLM traffic is the simulated VLM's.
TEST_F(EpisodeRunnerTest, OracleValueAnswersTask1AndPointsTheValueMapAtTheTarget) {
  EpisodeConfig config = *config_;
  config.diagnostics.oracle_value = true;
  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  Result<EpisodeResult> oracle = RunEpisode(Spec(Method::kAirHunt), config, hooks);
  ASSERT_TRUE(oracle.ok()) << oracle.status().ToString();
  const ValueSignal& v = oracle->value_signal;
  EXPECT_GT(v.oracle_value_answers, 0);
  // Every keyframe was found among the recorded frames (a miss is an error); a query still in
  // flight when the episode ends is counted as unanswered.
  EXPECT_EQ(oracle->vlm_errors.total(), oracle->vlm_errors[reasoning::VlmErrorKind::kUnanswered]);
  Result<EpisodeResult> plain = Run(Method::kAirHunt);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->value_signal.oracle_value_answers, 0);
  ASSERT_TRUE(v.bearing_auroc_init.has_value() && plain->value_signal.bearing_auroc_init.has_value());
  EXPECT_GT(*v.bearing_auroc_init, 0.9);
  EXPECT_GT(*v.bearing_auroc_init, *plain->value_signal.bearing_auroc_init);
  ASSERT_TRUE(v.auroc_first.has_value() && plain->value_signal.auroc_first.has_value());
  EXPECT_GT(*v.auroc_first, *plain->value_signal.auroc_first);
}

// A back end whose every reply is a server error: the episode still ends, and result.json says
// why the VLM gave nothing (issue 23: errors by kind).
class FailingVlm final : public reasoning::VlmBackend {
 public:
  [[nodiscard]] std::string Name() const override { return "failing"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest&, double send_time_s, std::stop_token) override {
    reasoning::BackendReply r;
    r.status = Unavailable("HTTP 500 from the test server");
    r.usage.attempts = 1;
    r.receive_time_s = send_time_s + 1.0;
    return r;
  }
};

TEST_F(EpisodeRunnerTest, VlmFailuresAreCountedByKindInTheResult) {
  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  hooks.make_backend = [] { return std::make_unique<FailingVlm>(); };
  Result<EpisodeResult> r = RunEpisode(Spec(Method::kAirHunt), *config_, hooks);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->success);
  EXPECT_GT(r->vlm_errors.total(), 0);
  EXPECT_EQ(r->vlm_errors.total(), r->vlm_queries) << "every query sent failed, and each counts against the budget";
  const nlohmann::json j = ToJson(*r);
  ASSERT_TRUE(j.contains("vlm_errors"));
  EXPECT_EQ(j["vlm_errors"]["total"], r->vlm_errors.total());
}

// The fallback of issue 23 in a whole episode: with a VLM that always fails, Task 0 gives way to
// the instruction's own words (result.json says so and when), so the detector looks for the
// target; the search goes on (tours keep being planned) to the time limit.
TEST_F(EpisodeRunnerTest, AlwaysFailingVlmFallsBackToTheInstructionsWords) {
  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  hooks.make_backend = [] { return std::make_unique<FailingVlm>(); };
  int fallback_events = 0;
  hooks.on_event = [&](const EpisodeEvent& e) { fallback_events += e.kind == "vlm_fallback" ? 1 : 0; };
  Result<EpisodeResult> r = RunEpisode(Spec(Method::kAirHunt), *config_, hooks);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_TRUE(r->vlm_fallback.task0_t_s.has_value());
  EXPECT_GT(*r->vlm_fallback.task0_t_s, 0.0);
  EXPECT_LT(*r->vlm_fallback.task0_t_s, 60.0) << "three failures with back-off 2, 4 s";
  EXPECT_EQ(fallback_events, 1);
  // The target's category (a picnic table) is among the words searched for.
  const std::vector<std::string>& c = r->vlm_fallback.categories;
  EXPECT_NE(std::find(c.begin(), c.end(), "picnic_table"), c.end()) << r->instruction;
  const nlohmann::json j = ToJson(*r);
  ASSERT_TRUE(j.contains("vlm_fallback"));
  EXPECT_EQ(j["vlm_fallback"]["task0_t_s"], *r->vlm_fallback.task0_t_s);
  EXPECT_EQ(r->failure, FailureReason::kTimeout) << r->message;
  EXPECT_GT(r->value_signal.plans, 20) << "the search went on on geometry";
}

// The sequential method hovers while a query is pending; with a failing VLM (and the back-off
// holding the next query) that was most of the episode. While the VLM fails it keeps flying.
TEST_F(EpisodeRunnerTest, SequentialKeepsFlyingWhileTheVlmFails) {
  RunHooks hooks;
  hooks.cached_scene = scene_.get();
  hooks.cached_caster = caster_.get();
  hooks.make_backend = [] { return std::make_unique<FailingVlm>(); };
  Result<EpisodeResult> flying = RunEpisode(Spec(Method::kSequential), *config_, hooks);
  EpisodeConfig paper = *config_;
  paper.perception.vlm_failures_to_fall_back = 0;  // no fallback: hover for every pending query
  Result<EpisodeResult> hovering = RunEpisode(Spec(Method::kSequential), paper, hooks);
  ASSERT_TRUE(flying.ok() && hovering.ok());
  EXPECT_GT(flying->vlm_fallback.flew_while_failing_s, 30.0);
  EXPECT_FALSE(hovering->vlm_fallback.happened());
  EXPECT_FALSE(ToJson(*hovering).contains("vlm_fallback"));
  EXPECT_GT(flying->path_length_m, 1.5 * hovering->path_length_m)
      << "flying " << flying->message << "\nhovering " << hovering->message;
}

TEST(EpisodeResult, JsonHasTheContractKeys) {
  EpisodeResult r;
  r.timing_ms = {{"value_map", 1.0}, {"trajectory", 2.0}};
  const nlohmann::json j = ToJson(r);
  for (const char* key : {"success", "oracle_success", "spl", "dtg_m", "flight_time_s", "path_length_m",
                          "shortest_path_m", "vlm_queries", "failure", "sim_speed", "timing_ms"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["failure"], "timeout");
}

}  // namespace
}  // namespace airhunt::harness
