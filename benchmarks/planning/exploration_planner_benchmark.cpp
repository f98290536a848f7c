// Exploration planner timings on an outdoor-scale map state (the paper's computation-time table
// columns): a 160 m x 160 m x 8 m explored slab at 0.4 m with trees, >= 40 frontier clusters
// (unknown pockets whose free shells are frontiers) and a dozen VLM value observations.
//
//  * ExplorationUpdate/Incremental: one map change (a 1.2 m box of one pocket toggled between
//    unknown and free, as a LiDAR scan reveals or a re-hidden region), frontier tracker paused,
//    then ExplorationPlanner::Update: frontier clusters + viewpoints ("frontier + viewpoint").
//  * ExplorationUpdate/ValueChange: one value observation, then Update (value refresh + regrowth).
//  * ExplorationPlan: Plan() from a pose that moves every call (costs from the pose recomputed,
//    cluster-pair costs cached) with a real clock so the SOP's time budget applies; counters give
//    the global tour and local refinement parts.
//  * PlanTour/Sgcp40: the SOP of the global tour alone on the same clusters' cost matrix.
//  * PlanTour_SgcpLarge/N/warm: the tour over N random clusters in a 300 m square (the paper
//    episodes reach 150-300 clusters), cold (warm = 0: 4 greedy starts, the old default) or warm
//    (1: 1 greedy start plus the tour of the same clusters with values perturbed by +-0.05, as the
//    planner passes its previous tour; 2: the warm start alone, no greedy; 3: as 1 with one ILS
//    iteration, i.e. the constructions' share); iteration-capped, so cost_s compares quality.
//  * LocalRefinement: the layered graph search alone (3 clusters x 5 viewpoints).
#include <benchmark/benchmark.h>

#include <memory>
#include <utility>
#include <vector>

#include "airhunt/core/rng.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/map/frontier.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/planning/exploration_planner.hpp"

namespace airhunt::planning {
namespace {

constexpr double kRes = 0.4;
constexpr double kHalf = 80.0;
constexpr double kTop = 8.0;

struct Outdoor {
  std::unique_ptr<map::OccupancyMap> occupancy;
  std::unique_ptr<map::FrontierTracker> frontiers;
  std::unique_ptr<map::ValueMap> values;
  std::vector<Vec3d> pockets;
  std::unique_ptr<ExplorationPlanner> planner;

  void SetBox(const Vec3d& lo, const Vec3d& hi, map::VoxelState st) {
    const map::VoxelGeometry& g = occupancy->geometry();
    const map::VoxelKey a = g.KeyOf(lo);
    const map::VoxelKey b = g.KeyOf(hi);
    std::vector<std::pair<map::VoxelKey, map::VoxelState>> s;
    for (int z = a.z; z <= b.z; ++z)
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) s.push_back({map::VoxelKey{x, y, z}, st});
    occupancy->SetStates(s);
  }
  void Paint(const Vec3d& c, double yaw, double value) {
    map::ValueObservation obs;
    obs.X_WC = map::CameraPoseLookingAlong(c - 5.0 * Vec3d(std::cos(yaw), std::sin(yaw), 0.0), yaw);
    obs.value = value;
    obs.d_max_m = 9.0;
    (void)values->Update(obs, *occupancy);
  }
};

ExplorationOptions BenchOptions() {
  ExplorationOptions o;
  o.viewpoints.flight_volume_min_m = {-kHalf, -kHalf, 0.5};
  o.viewpoints.flight_volume_max_m = {kHalf, kHalf, kTop - 0.5};
  return o;
}

Outdoor& Scene() {
  static Outdoor* w = [] {
    auto* s = new Outdoor;
    map::OccupancyOptions oo;
    oo.resolution_m = kRes;
    s->occupancy = std::make_unique<map::OccupancyMap>(oo);
    map::FrontierOptions fo;
    fo.flight_volume_min_m = {-kHalf, -kHalf, 0.0};
    fo.flight_volume_max_m = {kHalf, kHalf, kTop};
    s->frontiers = std::make_unique<map::FrontierTracker>(fo);
    s->values = std::make_unique<map::ValueMap>(map::ValueMapOptions{}, kRes);
    const Vec3d eps = Vec3d::Constant(0.01);
    s->SetBox(Vec3d(-kHalf, -kHalf, 0) + eps, Vec3d(kHalf, kHalf, kTop) - eps, map::VoxelState::kFree);
    Rng rng = RngStreams(42).Stream("outdoor");
    for (int t = 0; t < 150; ++t) {  // trees: 0.8 m trunks, full height
      const Vec3d c(rng.Uniform(-kHalf + 2, kHalf - 2), rng.Uniform(-kHalf + 2, kHalf - 2), 0.0);
      s->SetBox(c - Vec3d(0.4, 0.4, -0.01), c + Vec3d(0.4, 0.4, kTop - 0.01), map::VoxelState::kOccupied);
    }
    // 48 pockets on a jittered 8 x 6 grid: 10-40 m apart, like the unexplored gaps of a sweep.
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 6; ++j) {
        const Vec3d c(-70 + 20 * i + rng.Uniform(-4, 4), -62 + 25 * j + rng.Uniform(-4, 4), rng.Uniform(3.0, 5.0));
        const double size = rng.Uniform(1.6, 3.2);
        s->SetBox(c - Vec3d::Constant(0.5 * size), c + Vec3d::Constant(0.5 * size), map::VoxelState::kUnknown);
        s->pockets.push_back(c);
      }
    }
    (void)s->frontiers->Update(*s->occupancy);
    for (int k = 0; k < 12; ++k) {
      s->Paint(s->pockets[static_cast<std::size_t>(rng.UniformInt(0, 47))], rng.Uniform(-kPi, kPi), rng.Uniform01());
    }
    s->planner = std::make_unique<ExplorationPlanner>(BenchOptions());
    (void)s->planner->Update(*s->occupancy, *s->frontiers, *s->values);
    return s;
  }();
  return *w;
}

void BM_ExplorationUpdate_FullRebuild(benchmark::State& state) {
  Outdoor& w = Scene();
  SteadyClock clock;
  for (auto _ : state) {
    ExplorationPlanner p(BenchOptions());
    const ExplorationUpdateResult r = p.Update(*w.occupancy, *w.frontiers, *w.values, &clock);
    benchmark::DoNotOptimize(r.duration_ms);
    state.counters["clusters"] = static_cast<double>(p.clusters().size());
  }
  state.counters["frontier_voxels"] = static_cast<double>(w.frontiers->NumFrontiers());
}
BENCHMARK(BM_ExplorationUpdate_FullRebuild)->Unit(benchmark::kMillisecond);

void BM_ExplorationUpdate_Incremental(benchmark::State& state) {
  Outdoor& w = Scene();
  SteadyClock clock;
  std::size_t k = 0;
  bool reveal = true;
  double regenerated = 0;
  double iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Vec3d c = w.pockets[k % w.pockets.size()];
    const Vec3d h(0.6, 0.6, 0.6);
    w.SetBox(c - h, c + h, reveal ? map::VoxelState::kFree : map::VoxelState::kUnknown);
    (void)w.frontiers->Update(*w.occupancy);
    if (!reveal) ++k;
    reveal = !reveal;
    state.ResumeTiming();
    const ExplorationUpdateResult r = w.planner->Update(*w.occupancy, *w.frontiers, *w.values, &clock);
    regenerated += r.viewpoints_generated;
    ++iterations;
  }
  state.counters["clusters"] = static_cast<double>(w.planner->clusters().size());
  state.counters["viewpoints_regenerated"] = regenerated / iterations;
}
BENCHMARK(BM_ExplorationUpdate_Incremental)->Unit(benchmark::kMicrosecond);

void BM_ExplorationUpdate_ValueChange(benchmark::State& state) {
  Outdoor& w = Scene();
  SteadyClock clock;
  Rng rng = RngStreams(5).Stream("values");
  for (auto _ : state) {
    state.PauseTiming();
    w.Paint(w.pockets[static_cast<std::size_t>(rng.UniformInt(0, 47))], rng.Uniform(-kPi, kPi), rng.Uniform01());
    state.ResumeTiming();
    const ExplorationUpdateResult r = w.planner->Update(*w.occupancy, *w.frontiers, *w.values, &clock);
    benchmark::DoNotOptimize(r.duration_ms);
  }
}
BENCHMARK(BM_ExplorationUpdate_ValueChange)->Unit(benchmark::kMicrosecond);

void BM_ExplorationPlan(benchmark::State& state) {
  Outdoor& w = Scene();
  w.planner->set_strategy(static_cast<TourStrategy>(state.range(0)));
  SteadyClock clock;
  double tour_ms = 0, refine_ms = 0, cost_ms = 0, n = 0, order = 0;
  PoseYaw pose;
  pose.p_W = Vec3d(0.5, 0.5, 4.0);
  (void)w.planner->Plan(pose, *w.occupancy, &clock);  // warm the pair cache
  int step = 0;
  for (auto _ : state) {
    pose.p_W.x() = 0.5 + 0.2 * (step++ % 10);
    const ExplorationPlan plan = w.planner->Plan(pose, *w.occupancy, &clock);
    tour_ms += plan.timings.global_tour_ms;
    refine_ms += plan.timings.local_refinement_ms;
    cost_ms += plan.timings.cost_ms;
    order += static_cast<double>(plan.cluster_order.size());
    ++n;
  }
  state.counters["global_tour_ms"] = tour_ms / n;
  state.counters["cost_ms"] = cost_ms / n;
  state.counters["local_refinement_ms"] = refine_ms / n;
  state.counters["clusters_in_tour"] = order / n;
  state.SetLabel(TourStrategyName(static_cast<TourStrategy>(state.range(0))));
  w.planner->set_strategy(TourStrategy::kSgcp);
}
BENCHMARK(BM_ExplorationPlan)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// The SOP alone on the first Arg() clusters' straight-line cost matrix (sgcp precedences).
void BM_PlanTour_Sgcp(benchmark::State& state) {
  Outdoor& w = Scene();
  std::vector<const FrontierCluster*> active;
  for (const FrontierCluster& c : w.planner->clusters()) {
    if (!c.dormant && !c.viewpoints.empty()) active.push_back(&c);
  }
  if (static_cast<int>(active.size()) > state.range(0)) active.resize(static_cast<std::size_t>(state.range(0)));
  const int n = static_cast<int>(active.size());
  TourProblem t;
  PoseYaw start;
  start.p_W = Vec3d(0.5, 0.5, 4.0);
  for (const auto* c : active) t.values.push_back(c->mean_value);
  t.costs_s.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0.0);
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= n; ++b) {
      const PoseYaw& pa = a == 0 ? start : active[a - 1]->viewpoints.front().pose_W;
      const PoseYaw& pb = b == 0 ? start : active[b - 1]->viewpoints.front().pose_W;
      t.costs_s[static_cast<std::size_t>(a) * (n + 1) + b] = StraightLineCost(pa, pb, 2.0, 0.9);
    }
  SteadyClock clock;
  const TourOptions options;
  for (auto _ : state) {
    const TourResult r = PlanTour(TourStrategy::kSgcp, t, options, 0.5, clock);
    benchmark::DoNotOptimize(r.cost_s);
  }
  state.counters["clusters"] = n;
  state.counters["precedences"] = static_cast<double>(ValueGapPrecedences(t.values, 0.15).size());
}
BENCHMARK(BM_PlanTour_Sgcp)->Arg(20)->Arg(40)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_PlanTour_SgcpLarge(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool warm = state.range(1) != 0;
  Rng rng = RngStreams(21).Stream("large-tour");
  std::vector<Vec3d> p(static_cast<std::size_t>(n + 1), Vec3d(0.0, 0.0, 4.0));
  TourProblem t;
  for (int i = 0; i < n; ++i) {
    p[i + 1] = Vec3d(rng.Uniform(-150.0, 150.0), rng.Uniform(-150.0, 150.0), rng.Uniform(2.0, 8.0));
    // Most clusters near the prior value, a third spread (VLM-scored regions).
    t.values.push_back(rng.Bernoulli(0.7) ? 0.3 + rng.Uniform(-0.05, 0.05) : rng.Uniform01());
  }
  t.costs_s.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0.0);
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= n; ++b) t.costs_s[static_cast<std::size_t>(a) * (n + 1) + b] = (p[a] - p[b]).norm() / 2.0;
  SimClock clock;  // does not advance: the iteration cap bounds the SOP
  TourOptions options;
  if (warm) {
    TourProblem before = t;
    for (double& v : before.values) v += rng.Uniform(-0.05, 0.05);
    t.initial_order = PlanTour(TourStrategy::kSgcp, before, options, 0.5, clock).order;
    if (state.range(1) == 2) options.sop_greedy_starts = 0;
    if (state.range(1) == 3) options.sop_max_iterations = 1;
  } else {
    options.sop_warm_start = false;
    options.sop_greedy_starts = 4;
  }
  double cost = 0.0;
  for (auto _ : state) {
    const TourResult r = PlanTour(TourStrategy::kSgcp, t, options, 0.5, clock);
    cost = r.cost_s;
    benchmark::DoNotOptimize(r.cost_s);
  }
  state.counters["cost_s"] = cost;
  state.counters["precedences"] = static_cast<double>(ValueGapPrecedences(t.values, 0.15).size());
}
BENCHMARK(BM_PlanTour_SgcpLarge)->ArgsProduct({{100, 200, 300}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);

void BM_LocalRefinement(benchmark::State& state) {
  Rng rng = RngStreams(9).Stream("refine");
  std::vector<std::vector<PoseYaw>> layers(3);
  for (auto& l : layers) {
    for (int j = 0; j < 5; ++j) {
      PoseYaw p;
      p.p_W = Vec3d(rng.Uniform(-30, 30), rng.Uniform(-30, 30), 4.0);
      p.yaw_rad = rng.Uniform(-kPi, kPi);
      l.push_back(p);
    }
  }
  PoseYaw start;
  PoseYaw next;
  next.p_W = Vec3d(40, 0, 4);
  for (auto _ : state) {
    const RefinementResult r = RefineViewpoints(start, layers, &next, 2.0, 0.9);
    benchmark::DoNotOptimize(r.cost_s);
  }
}
BENCHMARK(BM_LocalRefinement)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace airhunt::planning
BENCHMARK_MAIN();
