// EpisodeRecorder's hot paths: OnPose is called at every 100 Hz physics step, MakeWorldRecord
// once per recorded episode (on a full-size generated world).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/replay/codec.hpp"
#include "airhunt/replay/value_delta.hpp"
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
    dut.OnStart(harness::EpisodeStartInfo{});
    for (int i = 1; i <= 30000; ++i) {
      const double t = 0.01 * i;
      dut.OnPose(t, PoseYaw{Vec3d(0.02 * i, 1.0, 5.0), 0.001 * i}, Vec3d(2.0, 0.0, 0.0));
    }
    dut.OnEnd(harness::EpisodeResult{});
    benchmark::DoNotOptimize(dut.records_written());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecorderPoses300s)->Unit(benchmark::kMillisecond)->Iterations(3);

// One value snapshot as the recorder takes it after a Task-1 answer: a map of ~1 M voxels
// (0.4 m) of which the last update (20 m frustum) touched ~190 k; stride 2, dead band 4; then
// the record's text. The map update itself is not timed.
void BM_ValueSnapshotAfterAnswer(benchmark::State& state) {
  map::OccupancyOptions oo;
  oo.resolution_m = 0.4;
  const map::OccupancyMap occupancy(oo);
  map::ValueMap vm(map::ValueMapOptions{}, 0.4);
  auto observe = [&](int i) {
    map::ValueObservation o;
    o.X_WC = map::CameraPoseLookingAlong(Vec3d(10.0 * (i % 7), 8.0 * (i % 5), 5.0), 0.9 * i, 0.3);
    o.value = 0.1 * (i % 10);
    o.d_max_m = 20.0;
    (void)vm.Update(o, occupancy);
  };
  for (int i = 0; i < 8; ++i) observe(i);
  ValueDeltaTracker tracker(ValueDeltaOptions{2, 4});
  (void)tracker.Take(vm, 0.0);
  std::size_t observed = 0;
  vm.ForEachObserved([&](const map::VoxelKey&, const map::ValueVoxel&) { ++observed; });
  int i = 8;
  std::size_t sent = 0, bytes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    observe(i++);
    state.ResumeTiming();
    const ValueSnapshot snap = tracker.Take(vm, i);
    const std::string line = internal::EncodeValuesLine(snap);
    sent = snap.voxels.size();
    bytes = line.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["map_voxels"] = static_cast<double>(observed);
  state.counters["sent_voxels"] = static_cast<double>(sent);
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_ValueSnapshotAfterAnswer)->Unit(benchmark::kMillisecond)->Iterations(10);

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
BENCHMARK_MAIN();
