// EpisodeRecorder's hot paths: OnPose is called at every 100 Hz physics step, MakeWorldRecord
// once per recorded episode (on a full-size generated world).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "airhunt/mission/episode_runner.hpp"
#include "airhunt/replay/episode_recorder.hpp"
#include "airhunt/replay/world_record.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::replay {
namespace {

// 300 s of physics steps (30 000 OnPose calls, 3000 of them written).
void BM_RecorderPoses300s(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() / "bench_recorder_poses.replay.gz").string();
  for (auto _ : state) {
    EpisodeRecorder dut(path);
    dut.OnStart(mission::EpisodeStartInfo{});
    for (int i = 1; i <= 30000; ++i) {
      const double t = 0.01 * i;
      dut.OnPose(t, PoseYaw{Vec3d(0.02 * i, 1.0, 5.0), 0.001 * i}, Vec3d(2.0, 0.0, 0.0));
    }
    dut.OnEnd(mission::EpisodeResult{});
    benchmark::DoNotOptimize(dut.records_written());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecorderPoses300s)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MakeWorldRecordDowntown(benchmark::State& state) {
  world::GeneratorOptions g;
  g.family = "downtown";
  g.seed = 1;
  Result<world::Scene> scene = world::GenerateScene(g);
  if (!scene.ok()) {
    state.SkipWithError(scene.status().ToString().c_str());
    return;
  }
  std::size_t prims = 0;
  for (auto _ : state) {
    Result<WorldRecord> w = MakeWorldRecord(*scene, {});
    prims = w.ok() ? w->primitives.size() : 0;
    benchmark::DoNotOptimize(prims);
  }
  state.counters["primitives"] = static_cast<double>(prims);
}
BENCHMARK(BM_MakeWorldRecordDowntown)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace airhunt::replay
