// Back-end timings (paper §V-D; issue 6 target: <= 5 ms for a 10 m segment in clutter).
// Each benchmark cycles through 16 seeded clutter scenes (poles, trees, boxes) between
// (0, 0, 1.5) and (10, 0, 1.5); the front-end path is computed once outside the timed loop.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "airhunt/planning/analytic_field.hpp"
#include "airhunt/planning/path_search.hpp"
#include "airhunt/planning/trajectory_optimizer.hpp"

namespace airhunt::planning {
namespace {

struct Scene {
  AnalyticDistanceField field;
  TrajectoryProblem problem;
  UniformBspline first;            // optimised trajectory of `problem`
  TrajectoryProblem warm_replan;   // replan at 30 % of `first`, same goal, warm start
  TrajectoryProblem fresh_replan;  // the same replan from a new front-end path
};

const std::vector<std::unique_ptr<Scene>>& Scenes() {
  static const std::vector<std::unique_ptr<Scene>> scenes = [] {
    std::vector<std::unique_ptr<Scene>> out;
    SteadyClock clock;
    const Vec3d start(0, 0, 1.5);
    const Vec3d goal(10, 0, 1.5);
    for (std::uint64_t seed = 0; out.size() < 16 && seed < 100; ++seed) {
      auto s = std::make_unique<Scene>();
      ClutterFieldOptions clutter;
      clutter.keep_clear_points_xyz = {start.x(), start.y(), start.z(), goal.x(), goal.y(), goal.z()};
      Rng rng(seed);
      s->field = MakeClutterField(clutter, &rng);
      const VoxelGridOccupancy map(s->field, Aabb(Vec3d(-3, -6, 0), Vec3d(13, 6, 6)), 0.25, 0.7);
      const PathSearchResult path = SearchPath(map, start, goal, PathSearchOptions(), clock);
      if (!path.ok()) continue;
      s->problem.start.p_W = start;
      s->problem.goal_W = goal;
      s->problem.guide_path_W = path.path_W;
      const TrajectoryResult r = OptimizeTrajectory(s->problem, s->field, TrajectoryOptimizerOptions(), clock);
      if (!r.ok()) continue;
      s->first = r.trajectory;
      const double t = 0.3 * s->first.Duration();
      s->warm_replan.start = s->first.StateAt(t);
      s->warm_replan.goal_W = goal;
      s->warm_replan.warm_start = &s->first;
      s->warm_replan.warm_start_time_s = t;
      const PathSearchResult path2 = SearchPath(map, s->warm_replan.start.p_W, goal, PathSearchOptions(), clock);
      if (!path2.ok()) continue;
      s->fresh_replan.start = s->warm_replan.start;
      s->fresh_replan.goal_W = goal;
      s->fresh_replan.guide_path_W = path2.path_W;
      out.push_back(std::move(s));
    }
    return out;
  }();
  return scenes;
}

template <TrajectoryProblem Scene::*kProblem>
void RunOptimizer(benchmark::State& state) {
  const auto& scenes = Scenes();
  const TrajectoryOptimizerOptions options;
  SteadyClock clock;
  std::size_t i = 0;
  double iterations = 0, ok = 0, runs = 0, duration = 0;
  for (auto _ : state) {
    const Scene& s = *scenes[i++ % scenes.size()];
    const TrajectoryResult r = OptimizeTrajectory(s.*kProblem, s.field, options, clock);
    benchmark::DoNotOptimize(r.final_cost);
    iterations += r.iterations;
    ok += r.ok() ? 1 : 0;
    duration += r.trajectory.Duration();
    runs += 1;
  }
  state.counters["scenes"] = static_cast<double>(scenes.size());
  state.counters["evals"] = iterations / runs;
  state.counters["ok_rate"] = ok / runs;
  state.counters["traj_s"] = duration / runs;
}

void BM_Optimize10mClutter(benchmark::State& state) { RunOptimizer<&Scene::problem>(state); }
void BM_ReplanWarmStart(benchmark::State& state) { RunOptimizer<&Scene::warm_replan>(state); }
void BM_ReplanFromNewPath(benchmark::State& state) { RunOptimizer<&Scene::fresh_replan>(state); }

BENCHMARK(BM_Optimize10mClutter)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ReplanWarmStart)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ReplanFromNewPath)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_BsplineEvaluateState(benchmark::State& state) {
  const UniformBspline& traj = Scenes().front()->first;
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.StateAt(t));
    t += 0.01;
    if (t > traj.Duration()) t = 0;
  }
}
BENCHMARK(BM_BsplineEvaluateState);

}  // namespace
}  // namespace airhunt::planning

BENCHMARK_MAIN();
