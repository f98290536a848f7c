#include "airhunt/bench/runner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <set>

#include "bench_test_util.hpp"

namespace airhunt::bench {
namespace {

using testing::FreshDir;
using testing::TinySuite;

const StoreIdentity kId{"tiny", 11, "h", "c"};

/// A fake episode: metrics derived from the seed only, so any execution order gives equal rows.
EpisodeRunOutput FakeOutput(std::uint64_t seed) {
  EpisodeRunOutput out;
  out.metrics.failure = static_cast<sim::FailureReason>(seed % sim::kFailureReasonCount);
  out.metrics.success = out.metrics.failure == sim::FailureReason::kSuccess;
  out.metrics.oracle_success = seed % 2 == 0;
  out.metrics.dtg_m = static_cast<double>(seed % 1000) / 10.0;
  out.metrics.spl = out.metrics.success ? 0.5 : 0.0;
  out.metrics.ft_s = static_cast<double>(seed % 300);
  out.vlm_queries = static_cast<int>(seed % 50);
  out.timings_ms = {{"global", 10.0}};
  return out;
}

struct Counting {
  std::atomic<int> calls{0};
  EpisodeFunction Fn() {
    return [this](const EpisodeSpec&, const RunKey&, std::uint64_t seed) -> Result<EpisodeRunOutput> {
      ++calls;
      return FakeOutput(seed);
    };
  }
};

RunnerOptions TwoMethods() {
  RunnerOptions o;
  o.methods = {"airhunt", "geometric"};
  o.runs = 3;
  return o;
}

/// Rows without the wall time (the only field that depends on when a run happened).
std::vector<std::tuple<RunKey, std::uint64_t, int, double, double>> Comparable(const Store& s) {
  std::vector<std::tuple<RunKey, std::uint64_t, int, double, double>> out;
  const auto rows = s.ReadAll();
  EXPECT_TRUE(rows.ok()) << rows.status().ToString();
  if (!rows.ok()) return out;
  for (const RunRecord& r : *rows) {
    out.emplace_back(r.key, r.run_seed, static_cast<int>(r.metrics.failure), r.metrics.dtg_m, r.metrics.ft_s);
  }
  return out;
}

TEST(RunnerTest, RunsEveryEpisodeMethodAndRunOnceWithSeededRows) {
  const Suite suite = TinySuite();
  auto store = std::move(Store::Open(FreshDir("a"), kId)).value();
  Counting fake;
  SimClock clock;
  const auto dut = RunSweep(suite, TwoMethods(), fake.Fn(), store.get(), clock, "v");
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_EQ(dut->planned, 4 * 2 * 3);
  EXPECT_EQ(dut->completed, 24);
  EXPECT_EQ(fake.calls.load(), 24);
  const auto rows = *store->ReadAll();
  ASSERT_EQ(rows.size(), 24u);
  for (const RunRecord& r : rows) {
    EXPECT_EQ(r.run_seed, RunSeed(suite, r.key));
    EXPECT_EQ(r.version, "v");
  }
  // Seeds differ across runs of one episode and method.
  EXPECT_NE(RunSeed(suite, {"downtown-0", "airhunt", 0}), RunSeed(suite, {"downtown-0", "airhunt", 1}));
}

TEST(RunnerTest, AKilledSweepResumesWithoutLossOrDuplicates) {
  const Suite suite = TinySuite();
  SimClock clock;
  auto reference = std::move(Store::Open(FreshDir("ref"), kId)).value();
  Counting ref_fake;
  ASSERT_TRUE(RunSweep(suite, TwoMethods(), ref_fake.Fn(), reference.get(), clock, "v").ok());

  const std::string dir = FreshDir("killed");
  Counting fake;
  RunnerOptions first = TwoMethods();
  first.max_runs = 7;  // "killed" after 7 runs
  {
    auto store = std::move(Store::Open(dir, kId)).value();
    const auto part = RunSweep(suite, first, fake.Fn(), store.get(), clock, "v");
    ASSERT_TRUE(part.ok());
    EXPECT_EQ(part->completed, 7);
  }
  auto store = std::move(Store::Open(dir, kId)).value();  // a new process reopens the directory
  const auto rest = RunSweep(suite, TwoMethods(), fake.Fn(), store.get(), clock, "v");
  ASSERT_TRUE(rest.ok());
  EXPECT_EQ(rest->skipped, 7);
  EXPECT_EQ(rest->completed, 17);
  EXPECT_EQ(fake.calls.load(), 24);  // nothing run twice
  EXPECT_EQ(Comparable(*store), Comparable(*reference));
  // A third invocation has nothing left to do.
  const auto again = RunSweep(suite, TwoMethods(), fake.Fn(), store.get(), clock, "v");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->completed, 0);
  EXPECT_EQ(fake.calls.load(), 24);
}

TEST(RunnerTest, ShardsMergedEqualOneRunAndParallelJobsEqualSerial) {
  const Suite suite = TinySuite(5);
  SimClock clock;
  Counting fake;
  auto whole = std::move(Store::Open(FreshDir("whole"), kId)).value();
  ASSERT_TRUE(RunSweep(suite, TwoMethods(), fake.Fn(), whole.get(), clock, "v").ok());

  std::vector<std::string> shard_dirs;
  int planned = 0;
  for (int k = 1; k <= 3; ++k) {
    shard_dirs.push_back(FreshDir("shard" + std::to_string(k)));
    auto store = std::move(Store::Open(shard_dirs.back(), kId)).value();
    RunnerOptions o = TwoMethods();
    o.shard_index = k;
    o.shard_count = 3;
    o.jobs = 2;
    const auto r = RunSweep(suite, o, fake.Fn(), store.get(), clock, "v");
    ASSERT_TRUE(r.ok());
    planned += r->planned;
    // Whole episodes: every episode of the shard has both methods and all three runs.
    const Result<std::set<RunKey>> keys = store->Keys();
    ASSERT_TRUE(keys.ok());
    std::map<std::string, int> per_episode;
    for (const RunKey& key : *keys) ++per_episode[key.episode_id];
    EXPECT_EQ(per_episode.size(), k <= 2 ? 2u : 1u) << "shard " << k;  // 5 episodes over 3 shards
    for (const auto& [episode, n] : per_episode) EXPECT_EQ(n, 6) << "shard " << k << " " << episode;
  }
  EXPECT_EQ(planned, 5 * 2 * 3);
  const std::string merged_dir = FreshDir("merged");
  const auto added = MergeStores(merged_dir, shard_dirs);
  ASSERT_TRUE(added.ok()) << added.status().ToString();
  EXPECT_EQ(*added, 30);
  EXPECT_EQ(Comparable(*std::move(Store::OpenExisting(merged_dir)).value()), Comparable(*whole));

  auto parallel = std::move(Store::Open(FreshDir("parallel"), kId)).value();
  RunnerOptions o = TwoMethods();
  o.jobs = 4;
  ASSERT_TRUE(RunSweep(suite, o, fake.Fn(), parallel.get(), clock, "v").ok());
  EXPECT_EQ(Comparable(*parallel), Comparable(*whole));
}

TEST(RunnerTest, FailedEpisodesAreCountedNotStoredAndRetriedOnRerun) {
  const Suite suite = TinySuite(2);
  SimClock clock;
  auto store = std::move(Store::Open(FreshDir("a"), kId)).value();
  RunnerOptions o;
  o.runs = 2;
  bool broken = true;
  EpisodeFunction fn = [&](const EpisodeSpec& e, const RunKey&, std::uint64_t seed) -> Result<EpisodeRunOutput> {
    if (broken && e.id == "venice-1") return Internal("simulated crash");
    return FakeOutput(seed);
  };
  auto r = RunSweep(suite, o, fn, store.get(), clock, "v");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->completed, 2);
  EXPECT_EQ(r->failed, 2);
  ASSERT_FALSE(r->errors.empty());
  EXPECT_NE(r->errors.front().find("venice-1/airhunt/0: internal: simulated crash"), std::string::npos) << r->errors.front();
  broken = false;
  r = RunSweep(suite, o, fn, store.get(), clock, "v");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->completed, 2);
  EXPECT_EQ(store->Keys()->size(), 4u);
}

TEST(RunnerTest, ProgressReportsEveryRunAndAStopFlagEndsEarly) {
  const Suite suite = TinySuite(3);
  SimClock clock;
  auto store = std::move(Store::Open(FreshDir("a"), kId)).value();
  RunnerOptions o;
  o.runs = 2;
  std::vector<Progress> seen;
  std::atomic<bool> stop{false};
  EpisodeFunction fn = [&](const EpisodeSpec&, const RunKey&, std::uint64_t seed) -> Result<EpisodeRunOutput> {
    clock.Advance(10.0);
    return FakeOutput(seed);
  };
  auto progress = [&](const Progress& p) {
    seen.push_back(p);
    if (p.done == 4) stop = true;
  };
  const auto r = RunSweep(suite, o, fn, store.get(), clock, "v", progress, &stop);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->completed, 4);
  ASSERT_EQ(seen.size(), 5u);  // the initial report plus one per run
  EXPECT_EQ(seen[0].done, 0);
  EXPECT_EQ(seen[2].total, 6);
  EXPECT_DOUBLE_EQ(seen[2].elapsed_s, 20.0);
  EXPECT_DOUBLE_EQ(seen[2].eta_s, 40.0);  // 10 s per run, 4 to go
}

TEST(RunnerTest, BadOptionsAreRejectedWithTheirValue) {
  const Suite suite = TinySuite(1);
  SimClock clock;
  auto store = std::move(Store::Open(FreshDir("a"), kId)).value();
  Counting fake;
  RunnerOptions o;
  o.methods = {"airhunt", "teleport"};
  auto r = RunSweep(suite, o, fake.Fn(), store.get(), clock, "v");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("unknown method 'teleport'"), std::string::npos);
  o = RunnerOptions{};
  o.runs = 0;
  EXPECT_NE(o.Validate().find("runs = 0"), std::string::npos);
  o = RunnerOptions{};
  o.shard_index = 4;
  o.shard_count = 3;
  EXPECT_NE(o.Validate().find("shard 4/3"), std::string::npos);
  EXPECT_EQ(fake.calls.load(), 0);
}

TEST(RunnerTest, ParseShardAcceptsKOverNOnly) {
  int k = 0;
  int n = 0;
  ASSERT_TRUE(ParseShard("2/8", &k, &n).ok());
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 8);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/2x", "/2", "-1/2"}) {
    const Status s = ParseShard(bad, &k, &n);
    EXPECT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find(std::string("'") + bad + "'"), std::string::npos) << s.message();
  }
}

TEST(RunnerTest, ProgressBarShowsCountsPercentAndEta) {
  Progress p;
  p.done = 5;
  p.total = 20;
  p.elapsed_s = 65;
  p.eta_s = 195;
  EXPECT_EQ(FormatProgress(p, 8), "[##------]    5/20    25%  elapsed 1m05s  ETA 3m15s");
  p.skipped = 3;
  p.done = 20;
  EXPECT_EQ(FormatProgress(p, 4), "[####]   20/20   100%  elapsed 1m05s  (3 already done)");
}

}  // namespace
}  // namespace airhunt::bench
