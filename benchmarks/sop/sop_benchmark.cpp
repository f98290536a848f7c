// Micro-benchmarks of the SOP hot paths: the exact DP at n = 18, one SOP-3-exchange descent and
// one ILS iteration batch on a mid-sized instance, the neighbour-list ILS step on prob.100, and
// parsing.
#include <benchmark/benchmark.h>

#include <string>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/sop/candidate_search.hpp"
#include "airhunt/sop/exact_solver.hpp"
#include "airhunt/sop/heuristic_solver.hpp"
#include "airhunt/sop/local_search.hpp"
#include "airhunt/sop/tsplib.hpp"

namespace {

using airhunt::sop::SopProblem;

SopProblem Load(const char* name) {
  return airhunt::sop::ReadSopFile(std::string(AIRHUNT_DATA_DIR) + "/sop/" + name + ".sop").value();
}

// n = 18 with no precedence at all: the worst case of the DP at that size (2^16 * 16 states).
SopProblem Unconstrained18() {
  airhunt::Rng rng(42);
  std::vector<double> costs(18 * 18);
  for (double& c : costs) c = static_cast<double>(rng.UniformInt(1, 1000));
  return SopProblem::Create(18, std::move(costs), {}).value();
}

void BM_ExactBr17_10(benchmark::State& state) {
  const SopProblem problem = Load("br17.10");
  for (auto _ : state) {
    auto r = airhunt::sop::SolveSopExact(problem, {}, airhunt::Deadline());
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_ExactBr17_10)->Unit(benchmark::kMillisecond);

void BM_ExactUnconstrained18(benchmark::State& state) {
  const SopProblem problem = Unconstrained18();
  for (auto _ : state) {
    auto r = airhunt::sop::SolveSopExact(problem, {}, airhunt::Deadline());
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_ExactUnconstrained18)->Unit(benchmark::kMillisecond);

// One full SOP-3-exchange descent from the greedy order of ft70.1 (n = 71).
void BM_LocalSearchDescentFt70(benchmark::State& state) {
  const SopProblem problem = Load("ft70.1");
  const std::vector<int> start = airhunt::sop::GreedyOrder(problem);
  airhunt::sop::Sop3Exchange ls(problem);
  for (auto _ : state) {
    ls.SetOrder(start);
    benchmark::DoNotOptimize(ls.Optimize(airhunt::Deadline()));
  }
}
BENCHMARK(BM_LocalSearchDescentFt70)->Unit(benchmark::kMicrosecond);

// One ILS step (perturbation + local search) on kro124p.1 (n = 101), from a local optimum.
void BM_IlsStepKro124p(benchmark::State& state) {
  const SopProblem problem = Load("kro124p.1");
  airhunt::sop::Sop3Exchange ls(problem);
  ls.SetOrder(airhunt::sop::GreedyOrder(problem));
  ls.Optimize(airhunt::Deadline());
  const std::vector<int> local_optimum = ls.order();
  const double cost = ls.cost();
  airhunt::Rng rng(1);
  for (auto _ : state) {
    ls.Restore(local_optimum, cost);
    ls.RandomSwap(rng, 10);
    ls.RandomSwap(rng, 10);
    benchmark::DoNotOptimize(ls.Optimize(airhunt::Deadline()));
  }
}
BENCHMARK(BM_IlsStepKro124p)->Unit(benchmark::kMicrosecond);

// One ILS step on prob.100 (symmetric costs), without (arg 0) and with (arg 1) the
// reversed-segment reconnections: the price per step of the larger neighbourhood.
void BM_IlsStepProb100(benchmark::State& state) {
  const SopProblem problem = Load("prob.100");
  const bool reversed = state.range(0) != 0;
  airhunt::sop::Sop3Exchange ls(problem, /*reversals=*/true, 0, false, reversed);
  ls.SetOrder(airhunt::sop::GreedyOrder(problem));
  ls.Optimize(airhunt::Deadline());
  const std::vector<int> local_optimum = ls.order();
  const double cost = ls.cost();
  airhunt::Rng rng(1);
  for (auto _ : state) {
    ls.Restore(local_optimum, cost);
    ls.RandomSwap(rng, 10);
    ls.RandomSwap(rng, 10);
    benchmark::DoNotOptimize(ls.Optimize(airhunt::Deadline()));
  }
}
BENCHMARK(BM_IlsStepProb100)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One candidate-ILS step on prob.100 (one double-bridge kick + neighbour-list search, k = 10,
// Or-opt segments <= 10), without (first arg 0) and with (1) the segment swaps, without (second
// arg 0) and with (1) depth-2 chains of up to 140 cost units (the default 12 average arcs there);
// compare with BM_IlsStepProb100.
void BM_CandidateIlsStepProb100(benchmark::State& state) {
  const SopProblem problem = Load("prob.100");
  airhunt::sop::CandidateSearch cs(problem, 10, 10, state.range(0) != 0);
  if (state.range(1) != 0) cs.SetChainMaxDelta(140.0);
  cs.SetOrder(airhunt::sop::GreedyOrder(problem));
  cs.Optimize(airhunt::Deadline());
  const std::vector<int> local_optimum = cs.order();
  const double cost = cs.cost();
  airhunt::Rng rng(1);
  for (auto _ : state) {
    cs.Restore(local_optimum, cost);
    cs.Kick(rng, 10);
    benchmark::DoNotOptimize(cs.Optimize(airhunt::Deadline()));
  }
}
BENCHMARK(BM_CandidateIlsStepProb100)->Args({0, 0})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMicrosecond);

void BM_ParseRbg378a(benchmark::State& state) {
  std::string text;
  {
    const SopProblem p = Load("rbg378a");
    text = airhunt::sop::WriteSop(p);
  }
  for (auto _ : state) {
    auto p = airhunt::sop::ParseSop(text, "rbg378a");
    benchmark::DoNotOptimize(p.ok());
  }
}
BENCHMARK(BM_ParseRbg378a)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
