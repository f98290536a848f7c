// Whole episodes: sim_speed (simulated seconds per wall second, target >= 50 on one core) and
// where the wall time goes. World generation is outside the timed region.
#include <benchmark/benchmark.h>

#include <memory>

#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::harness {
namespace {

using mission::Method;

void BM_Episode(benchmark::State& state, const char* family, double size_m, Method method) {
  EpisodeConfig config;
  config.world.family = family;
  config.world.seed = 3;
  config.world.size_m = size_m;
  Result<world::Scene> scene = world::GenerateScene(config.world);
  if (!scene.ok()) {
    state.SkipWithError(scene.status().ToString().c_str());
    return;
  }
  auto caster = world::RayCaster::Create(*scene);
  if (!caster.ok()) {
    state.SkipWithError(caster.status().ToString().c_str());
    return;
  }
  EpisodeSpec spec;
  spec.family = family;
  spec.world_seed = 3;
  spec.run_seed = 3;
  spec.method = method;
  RunHooks hooks;
  hooks.cached_scene = &*scene;
  hooks.cached_caster = caster->get();
  EpisodeResult last;
  for (auto _ : state) {
    Result<EpisodeResult> r = RunEpisode(spec, config, hooks);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    last = *r;
  }
  state.counters["sim_speed"] = last.sim_speed;
  state.counters["sim_time_s"] = last.sim_time_s;
  state.counters["success"] = last.success ? 1 : 0;
  for (const auto& [k, v] : last.wall_breakdown_s) state.counters["wall_" + k + "_s"] = v;
  for (const auto& [k, v] : last.timing_ms) state.counters[k + "_ms"] = v;
}

BENCHMARK_CAPTURE(BM_Episode, neighborhood_full_airhunt, "neighborhood", 0.0, Method::kAirHunt)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Episode, downtown_full_airhunt, "downtown", 0.0, Method::kAirHunt)
    ->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace airhunt::harness

BENCHMARK_MAIN();
