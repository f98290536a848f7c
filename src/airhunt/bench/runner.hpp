#pragma once
/// @file
/// The benchmark runner: runs × episodes × methods, each run seeded from (suite seed, episode,
/// method, run), executed by `jobs` worker threads, every finished run committed to the Store at
/// once. Resumable by construction: the runs already in the store are skipped, so a killed sweep
/// continues where it stopped and nothing is counted twice. `--shard k/n` takes every n-th episode
/// of the suite with all its methods and runs, so n machines cover a sweep exactly once (merge with
/// MergeStores) and each shard on its own compares the methods on the same episodes.
///
/// Threads, not worker processes: the ray caster and the episode code are reentrant (no globals,
/// STYLE.md), threads share one scene cache, and a crash is recovered by rerunning the same command
/// (the store makes that lossless). A crashing episode takes its in-flight siblings down with it;
/// running with --jobs 1 isolates it.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "airhunt/bench/store.hpp"
#include "airhunt/bench/suite.hpp"
#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/sim/metrics.hpp"

namespace airhunt::bench {

/// The method names of DESIGN.md §6–7 (AirHunt, its ablations and baselines), plus `oracle`:
/// the ground-truth path flown at v_max (a reference upper bound, see episode_world.hpp).
[[nodiscard]] const std::vector<std::string>& KnownMethods();
/// The methods of the paper's ablation table (Table II) in its row order.
[[nodiscard]] const std::vector<std::string>& AblationMethods();

struct RunnerOptions {
  std::vector<std::string> methods = {"airhunt"};
  int runs = 3;        ///< paper §VI-A: each episode three times per method
  int jobs = 1;        ///< worker threads
  int shard_index = 1; ///< 1-based k of --shard k/n
  int shard_count = 1;
  /// Stop starting new runs after this many (0 = all); tests use it to simulate a killed sweep.
  int max_runs = 0;
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, RunnerOptions& o);

/// Parses "k/n" (1 <= k <= n). Errors name the text.
[[nodiscard]] Status ParseShard(const std::string& text, int* index, int* count);

/// What an episode function reports for one run.
struct EpisodeRunOutput {
  sim::EpisodeMetrics metrics;
  int vlm_queries = 0;
  std::map<std::string, double> timings_ms;
  std::map<std::string, double> value_signal;  ///< RunRecord::value_signal
  std::string replay_path;  ///< the replay written for this run, "" when none
  Status replay_status;     ///< why a replay that was asked for is missing (the run itself counts)
};

/// Runs one episode (key.method, run key.run) with one seed. Must be callable from several
/// threads at once.
using EpisodeFunction =
    std::function<Result<EpisodeRunOutput>(const EpisodeSpec& episode, const RunKey& key, std::uint64_t run_seed)>;

struct Progress {
  int done = 0;        ///< runs finished in this invocation (including failed ones)
  int total = 0;       ///< runs to do in this invocation (already stored ones excluded)
  int skipped = 0;     ///< runs found in the store and skipped
  double elapsed_s = 0.0;
  double eta_s = 0.0;  ///< remaining, from the mean run time so far and the job count
};
using ProgressFunction = std::function<void(const Progress&)>;

/// "[########------------]  12/85  14%  elapsed 1m02s  ETA 7m12s" (width = bar characters).
[[nodiscard]] std::string FormatProgress(const Progress& progress, int width = 30);

struct RunnerSummary {
  int planned = 0;   ///< runs in this shard
  int skipped = 0;   ///< already in the store
  int completed = 0; ///< run and stored now
  int failed = 0;    ///< episode function returned an error (not stored; rerun retries them)
  std::vector<std::string> errors;  ///< "<episode>/<method>/<run>: <message>", first 20
  int replays = 0;   ///< replays written
  std::vector<std::string> replay_errors;  ///< runs stored without the replay asked for, first 20
  double wall_s = 0.0;
};

/// The run list of a sweep in its deterministic order (episode, method, run), before sharding.
[[nodiscard]] std::vector<RunKey> PlanRuns(const Suite& suite, const RunnerOptions& options);
/// The seed of one run: a hash of suite seed, episode id, method and run index (not of the
/// shard or job count, so results do not depend on how a sweep was split).
[[nodiscard]] std::uint64_t RunSeed(const Suite& suite, const RunKey& key);

/// Runs the shard's missing runs. `version` is written into every row. `stop`, when set, makes
/// the workers finish their current run and return (Ctrl-C). Errors: invalid options, unknown
/// method, store failures. Episode failures are counted in the summary, not returned.
[[nodiscard]] Result<RunnerSummary> RunSweep(const Suite& suite, const RunnerOptions& options,
                                             const EpisodeFunction& episode_fn, Store* store, const Clock& clock,
                                             const std::string& version, const ProgressFunction& progress = {},
                                             const std::atomic<bool>* stop = nullptr);

}  // namespace airhunt::bench
