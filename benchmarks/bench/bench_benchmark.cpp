// Hot paths of the benchmark harness: the ground-truth shortest path (once per episode, on
// full-size worlds), building a suite, and committing one result row.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "airhunt/bench/episode_world.hpp"
#include "airhunt/bench/store.hpp"
#include "airhunt/bench/suite.hpp"

namespace airhunt::bench {
namespace {

const Suite& QuickSuite() {
  static const Suite suite = std::move(BuildSuite("quick", std::nullopt)).value();
  return suite;
}

// One iteration = the shortest path of episode `range(0)` of the quick suite (worlds cached).
void BM_GroundTruthPath(benchmark::State& state) {
  const EpisodeSpec& e = QuickSuite().episodes[static_cast<std::size_t>(state.range(0))];
  static WorldCache cache(world::GenerateScene, 8);
  const auto world = cache.World(e);
  if (!world.ok()) {
    state.SkipWithError(world.status().ToString().c_str());
    return;
  }
  const world::SceneObject& target = *(*world)->scene.FindObject(e.target_instance);
  double length = 0.0;
  int expansions = 0;
  for (auto _ : state) {
    const auto path = sim::ShortestPathToTarget((*world)->scene, *(*world)->caster, e.start.p_W, target);
    if (!path.ok()) {
      state.SkipWithError(path.status().ToString().c_str());
      return;
    }
    length = path->length_m;
    expansions = path->expansions;
  }
  state.SetLabel(e.id);
  state.counters["length_m"] = length;
  state.counters["expansions"] = expansions;
}
BENCHMARK(BM_GroundTruthPath)->DenseRange(0, 7)->Unit(benchmark::kMillisecond);

void BM_BuildCiSuite(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(BuildSuite("ci", std::nullopt));
}
BENCHMARK(BM_BuildCiSuite)->Unit(benchmark::kMillisecond);

void BM_StoreInsert(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "airhunt_bench_store_benchmark";
  std::filesystem::remove_all(dir);
  auto store = std::move(Store::Open(dir.string(), {"x", 1, "h", "c"})).value();
  RunRecord r;
  r.timings_ms = {{"global", 1.0}};
  int run = 0;
  for (auto _ : state) {
    r.key = {"e", "airhunt", run++};
    benchmark::DoNotOptimize(store->Insert(r));
  }
}
BENCHMARK(BM_StoreInsert)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace airhunt::bench

BENCHMARK_MAIN();
