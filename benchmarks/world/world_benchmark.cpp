// Scene generation per family at the largest size (750 m), BVH build, and ray throughput.
#include <benchmark/benchmark.h>

#include <memory>

#include "airhunt/core/rng.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::world {
namespace {

const char* const kFamilies[] = {"downtown", "cabinlake", "neighborhood", "venice"};

Scene Make(const char* family, double size_m) {
  GeneratorOptions o;
  o.family = family;
  o.seed = 1;
  o.size_m = size_m;
  return std::move(GenerateScene(o)).value();
}

void BM_Generate750(benchmark::State& state) {
  const char* family = kFamilies[state.range(0)];
  std::size_t tris = 0;
  for (auto _ : state) {
    Scene s = Make(family, 750.0);
    tris = s.mesh.TriangleCount();
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(family);
  state.counters["triangles"] = static_cast<double>(tris);
}
BENCHMARK(BM_Generate750)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_BuildCaster(benchmark::State& state) {
  const Scene s = Make(kFamilies[state.range(0)], 750.0);
  for (auto _ : state) {
    auto c = RayCaster::Create(s);
    benchmark::DoNotOptimize(c);
  }
  state.SetLabel(kFamilies[state.range(0)]);
}
BENCHMARK(BM_BuildCaster)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// Rays from drone-like positions (2-30 m up) in random directions, 0-60 m long: the mix a
// LiDAR and the cameras produce in a downtown scene.
struct RaySet {
  std::unique_ptr<RayCaster> caster;
  std::vector<Ray> rays;
};

RaySet& Downtown() {
  static RaySet set = [] {
    RaySet s;
    const Scene scene = Make("downtown", 750.0);
    s.caster = std::move(RayCaster::Create(scene)).value();
    Rng rng(7);
    s.rays.resize(1 << 16);
    for (Ray& r : s.rays) {
      r.origin_W = Vec3f(static_cast<float>(rng.Uniform(-300, 300)), static_cast<float>(rng.Uniform(-300, 300)),
                         static_cast<float>(rng.Uniform(2, 30)));
      r.direction_W = Vec3f(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                            static_cast<float>(rng.Normal()))
                          .normalized();
      r.t_max_m = 60.0f;
    }
    return s;
  }();
  return set;
}

void BM_CastSingleIncoherent(benchmark::State& state) {
  RaySet& s = Downtown();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.caster->Cast(s.rays[i]));
    i = (i + 1) & (s.rays.size() - 1);
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastSingleIncoherent);

void BM_CastPacketsIncoherent(benchmark::State& state) {
  RaySet& s = Downtown();
  std::vector<RayHit> hits(s.rays.size());
  for (auto _ : state) {
    s.caster->CastMany(s.rays, hits, false);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * s.rays.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastPacketsIncoherent)->Unit(benchmark::kMillisecond);

// Coherent: a 256 x 256 pinhole fan from one point (camera-like).
void BM_CastPacketsCoherent(benchmark::State& state) {
  RaySet& s = Downtown();
  std::vector<Ray> rays(256 * 256);
  for (int v = 0; v < 256; ++v) {
    for (int u = 0; u < 256; ++u) {
      Ray& r = rays[static_cast<std::size_t>(v * 256 + u)];
      r.origin_W = Vec3f(0, 0, 10);
      r.direction_W = Vec3f(1.0f, (u - 128) / 128.0f, -(v - 128) / 200.0f).normalized();
      r.t_max_m = 300.0f;
    }
  }
  std::vector<RayHit> hits(rays.size());
  for (auto _ : state) {
    s.caster->CastMany(rays, hits, true);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * rays.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CastPacketsCoherent)->Unit(benchmark::kMillisecond);

void BM_ClosestPoint(benchmark::State& state) {
  RaySet& s = Downtown();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.caster->Closest(s.rays[i].origin_W, 1.3f));
    i = (i + 1) & (s.rays.size() - 1);
  }
}
BENCHMARK(BM_ClosestPoint);

}  // namespace
}  // namespace airhunt::world

BENCHMARK_MAIN();
