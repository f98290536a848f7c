// `airhunt sop solve FILE.sop` and `airhunt sop bench DIR`: the SOP solver on TSPLIB files.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/planning/tour_record.hpp"
#include "airhunt/sop/best_known.hpp"
#include "airhunt/sop/solver.hpp"
#include "airhunt/sop/tsplib.hpp"
#include "airhunt/core/input_file.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

// Process CPU time: with --cpu-time the budget is measured in CPU seconds of this process, so
// figures taken on a machine shared with other jobs stay comparable to a quiet machine.
class CpuClock final : public Clock {
 public:
  [[nodiscard]] double NowSeconds() const override {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};

// The clock the budget is measured on.
const Clock& BudgetClock(bool cpu_time) {
  static const SteadyClock steady;
  static const CpuClock cpu;
  return cpu_time ? static_cast<const Clock&>(cpu) : steady;
}

// Integral costs as JSON integers (no "2125.0"), others as doubles.
nlohmann::json CostJson(double cost) {
  if (!std::isfinite(cost)) return nullptr;
  if (cost == std::floor(cost) && std::abs(cost) < 9.0e15) return static_cast<std::int64_t>(cost);
  return cost;
}

struct SolveFlags {
  std::string file;
  double time_limit_s = 1.0;
  bool time_limit_given = false;
  std::uint64_t seed = 1;
  bool seed_given = false;
  bool json = false;
  bool cpu_time = false;
  std::string config;
};

// Config file first, then the flags that were given on the command line.
Status LoadOptions(const std::string& config, const double* time_limit_s, const std::uint64_t* seed,
                   sop::SopOptions* options) {
  if (!config.empty()) AIRHUNT_RETURN_IF_ERROR(LoadOptionsFromYamlFile(config, options));
  if (time_limit_s != nullptr) options->time_limit_s = *time_limit_s;
  if (seed != nullptr) options->seed = *seed;
  if (const std::string why = options->Validate(); !why.empty()) {
    return InvalidArgument((config.empty() ? std::string("options") : "options (config '" + config + "' and flags)") + ": " + why);
  }
  return Status::Ok();
}

int RunSolve(const SolveFlags& flags) {
  sop::SopOptions options;
  if (Status s = LoadOptions(flags.config, flags.time_limit_given ? &flags.time_limit_s : nullptr,
                             flags.seed_given ? &flags.seed : nullptr, &options);
      !s.ok()) {
    return ReportError(s);
  }
  Result<sop::SopProblem> problem = sop::ReadSopFile(flags.file);
  if (!problem.ok()) return ReportError(problem.status());
  const Clock& clock = BudgetClock(flags.cpu_time);
  Result<sop::SopResult> solved = sop::SolveSop(*problem, options, clock);
  if (!solved.ok()) return ReportError(solved.status());
  const sop::SopResult& r = *solved;
  if (flags.json) {
    nlohmann::json out;
    out["status"] = sop::SopStatusName(r.status);
    out["cost"] = CostJson(r.cost);
    out["tour"] = r.order;
    out["proven_optimal"] = r.proven_optimal;
    out["n"] = problem->size();
    out["time_ms"] = r.elapsed_s * 1000.0;
    out["algorithm"] = sop::SopAlgorithmName(r.algorithm);
    out["iterations"] = r.iterations;
    out["message"] = r.message;
    out["file"] = flags.file;
    std::cout << JsonText(out) << "\n";
  } else {
    std::cout << "file:      " << flags.file << " (n = " << problem->size() << ")\n";
    std::cout << "status:    " << sop::SopStatusName(r.status) << (r.proven_optimal ? " (proven)" : "") << "\n";
    if (r.status == sop::SopStatus::kInfeasible) {
      std::cout << "reason:    " << r.message << "\n";
    } else if (!r.order.empty()) {
      std::cout << "cost:      " << sop::FormatCost(r.cost) << "\n";
      std::cout << "tour:     ";
      for (int v : r.order) std::cout << ' ' << v;
      std::cout << "\n";
    }
    std::printf("time:      %.1f ms (%s, %lld iterations)\n", r.elapsed_s * 1000.0,
                sop::SopAlgorithmName(r.algorithm), static_cast<long long>(r.iterations));
  }
  return r.order.empty() ? kExitFailure : kExitOk;
}

struct BenchFlags {
  std::string dir;
  double time_limit_s = 1.0;
  double large_time_limit_s = 10.0;
  std::uint64_t seed = 1;
  bool json = false;
  bool cpu_time = false;
  std::string config;
};

int RunBench(const BenchFlags& flags) {
  namespace fs = std::filesystem;
  sop::SopOptions base;
  if (Status s = LoadOptions(flags.config, &flags.time_limit_s, &flags.seed, &base); !s.ok()) return ReportError(s);
  if (!(flags.large_time_limit_s > 0.0)) {
    return ReportError(InvalidArgument("--large-time-limit must be > 0, got " + std::to_string(flags.large_time_limit_s)));
  }
  if (!(flags.time_limit_s > 0.0)) {
    return ReportError(InvalidArgument("--time-limit must be > 0, got " + std::to_string(flags.time_limit_s)));
  }
  std::error_code ec;
  if (!fs::is_directory(flags.dir, ec)) return ReportError(NotFound("benchmark directory '" + flags.dir + "' not found"));
  const std::string table_path = (fs::path(flags.dir) / "BEST_KNOWN.tsv").string();
  Result<std::map<std::string, sop::BestKnown>> best = sop::ReadBestKnownTable(table_path);
  if (!best.ok()) return ReportError(best.status());

  struct Entry {
    std::string name;
    std::string path;
    sop::SopProblem problem;
  };
  std::vector<Entry> entries;
  for (const auto& item : fs::directory_iterator(flags.dir)) {
    if (item.path().extension() != ".sop") continue;
    Result<sop::SopProblem> p = sop::ReadSopFile(item.path().string());
    if (!p.ok()) return ReportError(p.status());
    entries.push_back({item.path().stem().string(), item.path().string(), std::move(p).value()});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.problem.size() != b.problem.size() ? a.problem.size() < b.problem.size() : a.name < b.name;
  });
  if (entries.empty()) return ReportError(NotFound("no .sop files in '" + flags.dir + "'"));

  const Clock& clock = BudgetClock(flags.cpu_time);
  nlohmann::json rows = nlohmann::json::array();
  int small_total = 0, small_ok = 0, large_total = 0, large_ok = 0, proven = 0;
  if (!flags.json) {
    std::printf("%-10s %4s %9s %9s %8s %8s %6s %-6s %s\n", "instance", "n", "cost", "best", "gap%", "time_s",
                "proven", "target", "algorithm");
    std::fflush(stdout);
  }
  for (const Entry& e : entries) {
    const int n = e.problem.size();
    const bool small = n <= 100;
    sop::SopOptions options = base;
    options.time_limit_s = small ? flags.time_limit_s : flags.large_time_limit_s;
    Result<sop::SopResult> solved = sop::SolveSop(e.problem, options, clock);
    if (!solved.ok()) return ReportError(solved.status());
    const sop::SopResult& r = *solved;
    const auto it = best->find(e.name);
    const bool has_best = it != best->end();
    const double bks = has_best ? it->second.cost : NAN;
    const double gap = has_best && bks > 0 ? 100.0 * (r.cost - bks) / bks : (has_best && r.cost == bks ? 0.0 : NAN);
    const double target = small ? 0.5 : 3.0;
    const bool meets = has_best && std::isfinite(r.cost) && gap <= target + 1e-9;
    if (has_best && it->second.n != n) {
      Logger().warn("{}: n = {} in the file but {} in BEST_KNOWN.tsv", e.name, n, it->second.n);
    }
    (small ? small_total : large_total) += 1;
    (small ? small_ok : large_ok) += meets ? 1 : 0;
    proven += r.proven_optimal ? 1 : 0;
    if (flags.json) {
      rows.push_back({{"instance", e.name}, {"n", n}, {"status", sop::SopStatusName(r.status)},
                      {"cost", CostJson(r.cost)}, {"best_known", has_best ? CostJson(bks) : nlohmann::json(nullptr)},
                      {"gap_percent", std::isfinite(gap) ? nlohmann::json(gap) : nlohmann::json(nullptr)},
                      {"time_s", r.elapsed_s}, {"proven_optimal", r.proven_optimal}, {"meets_target", meets},
                      {"algorithm", sop::SopAlgorithmName(r.algorithm)}, {"iterations", r.iterations}});
    } else {
      std::printf("%-10s %4d %9s %9s %8.3f %8.3f %6s %-6s %s\n", e.name.c_str(), n, sop::FormatCost(r.cost).c_str(),
                  has_best ? sop::FormatCost(bks).c_str() : "?", gap, r.elapsed_s, r.proven_optimal ? "yes" : "no",
                  meets ? "ok" : "MISS", sop::SopAlgorithmName(r.algorithm));
      std::fflush(stdout);
    }
  }
  if (flags.json) {
    nlohmann::json out;
    out["instances"] = rows;
    out["summary"] = {{"small_meeting_target", small_ok}, {"small_total", small_total},
                      {"large_meeting_target", large_ok}, {"large_total", large_total},
                      {"proven_optimal", proven}, {"time_limit_s", flags.time_limit_s},
                      {"large_time_limit_s", flags.large_time_limit_s}};
    std::cout << JsonText(out) << "\n";
  } else {
    std::printf("summary: %d/%d meet the target (n <= 100: %d/%d within 0.5%% in %gs; n > 100: %d/%d within 3%% in %gs); "
                "%d proven optimal\n",
                small_ok + large_ok, small_total + large_total, small_ok, small_total, flags.time_limit_s, large_ok,
                large_total, flags.large_time_limit_s, proven);
  }
  return kExitOk;
}

struct ToursFlags {
  std::vector<std::string> files;
  std::string config;
  std::string reference_config;
  std::int64_t reference_iterations = 2000;
  int repeats = 3;
  bool json = false;
};

// The q-quantile (nearest rank) of an ascending sample; NaN when empty.
double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * static_cast<double>(sorted.size())))];
}

// Solves recorded in-flight tour problems again (planning/tour_record.hpp) with the given tour
// options: wall time per solve, and the tour cost and first cluster against a long solve.
int RunTours(const ToursFlags& flags) {
  planning::TourOptions options;
  if (!flags.config.empty()) {
    if (Status s = LoadOptionsFromYamlFile(flags.config, &options); !s.ok()) return ReportError(s);
  }
  if (const std::string why = options.Validate(); !why.empty()) return ReportError(InvalidArgument("tour options: " + why));
  if (flags.reference_iterations < 0) {
    return ReportError(InvalidArgument("--reference-iterations must be >= 0, got " + std::to_string(flags.reference_iterations)));
  }
  if (flags.repeats < 1) return ReportError(InvalidArgument("--repeats must be >= 1, got " + std::to_string(flags.repeats)));
  // One reference for every --config, so that their gaps compare: the built-in tour options (or
  // --reference-config) with --reference-iterations.
  planning::TourOptions reference;
  if (!flags.reference_config.empty()) {
    if (Status st = LoadOptionsFromYamlFile(flags.reference_config, &reference); !st.ok()) return ReportError(st);
  }
  if (flags.reference_iterations > 0) reference.sop_max_iterations = flags.reference_iterations;
  if (const std::string why = reference.Validate(); !why.empty()) {
    return ReportError(InvalidArgument("reference tour options: " + why));
  }
  std::vector<planning::TourRecord> records;
  for (const std::string& file : flags.files) {
    // A directory opens as an empty stream: "no tour records" would hide the mistake.
    if (Status s = CheckInputFile(file, "tour records file"); !s.ok()) return ReportError(s);
    Result<std::vector<planning::TourRecord>> r = planning::ReadTourRecords(file);
    if (!r.ok()) return ReportError(r.status());
    records.insert(records.end(), r->begin(), r->end());
  }
  if (records.empty()) return ReportError(InvalidArgument("no tour records in the given files"));
  // A simulated clock does not advance while solving: the iteration caps bound every solve, so the
  // orders do not depend on the machine; the steady clock only times.
  const SimClock still;
  const SteadyClock wall;
  std::vector<double> solve_ms, gap_percent;
  int same_first = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const planning::TourRecord& rec = records[i];
    planning::TourResult r;
    for (int k = 0; k < flags.repeats; ++k) {
      const double t0 = wall.NowSeconds();
      r = planning::PlanTour(rec.strategy, rec.problem, options, rec.two_stage_value_threshold, still);
      solve_ms.push_back(1e3 * (wall.NowSeconds() - t0));
    }
    if (!r.status.ok()) return ReportError(r.status.WithContext("tour record " + std::to_string(i + 1)));
    if (flags.reference_iterations > 0) {
      const planning::TourResult ref =
          planning::PlanTour(rec.strategy, rec.problem, reference, rec.two_stage_value_threshold, still);
      if (!ref.status.ok()) return ReportError(ref.status.WithContext("tour record " + std::to_string(i + 1)));
      // Costs of 1e308 sum to inf, and inf - inf gave a gap of nan ("+-nan %").
      if (!std::isfinite(r.cost_s) || !std::isfinite(ref.cost_s)) {
        return ReportError(InvalidArgument(fmt::format(
            "tour record {}: the tour costs {} s (reference {} s), not a finite number: the record's costs_s are too "
            "large to add up; no gap can be computed",
            i + 1, r.cost_s, ref.cost_s)));
      }
      gap_percent.push_back(ref.cost_s > 0.0 ? 100.0 * (r.cost_s - ref.cost_s) / ref.cost_s : 0.0);
      same_first += !r.order.empty() && !ref.order.empty() && r.order.front() == ref.order.front() ? 1 : 0;
    }
  }
  std::sort(solve_ms.begin(), solve_ms.end());
  std::sort(gap_percent.begin(), gap_percent.end());
  const double gap_mean = gap_percent.empty() ? NAN
                                              : std::accumulate(gap_percent.begin(), gap_percent.end(), 0.0) /
                                                    static_cast<double>(gap_percent.size());
  const double same_first_percent =
      gap_percent.empty() ? NAN : 100.0 * same_first / static_cast<double>(records.size());
  const auto or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  if (flags.json) {
    std::cout << nlohmann::json{{"records", records.size()},
                                {"sop_max_iterations", options.sop_max_iterations},
                                {"sop_chain_max_arcs", options.sop_chain_max_arcs},
                                {"reference_iterations", flags.reference_iterations},
                                {"solve_ms_median", Quantile(solve_ms, 0.5)},
                                {"solve_ms_p90", Quantile(solve_ms, 0.9)},
                                {"gap_percent_mean", or_null(gap_mean)},
                                {"gap_percent_p90", or_null(Quantile(gap_percent, 0.9))},
                                {"gap_percent_max", or_null(Quantile(gap_percent, 1.0))},
                                {"same_first_cluster_percent", or_null(same_first_percent)}}
                     .dump(-1, ' ', false, kReplaceInvalidUtf8)
              << "\n";
  } else {
    std::printf("%zu tours, %lld iterations, chains %g arcs: solve median %.3f ms, p90 %.3f ms\n", records.size(),
                static_cast<long long>(options.sop_max_iterations), options.sop_chain_max_arcs,
                Quantile(solve_ms, 0.5), Quantile(solve_ms, 0.9));
    if (!gap_percent.empty()) {
      // Never "nan %": a value that is not finite prints as n/a.
      const auto percent = [](double x) { return std::isfinite(x) ? fmt::format("{:+.3f} %", x) : std::string("n/a"); };
      std::printf("against %lld iterations: tour cost %s mean, %s p90, %s max; same first cluster %s\n",
                  static_cast<long long>(flags.reference_iterations), percent(gap_mean).c_str(),
                  percent(Quantile(gap_percent, 0.9)).c_str(), percent(Quantile(gap_percent, 1.0)).c_str(),
                  std::isfinite(same_first_percent) ? fmt::format("{:.1f} %", same_first_percent).c_str() : "n/a");
    }
  }
  return kExitOk;
}

}  // namespace

void AddSopCommand(CLI::App& app, Action* action) {
  CLI::App* sop = app.add_subcommand("sop", "Sequential Ordering Problem solver (TSPLIB .sop files)");
  sop->require_subcommand(1);

  auto solve_flags = std::make_shared<SolveFlags>();
  CLI::App* solve = sop->add_subcommand(
      "solve", "Solve one .sop file. Exit 0 with a tour, 1 when none exists (cyclic precedence) or none was "
               "found in time, 2 for a bad file or option.");
  solve->add_option("file", solve_flags->file, "TSPLIB .sop file")->required();
  CLI::Option* time_limit =
      solve->add_option("--time-limit", solve_flags->time_limit_s, "time budget [s] (default 1, or the config's)");
  CLI::Option* seed = solve->add_option("--seed", solve_flags->seed, "random seed of the heuristic")->transform(SeedCheck());
  solve->add_flag("--json", solve_flags->json, "print one JSON object on stdout");
  solve->add_flag("--cpu-time", solve_flags->cpu_time,
                  "measure the budget and time in process CPU seconds instead of wall time (loaded machines)");
  solve->add_option("--config", solve_flags->config, "YAML file with SopOptions fields");
  solve->callback([action, solve_flags, time_limit, seed] {
    solve_flags->time_limit_given = time_limit->count() > 0;
    solve_flags->seed_given = seed->count() > 0;
    *action = [solve_flags] { return RunSolve(*solve_flags); };
  });

  auto bench_flags = std::make_shared<BenchFlags>();
  CLI::App* bench = sop->add_subcommand(
      "bench", "Solve every .sop file in DIR and compare with DIR/BEST_KNOWN.tsv (targets: gap <= 0.5% for "
               "n <= 100, <= 3% for larger)");
  bench->add_option("dir", bench_flags->dir, "directory with .sop files and BEST_KNOWN.tsv")->required();
  bench->add_option("--time-limit", bench_flags->time_limit_s, "time budget per instance with n <= 100 [s]")
      ->capture_default_str();
  bench->add_option("--large-time-limit", bench_flags->large_time_limit_s, "time budget per larger instance [s]")
      ->capture_default_str();
  bench->add_option("--seed", bench_flags->seed, "random seed")->capture_default_str()->transform(SeedCheck());
  bench->add_flag("--json", bench_flags->json, "print one JSON object on stdout");
  bench->add_flag("--cpu-time", bench_flags->cpu_time,
                  "measure budgets and times in process CPU seconds instead of wall time (loaded machines)");
  bench->add_option("--config", bench_flags->config, "YAML file with SopOptions fields");
  bench->callback([action, bench_flags] { *action = [bench_flags] { return RunBench(*bench_flags); }; });

  auto tours_flags = std::make_shared<ToursFlags>();
  CLI::App* tours = sop->add_subcommand(
      "tours", "Solve tour problems recorded in flight (`airhunt run --record-tours FILE`) again: solve time, and "
               "tour cost and first cluster against a long solve");
  tours->add_option("files", tours_flags->files, "files written by --record-tours")->required();
  tours->add_option("--config", tours_flags->config,
                    "YAML file with tour options (the fields of exploration.planner.tour in configs/default.yaml)");
  tours->add_option("--reference-iterations", tours_flags->reference_iterations,
                    "SOP iterations of the reference solve (0 = no reference, times only)")
      ->capture_default_str();
  tours->add_option("--reference-config", tours_flags->reference_config,
                    "YAML tour options of the reference solve (default: the built-in ones; its iterations are "
                    "--reference-iterations)");
  tours->add_option("--repeats", tours_flags->repeats, "timed solves per tour")->capture_default_str();
  tours->add_flag("--json", tours_flags->json, "print one JSON object on stdout");
  tours->callback([action, tours_flags] { *action = [tours_flags] { return RunTours(*tours_flags); }; });
}

}  // namespace airhunt::app
