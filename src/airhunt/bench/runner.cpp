#include "airhunt/bench/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "airhunt/core/rng.hpp"

namespace airhunt::bench {

const std::vector<std::string>& KnownMethods() {
  static const std::vector<std::string> m = {"airhunt",       "rec-task1", "rec-task2", "value-greedy", "scalarization",
                                             "two-stage",     "geometric", "sequential", "naive-async", "oracle"};
  return m;
}

const std::vector<std::string>& AblationMethods() {
  static const std::vector<std::string> m = {"rec-task1", "rec-task2", "value-greedy", "scalarization", "two-stage",
                                             "airhunt"};
  return m;
}

std::string RunnerOptions::Validate() const {
  if (methods.empty()) return "methods is empty: give at least one method";
  for (const std::string& m : methods) {
    if (std::find(KnownMethods().begin(), KnownMethods().end(), m) == KnownMethods().end()) {
      std::string known;
      for (const auto& k : KnownMethods()) known += (known.empty() ? "" : ", ") + k;
      return fmt::format("unknown method '{}' (known: {})", m, known);
    }
    if (std::count(methods.begin(), methods.end(), m) > 1) return fmt::format("method '{}' is listed twice", m);
  }
  if (runs < 1) return FieldError("runs", runs, "must be >= 1");
  if (jobs < 1) return FieldError("jobs", jobs, "must be >= 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    return fmt::format("shard {}/{} must satisfy 1 <= k <= n", shard_index, shard_count);
  }
  if (max_runs < 0) return FieldError("max_runs", max_runs, "must be >= 0");
  return "";
}

void VisitFields(FieldVisitor& v, RunnerOptions& o) {
  v.Field("methods", &o.methods, "methods to run");
  v.Field("runs", &o.runs, "runs per episode and method");
  v.Field("jobs", &o.jobs, "worker threads");
  v.Field("shard_index", &o.shard_index, "1-based shard index k of k/n");
  v.Field("shard_count", &o.shard_count, "number of shards n");
  v.Field("max_runs", &o.max_runs, "stop after this many runs (0 = all)");
}

Status ParseShard(const std::string& text, int* index, int* count) {
  const auto slash = text.find('/');
  auto bad = [&] { return InvalidArgument(fmt::format("--shard '{}' must be k/n with 1 <= k <= n, e.g. 2/8", text)); };
  if (slash == std::string::npos) return bad();
  try {
    std::size_t used_k = 0;
    std::size_t used_n = 0;
    const std::string k = text.substr(0, slash);
    const std::string n = text.substr(slash + 1);
    *index = std::stoi(k, &used_k);
    *count = std::stoi(n, &used_n);
    if (used_k != k.size() || used_n != n.size()) return bad();
  } catch (const std::exception&) {
    return bad();
  }
  if (*count < 1 || *index < 1 || *index > *count) return bad();
  return Status::Ok();
}

std::string FormatProgress(const Progress& p, int width) {
  const double fraction = p.total > 0 ? static_cast<double>(p.done) / p.total : 1.0;
  const int filled = static_cast<int>(std::lround(fraction * width));
  auto hms = [](double s) {
    const long t = std::lround(std::max(0.0, s));
    return t >= 3600 ? fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60) : fmt::format("{}m{:02d}s", t / 60, t % 60);
  };
  std::string bar = fmt::format("[{}{}] {:>4}/{:<4} {:3.0f}%  elapsed {}", std::string(static_cast<std::size_t>(filled), '#'),
                                std::string(static_cast<std::size_t>(width - filled), '-'), p.done, p.total,
                                100.0 * fraction, hms(p.elapsed_s));
  if (p.done > 0 && p.done < p.total) bar += "  ETA " + hms(p.eta_s);
  if (p.skipped > 0) bar += fmt::format("  ({} already done)", p.skipped);
  return bar;
}

std::vector<RunKey> PlanRuns(const Suite& suite, const RunnerOptions& o) {
  std::vector<RunKey> keys;
  for (const EpisodeSpec& e : suite.episodes) {
    for (const std::string& m : o.methods) {
      for (int r = 0; r < o.runs; ++r) keys.push_back({e.id, m, r});
    }
  }
  return keys;
}

std::uint64_t RunSeed(const Suite& suite, const RunKey& key) {
  return SplitMix64(suite.seed ^ HashName(fmt::format("{}/{}/{}", key.episode_id, key.method, key.run)));
}

Result<RunnerSummary> RunSweep(const Suite& suite, const RunnerOptions& o, const EpisodeFunction& episode_fn,
                               Store* store, const Clock& clock, const std::string& version,
                               const ProgressFunction& progress, const std::atomic<bool>* stop) {
  if (const std::string why = o.Validate(); !why.empty()) return InvalidArgument(why);
  if (!episode_fn) return InvalidArgument("runner: no episode function");
  if (store == nullptr) return InvalidArgument("runner: no store");
  const double t0 = clock.NowSeconds();
  auto done_keys = store->Keys();
  if (!done_keys.ok()) return done_keys.status();

  RunnerSummary summary;
  std::vector<RunKey> todo;
  const std::vector<RunKey> all = PlanRuns(suite, o);
  // A shard holds whole episodes (every method and run of each), so one shard alone is already a
  // paired comparison of the methods; suite order interleaves the families across shards.
  const std::size_t runs_per_episode = o.methods.size() * static_cast<std::size_t>(o.runs);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::size_t episode = i / runs_per_episode;
    if (static_cast<int>(episode % static_cast<std::size_t>(o.shard_count)) != o.shard_index - 1) continue;
    ++summary.planned;
    if (done_keys->count(all[i]) > 0) {
      ++summary.skipped;
      continue;
    }
    todo.push_back(all[i]);
  }
  if (o.max_runs > 0 && static_cast<int>(todo.size()) > o.max_runs) todo.resize(static_cast<std::size_t>(o.max_runs));

  std::map<std::string, const EpisodeSpec*> by_id;
  for (const EpisodeSpec& e : suite.episodes) by_id[e.id] = &e;

  std::mutex mutex;  // guards next, summary, progress and store_error
  std::size_t next = 0;
  Status store_error;
  auto report = [&] {
    if (!progress) return;
    Progress p;
    p.done = summary.completed + summary.failed;
    p.total = static_cast<int>(todo.size());
    p.skipped = summary.skipped;
    p.elapsed_s = clock.NowSeconds() - t0;
    // Elapsed per finished run already reflects the parallelism (throughput), so it extrapolates.
    p.eta_s = p.done > 0 ? p.elapsed_s / p.done * (p.total - p.done) : 0.0;
    progress(p);
  };
  report();
  auto worker = [&] {
    while (true) {
      RunKey key;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next >= todo.size() || !store_error.ok() || (stop != nullptr && stop->load())) return;
        key = todo[next++];
      }
      const EpisodeSpec& episode = *by_id.at(key.episode_id);
      const std::uint64_t seed = RunSeed(suite, key);
      const double started = clock.NowSeconds();
      // No exception may leave a pool thread (std::terminate): one from an episode is a failed run.
      Result<EpisodeRunOutput> out = [&]() -> Result<EpisodeRunOutput> {
        try {
          return episode_fn(episode, key, seed);
        } catch (const std::exception& e) {
          return Internal(std::string("unexpected error: ") + e.what());
        }
      }();
      const double wall = clock.NowSeconds() - started;
      Status insert_status;
      if (out.ok()) {
        RunRecord row;
        row.key = key;
        row.family = episode.family;
        row.target_category = episode.target_category;
        row.run_seed = seed;
        row.version = version;
        row.metrics = out->metrics;
        row.vlm_queries = out->vlm_queries;
        row.timings_ms = out->timings_ms;
        row.value_signal = out->value_signal;
        row.wall_s = wall;
        auto inserted = store->Insert(row);
        insert_status = inserted.status();
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!insert_status.ok()) {
        store_error = insert_status;
        return;
      }
      if (out.ok()) {
        ++summary.completed;
        if (!out->replay_path.empty()) ++summary.replays;
        if (!out->replay_status.ok() && summary.replay_errors.size() < 20) {
          summary.replay_errors.push_back(
              fmt::format("{}/{}/{}: {}", key.episode_id, key.method, key.run, out->replay_status.ToString()));
        }
      } else {
        ++summary.failed;
        if (summary.errors.size() < 20) {
          summary.errors.push_back(fmt::format("{}/{}/{}: {}", key.episode_id, key.method, key.run, out.status().ToString()));
        }
      }
      report();
    }
  };
  const int threads = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (!store_error.ok()) return store_error;
  summary.wall_s = clock.NowSeconds() - t0;
  return summary;
}

}  // namespace airhunt::bench
