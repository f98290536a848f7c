#include "airhunt/bench/store.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>

namespace airhunt::bench {
namespace {

namespace fs = std::filesystem;

Status SqlError(sqlite3* db, const std::string& what) {
  return IoError(fmt::format("results store: {}: {}", what, db ? sqlite3_errmsg(db) : "no database"));
}

Status Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string message = err ? err : "unknown error";
    sqlite3_free(err);
    return IoError(fmt::format("results store: '{}': {}", sql, message));
  }
  return Status::Ok();
}

/// RAII prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  [[nodiscard]] bool ok() const { return stmt_ != nullptr; }
  sqlite3_stmt* get() { return stmt_; }
  void Text(int i, const std::string& s) { sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT); }
  void Int(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Real(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  std::string ColText(int i) {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  std::int64_t ColInt(int i) { return sqlite3_column_int64(stmt_, i); }
  double ColReal(int i) { return sqlite3_column_double(stmt_, i); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
  episode_id TEXT NOT NULL, method TEXT NOT NULL, run INTEGER NOT NULL,
  family TEXT NOT NULL, target_category TEXT NOT NULL,
  run_seed TEXT NOT NULL, version TEXT NOT NULL,
  success INTEGER NOT NULL, oracle_success INTEGER NOT NULL, spl REAL NOT NULL, dtg_m REAL NOT NULL,
  ft_s REAL NOT NULL, path_length_m REAL NOT NULL, shortest_path_m REAL NOT NULL, min_distance_m REAL NOT NULL,
  failure TEXT NOT NULL, vlm_queries INTEGER NOT NULL, timings_ms TEXT NOT NULL, wall_s REAL NOT NULL,
  value_signal TEXT NOT NULL,
  PRIMARY KEY (episode_id, method, run));
)sql";

std::string Describe(const StoreIdentity& id) {
  return fmt::format("suite '{}' seed {} (suite hash {}, config hash {})", id.suite, id.suite_seed, id.suite_hash,
                     id.config_hash);
}

Result<std::map<std::string, std::string>> ReadMeta(sqlite3* db) {
  Statement s(db, "SELECT key, value FROM meta");
  if (!s.ok()) return SqlError(db, "reading meta");
  std::map<std::string, std::string> meta;
  while (sqlite3_step(s.get()) == SQLITE_ROW) meta[s.ColText(0)] = s.ColText(1);
  return meta;
}

Result<sqlite3*> OpenDb(const std::string& path, bool create) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const Status s = SqlError(db, fmt::format("cannot open '{}'", path));
    sqlite3_close(db);
    return s;
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

}  // namespace

Store::Store(std::string dir, sqlite3* db, StoreIdentity identity)
    : dir_(std::move(dir)), db_(db), identity_(std::move(identity)) {}

Store::~Store() { sqlite3_close(db_); }

Result<std::unique_ptr<Store>> Store::Open(const std::string& dir, const StoreIdentity& identity) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return IoError(fmt::format("cannot create results directory '{}': {}", dir, ec.message()));
  const std::string path = (fs::path(dir) / kStoreFileName).string();
  auto db = OpenDb(path, true);
  if (!db.ok()) return db.status();
  std::unique_ptr<Store> store(new Store(dir, *db, identity));
  AIRHUNT_RETURN_IF_ERROR(Exec(*db, kSchema));
  auto meta = ReadMeta(*db);
  if (!meta.ok()) return meta.status();
  if (meta->empty()) {
    AIRHUNT_RETURN_IF_ERROR(Exec(*db, "BEGIN IMMEDIATE"));
    Statement s(*db, "INSERT INTO meta (key, value) VALUES (?, ?)");
    if (!s.ok()) return SqlError(*db, "writing meta");
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"schema_version", std::to_string(kStoreSchemaVersion)},
             {"suite", identity.suite},
             {"suite_seed", std::to_string(identity.suite_seed)},
             {"suite_hash", identity.suite_hash},
             {"config_hash", identity.config_hash}}) {
      s.Text(1, k);
      s.Text(2, v);
      if (sqlite3_step(s.get()) != SQLITE_DONE) return SqlError(*db, "writing meta");
      sqlite3_reset(s.get());
    }
    AIRHUNT_RETURN_IF_ERROR(Exec(*db, "COMMIT"));
    return store;
  }
  if ((*meta)["schema_version"] != std::to_string(kStoreSchemaVersion)) {
    return InvalidArgument(fmt::format("results store '{}' has schema version {}, this airhunt writes {}", path,
                                       (*meta)["schema_version"], kStoreSchemaVersion));
  }
  StoreIdentity existing{(*meta)["suite"], std::stoull((*meta)["suite_seed"]), (*meta)["suite_hash"],
                         (*meta)["config_hash"]};
  if (!(existing == identity)) {
    return InvalidArgument(fmt::format("results directory '{}' holds {}; refusing to add {} (use another --out)", dir,
                                       Describe(existing), Describe(identity)));
  }
  return store;
}

Result<std::unique_ptr<Store>> Store::OpenExisting(const std::string& dir) {
  const std::string path = (fs::path(dir) / kStoreFileName).string();
  if (!fs::exists(path)) return NotFound(fmt::format("no results store in '{}' (expected '{}')", dir, path));
  auto db = OpenDb(path, false);
  if (!db.ok()) return db.status();
  std::unique_ptr<Store> store(new Store(dir, *db, {}));
  auto meta = ReadMeta(*db);
  if (!meta.ok()) return meta.status();
  if ((*meta)["schema_version"] != std::to_string(kStoreSchemaVersion)) {
    return InvalidArgument(fmt::format("results store '{}' has schema version '{}', this airhunt reads {}", path,
                                       (*meta)["schema_version"], kStoreSchemaVersion));
  }
  store->identity_ = {(*meta)["suite"], std::stoull((*meta)["suite_seed"]), (*meta)["suite_hash"],
                      (*meta)["config_hash"]};
  return store;
}

Result<bool> Store::Insert(const RunRecord& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement s(db_, R"sql(INSERT OR IGNORE INTO runs VALUES
      (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?))sql");
  if (!s.ok()) return SqlError(db_, "preparing insert");
  const sim::EpisodeMetrics& m = r.metrics;
  s.Text(1, r.key.episode_id);
  s.Text(2, r.key.method);
  s.Int(3, r.key.run);
  s.Text(4, r.family);
  s.Text(5, r.target_category);
  s.Text(6, std::to_string(r.run_seed));  // text: SQLite integers are signed 64-bit
  s.Text(7, r.version);
  s.Int(8, m.success ? 1 : 0);
  s.Int(9, m.oracle_success ? 1 : 0);
  s.Real(10, m.spl);
  s.Real(11, m.dtg_m);
  s.Real(12, m.ft_s);
  s.Real(13, m.path_length_m);
  s.Real(14, m.shortest_path_m);
  s.Real(15, m.min_distance_m);
  s.Text(16, sim::FailureReasonName(m.failure));
  s.Int(17, r.vlm_queries);
  s.Text(18, nlohmann::json(r.timings_ms).dump());
  s.Real(19, r.wall_s);
  s.Text(20, nlohmann::json(r.value_signal).dump());
  // Autocommit: the single statement is its own transaction, durable once step returns.
  if (sqlite3_step(s.get()) != SQLITE_DONE) return SqlError(db_, fmt::format("inserting run {}/{}/{}", r.key.episode_id, r.key.method, r.key.run));
  return sqlite3_changes(db_) == 1;
}

Result<std::set<RunKey>> Store::Keys() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement s(db_, "SELECT episode_id, method, run FROM runs");
  if (!s.ok()) return SqlError(db_, "reading keys");
  std::set<RunKey> keys;
  while (sqlite3_step(s.get()) == SQLITE_ROW) keys.insert({s.ColText(0), s.ColText(1), static_cast<int>(s.ColInt(2))});
  return keys;
}

Result<std::vector<RunRecord>> Store::ReadAll() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement s(db_, R"sql(SELECT episode_id, method, run, family, target_category, run_seed, version, success,
      oracle_success, spl, dtg_m, ft_s, path_length_m, shortest_path_m, min_distance_m, failure, vlm_queries,
      timings_ms, wall_s, value_signal FROM runs ORDER BY episode_id, method, run)sql");
  if (!s.ok()) return SqlError(db_, "reading runs");
  std::vector<RunRecord> rows;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    RunRecord r;
    r.key = {s.ColText(0), s.ColText(1), static_cast<int>(s.ColInt(2))};
    r.family = s.ColText(3);
    r.target_category = s.ColText(4);
    r.run_seed = std::stoull(s.ColText(5));
    r.version = s.ColText(6);
    r.metrics.success = s.ColInt(7) != 0;
    r.metrics.oracle_success = s.ColInt(8) != 0;
    r.metrics.spl = s.ColReal(9);
    r.metrics.dtg_m = s.ColReal(10);
    r.metrics.ft_s = s.ColReal(11);
    r.metrics.path_length_m = s.ColReal(12);
    r.metrics.shortest_path_m = s.ColReal(13);
    r.metrics.min_distance_m = s.ColReal(14);
    const auto failure = sim::FailureReasonFromName(s.ColText(15));
    if (!failure) return InvalidArgument(fmt::format("results store '{}': run {}/{}/{} has unknown failure '{}'", dir_,
                                                     r.key.episode_id, r.key.method, r.key.run, s.ColText(15)));
    r.metrics.failure = *failure;
    r.vlm_queries = static_cast<int>(s.ColInt(16));
    for (const auto& [column, into] : {std::pair{17, &r.timings_ms}, std::pair{19, &r.value_signal}}) {
      const auto parsed = nlohmann::json::parse(s.ColText(column), nullptr, false);
      if (parsed.is_object()) {
        for (const auto& [k, v] : parsed.items()) {
          if (v.is_number()) (*into)[k] = v.get<double>();
        }
      }
    }
    r.wall_s = s.ColReal(18);
    rows.push_back(std::move(r));
  }
  return rows;
}

Result<int> MergeStores(const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) return InvalidArgument("merge: no input directories");
  std::vector<std::unique_ptr<Store>> stores;
  for (const std::string& dir : inputs) {
    auto s = Store::OpenExisting(dir);
    if (!s.ok()) return s.status();
    if (!stores.empty() && !((*s)->identity() == stores.front()->identity())) {
      return InvalidArgument(fmt::format("merge: '{}' holds {} but '{}' holds {}", dir, Describe((*s)->identity()),
                                         inputs.front(), Describe(stores.front()->identity())));
    }
    stores.push_back(std::move(s).value());
  }
  auto target = Store::Open(out, stores.front()->identity());
  if (!target.ok()) return target.status();
  int added = 0;
  for (const auto& s : stores) {
    auto rows = s->ReadAll();
    if (!rows.ok()) return rows.status();
    for (const RunRecord& r : *rows) {
      auto inserted = (*target)->Insert(r);
      if (!inserted.ok()) return inserted.status();
      added += *inserted ? 1 : 0;
    }
  }
  return added;
}

}  // namespace airhunt::bench
