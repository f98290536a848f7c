// `airhunt bench ...`: run a benchmark suite into a results directory, merge shard directories,
// write the report, list a suite's episodes.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "airhunt/bench/episode_world.hpp"
#include "airhunt/bench/mission_episode.hpp"
#include "airhunt/bench/replays.hpp"
#include "airhunt/bench/report.hpp"
#include "airhunt/bench/runner.hpp"
#include "airhunt/bench/store.hpp"
#include "airhunt/bench/suite.hpp"
#include "airhunt/core/clock.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/version.hpp"
#include "airhunt/harness/episode_config.hpp"
#include "airhunt/world/scene.hpp"
#include "airhunt/core/output_file.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

using nlohmann::json;

// Ctrl-C: finish the runs in flight (their rows are committed), then stop; rerun to resume.
std::atomic<bool> g_stop{false};
extern "C" void OnInterrupt(int) { g_stop = true; }

struct BenchArgs {
  std::string suite;
  std::optional<std::uint64_t> suite_seed;
  std::string methods = "airhunt";
  int runs = 3;
  int jobs = 1;
  std::string shard = "1/1";
  std::string out;
  std::string config;
  int max_runs = 0;
  bool replays = false;
  bool json = false;
};

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int RunBench(const BenchArgs& a) {
  if (a.suite.empty()) return ReportError(InvalidArgument("bench: --suite is required (paper, quick or ci)"));
  if (a.out.empty()) return ReportError(InvalidArgument("bench: --out DIR is required"));
  bench::RunnerOptions o;
  o.methods = SplitComma(a.methods);
  o.runs = a.runs;
  o.jobs = a.jobs;
  o.max_runs = a.max_runs;
  if (Status s = bench::ParseShard(a.shard, &o.shard_index, &o.shard_count); !s.ok()) return ReportError(s);
  if (const std::string why = o.Validate(); !why.empty()) return ReportError(InvalidArgument("bench: " + why));
  if (std::find(bench::SuiteNames().begin(), bench::SuiteNames().end(), a.suite) == bench::SuiteNames().end()) {
    return ReportError(bench::BuildSuite(a.suite, a.suite_seed).status());
  }
  harness::EpisodeConfig config;
  if (!a.config.empty()) {
    auto loaded = harness::LoadEpisodeConfig(a.config);
    if (!loaded.ok()) return ReportError(loaded.status());
    config = std::move(loaded).value();
    if (Status s = bench::CheckSuiteOwnedKeys(config, a.config); !s.ok()) return ReportError(s);
  }
  // The effective config's hash keys the results directory (comments and key order don't count).
  const std::string config_hash = world::HashToHex(HashOptions(config));
  SteadyClock clock;
  bench::WorldCache cache(world::GenerateScene, std::max(3, a.jobs + 1), bench::GroundTruthOptionsOf(config), &clock);
  bench::SweepReplayOptions replays;
  replays.enabled = a.replays;
  const bench::EpisodeFunction episode_fn = bench::MakeMissionEpisodeFunction(&cache, config, &clock, replays, a.out);

  const double t0 = clock.NowSeconds();
  Logger().info("building suite '{}'…", a.suite);
  auto suite = bench::BuildSuite(a.suite, a.suite_seed);
  if (!suite.ok()) return ReportError(suite.status());
  Logger().info("suite '{}' seed {}: {} episodes, {} target categories ({:.1f} s)", suite->name, suite->seed,
                 suite->episodes.size(), suite->CategoryCount(), clock.NowSeconds() - t0);
  const bench::StoreIdentity identity{suite->name, suite->seed, world::HashToHex(suite->Hash()), config_hash};
  auto store = bench::Store::Open(a.out, identity);
  if (!store.ok()) return ReportError(store.status());
  if (const int stale = bench::RemoveReplayTemporaries(a.out); stale > 0) {
    Logger().info("removed {} unfinished replay(s) of an interrupted sweep (their runs are redone)", stale);
  }
  {
    json list = json::array();
    for (const auto& e : suite->episodes) {
      list.push_back({{"id", e.id}, {"family", e.family}, {"world_seed", e.world_seed}, {"world_size_m", e.world_size_m},
                      {"target_instance", e.target_instance}, {"target_category", e.target_category},
                      {"start", {e.start.p_W.x(), e.start.p_W.y(), e.start.p_W.z(), e.start.yaw_rad}},
                      {"instruction", e.instruction}, {"time_limit_s", e.time_limit_s}});
    }
    // What was run and the effective config, next to the results.
    if (Status s = WriteFileAtomically(a.out + "/episodes.json",
                                       JsonText(list, 2) + "\n");
        !s.ok()) {
      return ReportError(s);
    }
    if (Status s = WriteFileAtomically(a.out + "/config.yaml", DumpOptionsToYaml(config)); !s.ok()) {
      return ReportError(s);
    }
  }

  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_line_s = -1e9;
  auto progress = [&](const bench::Progress& p) {
    // A redrawn bar on a terminal; a line every 10 s (and the last one) in a log file.
    const std::string bar = bench::FormatProgress(p);
    if (tty) {
      std::fprintf(stderr, "\r%s", bar.c_str());
      if (p.done == p.total) std::fprintf(stderr, "\n");
    } else if (p.elapsed_s - last_line_s >= 10.0 || p.done == p.total) {
      std::fprintf(stderr, "%s\n", bar.c_str());
      last_line_s = p.elapsed_s;
    }
  };
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  const std::string version = fmt::format("{} ({})", kVersion, kGitSha);
  auto summary = bench::RunSweep(*suite, o, episode_fn, store->get(), clock, version, progress, &g_stop);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!summary.ok()) return ReportError(summary.status());
  for (const std::string& e : summary->errors) Logger().error("run failed: {}", e);
  for (const std::string& e : summary->replay_errors) Logger().warn("run stored without its replay: {}", e);
  const double wall = clock.NowSeconds() - t0;
  if (a.json) {
    std::cout << json{{"suite", suite->name},         {"suite_seed", suite->seed},   {"episodes", suite->episodes.size()},
                      {"planned", summary->planned},  {"skipped", summary->skipped}, {"completed", summary->completed},
                      {"failed", summary->failed},    {"interrupted", g_stop.load()}, {"wall_s", wall},
                      {"replays", summary->replays},  {"out", a.out}}
                     .dump(-1, ' ', false, kReplaceInvalidUtf8)
              << "\n";
  } else {
    std::cout << fmt::format("{} runs planned in this shard: {} done now, {} already stored, {} failed; {:.1f} s; "
                             "results in {}\n",
                             summary->planned, summary->completed, summary->skipped, summary->failed, wall, a.out);
    if (a.replays) std::cout << fmt::format("{} replays written to {}/replays\n", summary->replays, a.out);
  }
  if (g_stop) return kExitFailure;
  return summary->failed > 0 ? kExitFailure : kExitOk;
}

}  // namespace

void AddBenchCommand(CLI::App& app, Action* action) {
  CLI::App* cmd = app.add_subcommand("bench", "Run a benchmark suite (paper, quick, ci); merge shards; write the report");
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("--suite", a->suite, "paper (85 episodes), quick (8) or ci (2)");
  cmd->add_option("--suite-seed", a->suite_seed, "build a fresh suite of the same shape from this seed")
      ->transform(SeedCheck());
  cmd->add_option("--methods", a->methods, "comma-separated methods (airhunt, rec-task1, …, oracle)")->capture_default_str();
  cmd->add_option("--runs", a->runs, "runs per episode and method")->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "parallel worker threads")->capture_default_str();
  cmd->add_option("--shard", a->shard, "run only shard k of n (k/n), merge later with `airhunt bench merge`")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "results directory (results.sqlite; rerun the same command to resume)");
  cmd->add_option("--config", a->config, "mission config YAML (its hash keys the results directory)");
  cmd->add_option("--max-runs", a->max_runs, "stop after this many runs (0 = all)")->capture_default_str();
  cmd->add_flag("--replays", a->replays,
                "record run 0 of every episode and method into OUT/replays/<episode>-<method>.replay.gz "
                "(a few MB each; `bench report` draws figures from them)");
  cmd->add_flag("--json", a->json, "print one JSON object with the counts on stdout");

  auto merge_out = std::make_shared<std::string>();
  auto merge_in = std::make_shared<std::vector<std::string>>();
  CLI::App* merge = cmd->add_subcommand("merge", "Merge shard result directories: airhunt bench merge OUT DIR...");
  merge->add_option("out", *merge_out, "output results directory")->required();
  merge->add_option("dirs", *merge_in, "shard results directories")->required();

  auto report_dir = std::make_shared<std::string>();
  auto report_json = std::make_shared<bool>(false);
  CLI::App* report = cmd->add_subcommand(
      "report", "Write report.md, summary.json, failure_breakdown.png (and figures/ from replays/) in DIR");
  report->add_option("dir", *report_dir, "results directory")->required();
  report->add_flag("--json", *report_json, "print summary.json on stdout");

  auto suite_args = std::make_shared<BenchArgs>();
  CLI::App* list = cmd->add_subcommand("suite", "Print a suite's episodes as JSON");
  list->add_option("--suite", suite_args->suite, "paper, quick or ci")->required();
  list->add_option("--suite-seed", suite_args->suite_seed, "suite seed")->transform(SeedCheck());

  merge->callback([action, merge_out, merge_in] {
    *action = [merge_out, merge_in] {
      const auto added = bench::MergeStores(*merge_out, *merge_in);
      if (!added.ok()) return ReportError(added.status());
      const auto replays = bench::MergeReplays(*merge_out, *merge_in);
      if (!replays.ok()) return ReportError(replays.status());
      std::cout << fmt::format("merged {} directories into {}: {} rows added, {} replays copied\n", merge_in->size(),
                               *merge_out, *added, *replays);
      return kExitOk;
    };
  });
  report->callback([action, report_dir, report_json] {
    *action = [report_dir, report_json] {
      const auto summary = bench::WriteReport(*report_dir);
      if (!summary.ok()) return ReportError(summary.status());
      if (*report_json) {
        std::cout << JsonText(bench::SummaryToJson(*summary)) << "\n";
      } else {
        std::cout << fmt::format("wrote {0}/report.md, {0}/summary.json, {0}/failure_breakdown.png{1}\n", *report_dir,
                                 std::filesystem::is_directory(std::filesystem::path(*report_dir) / bench::kFigureDirName)
                                     ? fmt::format(" and {}/{}/*.png", *report_dir, bench::kFigureDirName)
                                     : std::string());
      }
      return kExitOk;
    };
  });
  list->callback([action, suite_args] {
    *action = [suite_args] {
      const auto suite = bench::BuildSuite(suite_args->suite, suite_args->suite_seed);
      if (!suite.ok()) return ReportError(suite.status());
      json episodes = json::array();
      for (const auto& e : suite->episodes) {
        episodes.push_back({{"id", e.id}, {"family", e.family}, {"world_seed", e.world_seed},
                            {"target_category", e.target_category}, {"instruction", e.instruction},
                            {"start_distance_m", e.start_distance_m}});
      }
      std::cout << json{{"suite", suite->name}, {"seed", suite->seed}, {"hash", world::HashToHex(suite->Hash())},
                        {"categories", suite->CategoryCount()}, {"episodes", episodes}}
                       .dump(1, ' ', false, kReplaceInvalidUtf8)
                << "\n";
      return kExitOk;
    };
  });
  cmd->callback([action, a, merge, report, list] {
    if (merge->parsed() || report->parsed() || list->parsed()) return;
    *action = [a] { return RunBench(*a); };
  });
}

}  // namespace airhunt::app
