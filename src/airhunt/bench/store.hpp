#pragma once
/// @file
/// The results store: one SQLite database `results.sqlite` in the run directory, one row per run
/// (episode × method × run index), each committed in its own transaction so a killed sweep loses
/// at most the runs in flight. The key (episode_id, method, run) is the primary key: a row can
/// never be counted twice. A `meta` table holds the schema version and the identity of the sweep
/// (suite, suite seed, suite hash, config hash); opening a directory with another identity is
/// refused, so rows of different suites or configs never mix.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/sim/metrics.hpp"

struct sqlite3;

namespace airhunt::bench {

inline constexpr int kStoreSchemaVersion = 2;  ///< 2: the value_signal column
inline constexpr const char* kStoreFileName = "results.sqlite";

/// What a sweep is: rows are comparable only within one identity.
struct StoreIdentity {
  std::string suite;
  std::uint64_t suite_seed = 0;
  std::string suite_hash;   ///< Suite::Hash() as hex
  std::string config_hash;  ///< hash of the effective mission config
  bool operator==(const StoreIdentity&) const = default;
};

struct RunKey {
  std::string episode_id;
  std::string method;
  int run = 0;
  auto operator<=>(const RunKey&) const = default;
};

/// One run's row.
struct RunRecord {
  RunKey key;
  std::string family;
  std::string target_category;
  std::uint64_t run_seed = 0;
  std::string version;       ///< airhunt version + git sha that produced it
  sim::EpisodeMetrics metrics;
  int vlm_queries = 0;
  /// Per-component mean computation times [ms] (e.g. "task1", "global"); stored as JSON.
  std::map<std::string, double> timings_ms;
  /// harness::ValueSignal's numbers (auroc_first, auroc_end, precedence_share, ...); a key is
  /// absent where the figure is undefined (an AUROC with no observed voxel near the target).
  std::map<std::string, double> value_signal;
  double wall_s = 0.0;       ///< wall-clock seconds the run took
};

/// A store open on one directory. Thread-safe: Insert may be called from several threads.
class Store {
 public:
  /// Opens DIR/results.sqlite, creating DIR and the schema when absent. Errors: kInvalidArgument
  /// when the directory holds another sweep (the message names both identities) or another schema
  /// version; kIoError when SQLite fails.
  static Result<std::unique_ptr<Store>> Open(const std::string& dir, const StoreIdentity& identity);
  /// Opens an existing store (for report/merge) and reads its identity. kNotFound when absent.
  static Result<std::unique_ptr<Store>> OpenExisting(const std::string& dir);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  [[nodiscard]] const StoreIdentity& identity() const { return identity_; }
  [[nodiscard]] const std::string& dir() const { return dir_; }

  /// Inserts one row in its own transaction. Returns false (and changes nothing) when a row with
  /// the same key exists.
  [[nodiscard]] Result<bool> Insert(const RunRecord& record);
  /// Keys of every stored row.
  [[nodiscard]] Result<std::set<RunKey>> Keys() const;
  /// Every row, ordered by key.
  [[nodiscard]] Result<std::vector<RunRecord>> ReadAll() const;

 private:
  Store(std::string dir, sqlite3* db, StoreIdentity identity);
  std::string dir_;
  sqlite3* db_ = nullptr;
  StoreIdentity identity_;
  mutable std::mutex mutex_;
};

/// Merges the rows of `inputs` (same identity each, checked) into the store at `out` (created
/// with that identity, or existing with it). Rows already present are skipped. Returns the number
/// of rows added. Errors: kInvalidArgument for mixed identities or no inputs.
[[nodiscard]] Result<int> MergeStores(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace airhunt::bench
