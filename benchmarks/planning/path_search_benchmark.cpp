// Front-end timings: A* on a voxelised clutter field (0.25 m map voxels, 0.5 m search grid).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "airhunt/planning/analytic_field.hpp"
#include "airhunt/planning/path_search.hpp"

namespace airhunt::planning {
namespace {

struct World {
  AnalyticDistanceField field;
  std::unique_ptr<VoxelGridOccupancy> map;
  Vec3d start, goal;
};

World MakeWorld(double length_m, int poles, int trees, std::uint64_t seed) {
  World w;
  w.start = Vec3d(0, 0, 1.5);
  w.goal = Vec3d(length_m, 0, 1.5);
  ClutterFieldOptions o;
  o.region_min_xyz_m = {-1, -0.4 * length_m, 0};
  o.region_max_xyz_m = {length_m + 1, 0.4 * length_m, 6};
  o.num_poles = poles;
  o.num_trees = trees;
  o.num_boxes = trees / 3;
  o.keep_clear_points_xyz = {w.start.x(), w.start.y(), w.start.z(), w.goal.x(), w.goal.y(), w.goal.z()};
  Rng rng(seed);
  w.field = MakeClutterField(o, &rng);
  w.map = std::make_unique<VoxelGridOccupancy>(
      w.field, Aabb(Vec3d(-3, -0.5 * length_m - 2, 0), Vec3d(length_m + 3, 0.5 * length_m + 2, 7)), 0.25, 0.7);
  return w;
}

void RunSearch(benchmark::State& state, double length_m, int poles, int trees) {
  std::vector<World> worlds;
  for (std::uint64_t seed = 0; seed < 8; ++seed) worlds.push_back(MakeWorld(length_m, poles, trees, seed));
  SteadyClock clock;
  const PathSearchOptions options;
  std::size_t i = 0;
  double expansions = 0, ok = 0, runs = 0;
  for (auto _ : state) {
    const World& w = worlds[i++ % worlds.size()];
    const PathSearchResult r = SearchPath(*w.map, w.start, w.goal, options, clock);
    benchmark::DoNotOptimize(r.length_m);
    expansions += r.expansions;
    ok += r.ok() ? 1 : 0;
    runs += 1;
  }
  state.counters["expansions"] = expansions / runs;
  state.counters["ok_rate"] = ok / runs;
}

void BM_AStar10mClutter(benchmark::State& state) { RunSearch(state, 10.0, 14, 6); }
void BM_AStar40mForest(benchmark::State& state) { RunSearch(state, 40.0, 120, 60); }
BENCHMARK(BM_AStar10mClutter)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_AStar40mForest)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace airhunt::planning

BENCHMARK_MAIN();
