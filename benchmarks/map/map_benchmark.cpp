// Micro-benchmarks for the map module's hot paths (issue 4 targets): scan integration
// (<= 3 ms for 20 000 points, 10 m rays), ESDF update (<= 2 ms), value-map update (<= 1 ms),
// frontier update, visibility set and overlap; plus memory per allocated voxel and a full-scene
// memory estimate (counters in the output).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "airhunt/core/rng.hpp"
#include "airhunt/map/esdf.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/map/visibility.hpp"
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
    ->ArgNames({"res_cm", "early_stop"})->Args({30, 0})->Args({30, 4})->Args({40, 0})->Args({40, 4})
    ->Unit(benchmark::kMillisecond);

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

// Straight-segment safety checks as the tour costs issue them: 5-15 m segments between viewpoints
// at 2-5 m height, 0.3 m drone radius, 0.4 m voxels, through an explored outdoor neighbourhood.
void BM_IsSegmentSafe(benchmark::State& state) {
  OccupancyMap map(OccupancyOptions{});
  FlyThrough(&map, OutdoorScene(), 5);
  Rng rng(4);
  std::vector<std::pair<Vec3d, Vec3d>> segments;
  for (int i = 0; i < 256; ++i) {
    const Vec3d a(rng.Uniform(-12, 12), rng.Uniform(-12, 12), rng.Uniform(2, 5));
    const double heading = rng.Uniform(-kPi, kPi);
    const double length = rng.Uniform(5, 15);
    segments.emplace_back(a, a + Vec3d(length * std::cos(heading), length * std::sin(heading), rng.Uniform(-1, 1)));
  }
  std::size_t i = 0;
  int safe = 0;
  for (auto _ : state) {
    const auto& [a, b] = segments[i++ & 255];
    const bool ok = map.IsSegmentSafe(a, b, 0.3, /*unknown_is_unsafe=*/false);
    safe += ok ? 1 : 0;
    benchmark::DoNotOptimize(ok);
  }
  state.counters["safe_fraction"] = static_cast<double>(safe) / static_cast<double>(std::max<std::size_t>(i, 1));
}
BENCHMARK(BM_IsSegmentSafe)->Unit(benchmark::kMicrosecond);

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

// Fuses `obs` again and again from one point, turning 0.4 rad between updates.
void TimeValueUpdates(benchmark::State& state, ValueMap* values, ValueObservation* obs, const OccupancyMap& map) {
  int i = 0;
  int updated = 0;
  for (auto _ : state) {
    obs->X_WC = CameraPoseLookingAlong(Vec3d(0.0, -1.0, 3.0), 0.4 * (i++ % 16));
    const auto r = values->Update(*obs, map);
    updated = r.voxels_updated;
    benchmark::DoNotOptimize(r);
  }
  state.counters["voxels_updated"] = updated;
}

// One Task-1 answer fused into the value map: horizontal 90 x 60 deg camera, d_max = 10 m.
void BM_ValueMapUpdate(benchmark::State& state) {
  OccupancyOptions o;
  o.resolution_m = static_cast<double>(state.range(0)) / 100.0;
  OccupancyMap map(o);
  FlyThrough(&map, OutdoorScene(), 5);
  ValueMap values(ValueMapOptions{}, o.resolution_m);
  ValueObservation obs;
  obs.camera = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);
  obs.d_max_m = static_cast<double>(state.range(1));
  obs.value = 0.6;
  TimeValueUpdates(state, &values, &obs, map);
}
BENCHMARK(BM_ValueMapUpdate)->ArgNames({"res_cm", "d_max_m"})->Args({40, 10})->Args({30, 10})->Args({40, 20})
    ->Unit(benchmark::kMillisecond);

// Long-range value (issue 21: >= 25 m at <= 1 ms per keyframe): value voxels `factor` occupancy
// voxels wide, occluded by the keyframe's own 96 x 56 depth image (the mission's cameras), which
// here is a flat ground plane 3 m below the camera and sky above the horizon.
void BM_ValueMapUpdateDepth(benchmark::State& state) {
  OccupancyOptions o;
  o.resolution_m = 0.4;
  OccupancyMap map(o);
  FlyThrough(&map, OutdoorScene(), 5);
  ValueMapOptions vo;
  vo.voxel_factor = static_cast<int>(state.range(0));
  vo.occlusion = ValueOcclusion::kDepth;
  ValueMap values(vo, o.resolution_m);
  ValueObservation obs;
  obs.camera = PinholeCamera::FromFov(96, 56, kPi / 2, kPi / 3);
  obs.d_max_m = static_cast<double>(state.range(1));
  obs.value = 0.6;
  std::vector<float> depth(96 * 56, 0.0f);
  for (int v = 0; v < 56; ++v) {
    const double down = (v + 0.5 - obs.camera.cy) / obs.camera.fy;  // tan of the angle below the axis
    for (int u = 0; u < 96; ++u) depth[static_cast<std::size_t>(v) * 96 + u] = down > 0.0 ? static_cast<float>(3.0 / down) : 0.0f;
  }
  obs.depth_m = depth;
  TimeValueUpdates(state, &values, &obs, map);
}
BENCHMARK(BM_ValueMapUpdateDepth)->ArgNames({"factor", "d_max_m"})->Args({1, 20})->Args({4, 25})->Args({4, 50})
    ->Args({4, 70})->Unit(benchmark::kMillisecond);

// V(I) of one camera frame (64 x 43 rays, 20 m).
void BM_VisibilitySet(benchmark::State& state) {
  OccupancyMap map(OccupancyOptions{});
  FlyThrough(&map, OutdoorScene(), 5);
  const PinholeCamera cam = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);
  int i = 0;
  std::size_t size = 0;
  for (auto _ : state) {
    const auto r = ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.0, -1.0, 3.0), 0.4 * (i++ % 16), 0.2), cam,
                                     VisibilityOptions{});
    size = r.set.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["voxels"] = static_cast<double>(size);
}
BENCHMARK(BM_VisibilitySet)->Unit(benchmark::kMicrosecond);

// A new frame's overlap ratio against 50 keyframes (the coverage-keyframe test).
void BM_OverlapAgainst50Keyframes(benchmark::State& state) {
  OccupancyMap map(OccupancyOptions{});
  FlyThrough(&map, OutdoorScene(), 5);
  const PinholeCamera cam = PinholeCamera::FromFov(640, 480, kPi / 2, kPi / 3);
  std::vector<VisibilitySet> keyframes;
  for (int k = 0; k < 50; ++k) {
    keyframes.push_back(
        ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(-4.0 + 0.2 * k, -1.0, 3.0), 0.13 * k, 0.2), cam, VisibilityOptions{}).set);
  }
  const VisibilitySet current =
      ComputeVisibility(map, CameraPoseLookingAlong(Vec3d(0.0, -1.0, 3.0), 0.5, 0.2), cam, VisibilityOptions{}).set;
  for (auto _ : state) {
    double worst = 0.0;
    for (const VisibilitySet& k : keyframes) worst = std::max(worst, OverlapRatio(current, k));
    benchmark::DoNotOptimize(worst);
  }
  state.counters["current_voxels"] = static_cast<double>(current.size());
}
BENCHMARK(BM_OverlapAgainst50Keyframes)->Unit(benchmark::kMicrosecond);

// Full-scene memory estimate: a lawn-mower exploration of a 120 m x 120 m patch of an outdoor
// scene (ground, buildings, trees) at 5 m and 15 m altitude, 10 m LiDAR, a scan every 2 m along
// lines 10 m apart; memory scales with the explored area, so the counter `MB_750x750` is the
// patch's figure times (750 / 120)^2.
void BM_MemoryFullSceneEstimate(benchmark::State& state) {
  const double res = static_cast<double>(state.range(0)) / 100.0;
  constexpr double kPatch = 120.0;
  SyntheticScene scene;
  Rng rng(17);
  for (int i = 0; i < 60; ++i) {
    const Vec3d c(rng.Uniform(0, kPatch), rng.Uniform(0, kPatch), 0.0);
    const Vec3d half(rng.Uniform(3, 10), rng.Uniform(3, 10), 0.0);
    scene.boxes.push_back(Aabb(c - half, c + half + Vec3d(0, 0, rng.Uniform(4, 30))));
  }
  for (int i = 0; i < 300; ++i) {
    scene.cylinders.push_back({Vec2d(rng.Uniform(0, kPatch), rng.Uniform(0, kPatch)), rng.Uniform(0.2, 0.6), 0.0,
                               rng.Uniform(3, 12)});
  }
  double bytes = 0;
  double voxels = 0;
  double bytes_per_voxel = 0;
  int scans = 0;
  for (auto _ : state) {
    OccupancyOptions o;
    o.resolution_m = res;
    OccupancyMap map(o);
    scans = 0;
    for (const double z : {5.0, 15.0}) {
      for (double y = 0; y <= kPatch; y += 10.0) {
        for (double x = 0; x <= kPatch; x += 2.0) {
          const Vec3d p(x, y, z);
          if (scene.Raycast(p, Vec3d(0, 0, 1)) < 100.0) continue;  // inside a building
          IntegrateScan(testing::MakeLidarScan(scene, p, 32, 200, -kPi / 6, kPi / 6, 10.0), &map);
          ++scans;
        }
      }
    }
    bytes = static_cast<double>(map.MemoryBytes());
    voxels = static_cast<double>(map.NumAllocatedVoxels());
    bytes_per_voxel = bytes / voxels;
  }
  state.counters["scans"] = scans;
  state.counters["MB_patch"] = bytes / 1e6;
  state.counters["bytes_per_voxel"] = bytes_per_voxel;
  state.counters["MB_750x750"] = bytes / 1e6 * (750.0 / kPatch) * (750.0 / kPatch);
  state.counters["MB_750x750x60_all_allocated"] = 750.0 * 750.0 * 60.0 / (res * res * res) * bytes_per_voxel / 1e6;
}
BENCHMARK(BM_MemoryFullSceneEstimate)->ArgName("res_cm")->Arg(40)->Arg(30)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace airhunt::map

BENCHMARK_MAIN();
