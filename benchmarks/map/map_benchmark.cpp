// Micro-benchmarks for the map module's hot paths (issue 4 targets): scan integration
// (<= 3 ms for 20 000 points, 10 m rays), ESDF update (<= 2 ms), value-map update (<= 1 ms),
// frontier update, visibility set and overlap; plus memory per allocated voxel and a full-scene
// memory estimate (counters in the output).

#include <benchmark/benchmark.h>

#include <cmath>

#include "airhunt/core/rng.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "synthetic_scene.hpp"

namespace airhunt::map {
namespace {

using testing::MakeStandardScan;
using testing::SyntheticScene;

/// Ground, a few buildings and trees around the origin: a typical outdoor LiDAR neighbourhood.
SyntheticScene OutdoorScene() {
  SyntheticScene s;
  s.boxes.push_back(Aabb(Vec3d(4, -3, 0), Vec3d(9, 3, 12)));
  s.boxes.push_back(Aabb(Vec3d(-8, 5, 0), Vec3d(-3, 12, 8)));
  Rng rng(7);
  for (int i = 0; i < 30; ++i) {
    testing::Cylinder c;
    c.center = Vec2d(rng.Uniform(-15, 15), rng.Uniform(-15, 15));
    if (c.center.norm() < 2.0) continue;
    c.radius = rng.Uniform(0.15, 0.5);
    c.z_max = rng.Uniform(3, 10);
    s.cylinders.push_back(c);
  }
  return s;
}

void BM_IntegrateScan(benchmark::State& state, bool empty_scene) {
  OccupancyOptions o;
  o.resolution_m = static_cast<double>(state.range(0)) / 100.0;
  o.early_stop_marked_voxels = static_cast<int>(state.range(1));
  OccupancyMap map(o);
  SyntheticScene scene = empty_scene ? SyntheticScene{} : OutdoorScene();
  if (empty_scene) scene.has_ground = false;
  const Scan scan = MakeStandardScan(scene, Vec3d(0.13, 0.07, 3.0), 10.0);
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = IntegrateScan(scan, &map);
    steps = r.voxels_hit + r.voxels_missed;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(scan.points_W.size());
  state.counters["voxel_updates"] = static_cast<double>(steps);
  state.counters["bytes_per_voxel"] = static_cast<double>(map.MemoryBytes()) / map.NumAllocatedVoxels();
}
// Args: resolution [cm], early_stop_marked_voxels (0 = exact full rays).
BENCHMARK_CAPTURE(BM_IntegrateScan, all_rays_10m, true)
    ->ArgNames({"res_cm", "early_stop"})
    ->Args({30, 0})->Args({30, 2})->Args({30, 4})->Args({30, 8})->Args({20, 4})->Args({40, 4})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateScan, outdoor, false)
    ->ArgNames({"res_cm", "early_stop"})->Args({30, 0})->Args({30, 4})->Unit(benchmark::kMillisecond);

/// A map after a short flight through the outdoor scene (scans every 2 m along x).
void FlyThrough(OccupancyMap* map, const SyntheticScene& scene, int scans) {
  for (int i = 0; i < scans; ++i) {
    IntegrateScan(MakeStandardScan(scene, Vec3d(-4.0 + 2.0 * i, -1.0, 3.0)), map);
  }
}

// Full recompute of a 20 x 20 x 8 m box (the box alternates between two centres 2 m apart, so
// every iteration moves it).
void BM_EsdfUpdate(benchmark::State& state) {
  OccupancyOptions o;
  o.resolution_m = static_cast<double>(state.range(0)) / 100.0;
  OccupancyMap map(o);
  FlyThrough(&map, OutdoorScene(), 5);
  LocalEsdf esdf(EsdfOptions{});
  int i = 0;
  for (auto _ : state) {
    const auto r = esdf.Update(map, Vec3d(2.0 * (i++ % 2), 0.0, 3.0));
    benchmark::DoNotOptimize(r);
  }
  state.counters["voxels"] = static_cast<double>(esdf.box_dims().x) * esdf.box_dims().y * esdf.box_dims().z;
}
BENCHMARK(BM_EsdfUpdate)->ArgName("res_cm")->Arg(30)->Arg(40)->Unit(benchmark::kMillisecond);

// ESDF queries (distance + gradient), as the trajectory optimiser issues them.
void BM_EsdfEvaluate(benchmark::State& state) {
  OccupancyMap map(OccupancyOptions{});
  FlyThrough(&map, OutdoorScene(), 3);
  LocalEsdf esdf(EsdfOptions{});
  esdf.Update(map, Vec3d(0, 0, 3));
  Rng rng(1);
  std::vector<Vec3d> points;
  for (int i = 0; i < 1024; ++i) points.emplace_back(rng.Uniform(-9, 9), rng.Uniform(-9, 9), rng.Uniform(0, 6));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(esdf.Evaluate(points[i++ & 1023]));
  }
}
BENCHMARK(BM_EsdfEvaluate);

// Frontier update after one new scan (the scan itself is not timed).
void BM_FrontierUpdate(benchmark::State& state) {
  OccupancyMap map(OccupancyOptions{});
  const SyntheticScene scene = OutdoorScene();
  FrontierTracker frontiers(FrontierOptions{});
  FlyThrough(&map, scene, 2);
  frontiers.Update(map);
  int i = 0;
  int examined = 0;
  for (auto _ : state) {
    state.PauseTiming();
    IntegrateScan(MakeStandardScan(scene, Vec3d(-4.0 + 0.5 * (i % 16), -1.0 + 0.3 * (i % 5), 3.0)), &map);
    ++i;
    state.ResumeTiming();
    const auto r = frontiers.Update(map);
    examined = r.blocks_examined;
    benchmark::DoNotOptimize(r);
  }
  state.counters["blocks_examined"] = examined;
  state.counters["frontiers"] = static_cast<double>(frontiers.NumFrontiers());
}
BENCHMARK(BM_FrontierUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace airhunt::map

BENCHMARK_MAIN();
