// Sensor and physics costs on a 750 m downtown scene: a 20 000-ray LiDAR scan, three RGB-D
// camera frames, a collision check and a 100 Hz physics step.
#include <benchmark/benchmark.h>

#include <memory>

#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/collision.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::sim {
namespace {

struct Fixture {
  world::Scene scene;
  std::unique_ptr<world::RayCaster> caster;
  std::vector<PoseYaw> poses;
};

Fixture& Downtown() {
  static Fixture f = [] {
    Fixture x;
    world::GeneratorOptions o;
    o.family = "downtown";
    o.seed = 1;
    o.size_m = 750.0;
    x.scene = std::move(world::GenerateScene(o)).value();
    x.caster = std::move(world::RayCaster::Create(x.scene)).value();
    // Poses over streets and blocks at drone altitudes, facing all ways.
    Rng rng(3);
    while (x.poses.size() < 64) {
      const PoseYaw p{Vec3d(rng.Uniform(-300, 300), rng.Uniform(-300, 300), rng.Uniform(2, 12)), rng.Uniform(-kPi, kPi)};
      if (!CheckSphere(*x.caster, p.p_W, 1.0).collided) x.poses.push_back(p);
    }
    return x;
  }();
  return f;
}

void BM_LidarScan(benchmark::State& state) {
  Fixture& f = Downtown();
  LidarOptions o;
  o.rays_per_scan = static_cast<int>(state.range(0));
  std::uint64_t k = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    const LidarScan scan = SimulateLidar(*f.caster, f.poses[k % f.poses.size()], o, k, 0.0);
    points += scan.points_W.size();
    ++k;
  }
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * o.rays_per_scan, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarScan)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_ThreeCameras(benchmark::State& state) {
  Fixture& f = Downtown();
  CameraOptions o;
  o.width_px = static_cast<int>(state.range(0));
  o.height_px = static_cast<int>(state.range(1));
  o.shadows = state.range(2) != 0;
  const auto rig = ThreeCameraRig(o);
  std::size_t k = 0;
  for (auto _ : state) {
    auto images = RenderRig(*f.caster, f.poses[k % f.poses.size()], rig, 0.0);
    benchmark::DoNotOptimize(images);
    ++k;
  }
  state.counters["pixels_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 3.0 * o.width_px * o.height_px, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ThreeCameras)
    ->Args({160, 92, 1})
    ->Args({160, 92, 0})
    ->Args({160, 106, 1})
    ->Args({320, 184, 1})
    ->Args({640, 368, 0})
    ->Args({640, 368, 1})
    ->Unit(benchmark::kMillisecond);

void BM_CollisionCheck(benchmark::State& state) {
  Fixture& f = Downtown();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CheckSphere(*f.caster, f.poses[k % f.poses.size()].p_W, 0.3));
    ++k;
  }
}
BENCHMARK(BM_CollisionCheck)->Unit(benchmark::kMicrosecond);

void BM_DroneStep(benchmark::State& state) {
  const DroneOptions o;
  DroneState s;
  const auto ref = DroneReference::Hold(PoseYaw{Vec3d(100, 50, 10), 1.0});
  for (auto _ : state) {
    s = StepDrone(s, ref, o);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_DroneStep);

}  // namespace
}  // namespace airhunt::sim

BENCHMARK_MAIN();
