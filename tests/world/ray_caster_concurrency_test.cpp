// Ray queries are const and may run from several threads at once (the real-time executor and
// parallel sensor simulation rely on it): results must equal the single-threaded ones.
#include <gtest/gtest.h>

#include <thread>

#include "airhunt/core/rng.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::world {
namespace {

TEST(RayCasterConcurrencyTest, ParallelQueriesMatchSerialOnes) {
  GeneratorOptions g;
  g.family = "downtown";
  g.seed = 3;
  g.size_m = 150.0;
  const Scene scene = std::move(GenerateScene(g)).value();
  const auto dut = std::move(RayCaster::Create(scene)).value();
  Rng rng(2);
  std::vector<Ray> rays(2000);
  for (Ray& r : rays) {
    r.origin_W = Vec3f(static_cast<float>(rng.Uniform(-60, 60)), static_cast<float>(rng.Uniform(-60, 60)),
                       static_cast<float>(rng.Uniform(1, 20)));
    r.direction_W = Vec3f(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()),
                          static_cast<float>(rng.Normal()))
                        .normalized();
    r.t_max_m = 50.0f;
  }
  std::vector<RayHit> serial(rays.size());
  dut->CastMany(rays, serial);
  std::vector<float> serial_closest(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto c = dut->Closest(rays[i].origin_W, 3.0f);
    serial_closest[i] = c ? c->distance_m : -1.0f;
  }
  constexpr int kThreads = 4;
  std::vector<std::vector<RayHit>> packet(kThreads, std::vector<RayHit>(rays.size()));
  std::vector<std::vector<float>> single(kThreads, std::vector<float>(rays.size()));
  std::vector<std::vector<float>> closest(kThreads, std::vector<float>(rays.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      dut->CastMany(rays, packet[static_cast<std::size_t>(t)]);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        single[static_cast<std::size_t>(t)][i] = dut->Cast(rays[i]).distance_m;
        const auto c = dut->Closest(rays[i].origin_W, 3.0f);
        closest[static_cast<std::size_t>(t)][i] = c ? c->distance_m : -1.0f;
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
      ASSERT_EQ(packet[static_cast<std::size_t>(t)][i].triangle, serial[i].triangle) << "thread " << t << " ray " << i;
      ASSERT_EQ(closest[static_cast<std::size_t>(t)][i], serial_closest[i]) << "thread " << t << " ray " << i;
      if (serial[i].hit) {
        ASSERT_NEAR(single[static_cast<std::size_t>(t)][i], serial[i].distance_m, 1e-3f);
      }
    }
  }
}

}  // namespace
}  // namespace airhunt::world
