#pragma once
/// @file
/// The VLM dispatcher (paper §IV-B, DESIGN.md §4): requests are asynchronous — Submit() returns a
/// ticket at once, and answers are collected later with Poll(), which never waits for a model.
/// Every accepted request counts against the episode's query budget (50 by default, §VI); a
/// request beyond it is refused with kBudgetExhausted. A query that fails for good (network,
/// invalid answer) is delivered as a failed answer and the caller carries on.
///
/// Threading: Submit, Poll, NextDeliveryTime, WaitForReady and log() belong to one owner thread
/// (the reasoning pathway). A blocking back end runs on the dispatcher's worker threads and its
/// results come back through an internal thread-safe queue. A simulated back end runs inline in
/// Submit, and its answer is held until Poll() is called with now_s >= its receive time, so a
/// sim-time executor stays deterministic.

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning {

/// Identifies one submitted request; ids start at 1 and grow by one per Submit().
struct Ticket {
  std::uint64_t id = 0;
  friend bool operator==(Ticket a, Ticket b) { return a.id == b.id; }
  friend bool operator<(Ticket a, Ticket b) { return a.id < b.id; }
};

enum class QueryStatus {
  kOk,               ///< the answer parsed and validated
  kFailed,           ///< the back end gave up (unreachable, timeout, HTTP error); see `error`
  kInvalidAnswer,    ///< the model replied, but not with a valid answer; see `error` and raw_text
  kBudgetExhausted,  ///< refused: the episode's query budget was used up (not sent, not counted)
};

/// "ok", "failed", "invalid_answer", "budget_exhausted".
[[nodiscard]] const char* QueryStatusName(QueryStatus status);

/// One delivered answer.
struct VlmAnswer {
  Ticket ticket;
  VlmTask task = VlmTask::kTask0;
  QueryStatus status = QueryStatus::kOk;
  Status error;                 ///< why, when status != kOk
  double send_time_s = 0.0;     ///< the now_s given to Submit()
  double receive_time_s = 0.0;  ///< when the answer was complete (clock or simulated)
  std::string raw_text;         ///< the model's reply as received
  VlmAnswerValue value;         ///< Task0Answer / Task1Answer / Task2Answer when ok
  CallUsage usage;

  [[nodiscard]] bool ok() const { return status == QueryStatus::kOk; }
  [[nodiscard]] const Task0Answer* task0() const { return std::get_if<Task0Answer>(&value); }
  [[nodiscard]] const Task1Answer* task1() const { return std::get_if<Task1Answer>(&value); }
  [[nodiscard]] const Task2Answer* task2() const { return std::get_if<Task2Answer>(&value); }
};

/// What the replay keeps of one query: the answer plus a summary of the request (instruction,
/// keyframe ids, K or candidate ids), without the images.
struct QueryLogRecord {
  VlmAnswer answer;
  nlohmann::json request_summary;
};

/// The parsed answer as JSON in the schema of answer_parser.hpp (0-based keyframe_index).
[[nodiscard]] nlohmann::json AnswerValueToJson(const VlmAnswerValue& value);
/// One log record as a JSON object (ticket, task, status, error, times, latency, usage, raw
/// text, parsed answer, request summary).
[[nodiscard]] nlohmann::json ToJson(const QueryLogRecord& record);

/// What went wrong with one failed query, counted per episode (result.json's VLM errors).
enum class VlmErrorKind {
  kTimeout,        ///< no complete reply in time (kTimeout)
  kConnection,     ///< refused, dropped or cancelled before any HTTP status
  kRateLimited,    ///< HTTP 429
  kServerError,    ///< HTTP 5xx
  kClientError,    ///< HTTP 4xx other than 429 (key, URL, model)
  kBadResponse,    ///< HTTP 2xx whose body was not a chat completion (non-JSON, no choices, too large)
  kInvalidAnswer,  ///< a chat completion whose text is not a valid answer (wrong shape, bad ids)
  kUnanswered,     ///< the episode ended with the query in flight (CloseUnanswered)
  kOther,          ///< anything else, e.g. an exception in the back end
};
inline constexpr int kVlmErrorKindCount = 9;

/// "timeout", "connection", "rate_limited", "server_error", "client_error", "bad_response",
/// "invalid_answer", "unanswered", "other".
[[nodiscard]] const char* VlmErrorKindName(VlmErrorKind kind);
/// The kind of a failed answer (answer.ok() must be false and not kBudgetExhausted).
[[nodiscard]] VlmErrorKind ErrorKindOf(const VlmAnswer& answer);

/// Failed queries of an episode by kind.
struct VlmErrorCounts {
  std::array<int, kVlmErrorKindCount> by_kind{};
  [[nodiscard]] int total() const;
  [[nodiscard]] int operator[](VlmErrorKind kind) const { return by_kind[static_cast<std::size_t>(kind)]; }
};
/// {"timeout": n, ...} with every kind, plus "total".
[[nodiscard]] nlohmann::json ToJson(const VlmErrorCounts& counts);

/// Dispatcher settings. The paper fixes the budget at 50 queries per task episode; the worker
/// count is ours: two requests in flight let Task 1 and Task 2 overlap without flooding a rate-
/// limited API.
///
/// Back-off (ours; issue 23): after a query fails (the back end gave up after its own retries,
/// or the model's reply was not a valid answer), the next request is sent only after a wait that
/// doubles with every further failure in a row, from failure_backoff_s up to
/// max_failure_backoff_s; one good answer resets it. Without it a server answering every
/// request in the wrong shape used the 50-query budget in 24 s. Every accepted request still
/// counts against the budget (as the paper counts queries), so a dead server costs at most
/// ~5 + (episode time / max_failure_backoff_s) queries.
struct DispatcherOptions {
  int query_budget = 50;   ///< accepted requests per episode; >= 0
  int worker_threads = 2;  ///< threads for blocking back ends, [1, 64]
  double failure_backoff_s = 2.0;       ///< wait after the first failure in a row, [0, 600]
  double max_failure_backoff_s = 60.0;  ///< cap on that wait, [failure_backoff_s, 3600]

  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, DispatcherOptions& o);

/// Owns a back end and hands its answers back asynchronously. Non-copyable.
class VlmDispatcher {
 public:
  /// `clock` stamps receive times of blocking back ends and is read on worker threads, so it
  /// must be thread-safe (SteadyClock); now_s arguments must come from the same time base.
  /// Throws std::invalid_argument when options.Validate() fails or backend is null.
  VlmDispatcher(std::unique_ptr<VlmBackend> backend, const Clock& clock, DispatcherOptions options);
  /// Stops the workers (in-flight HTTP calls are cancelled) and drops undelivered answers.
  ~VlmDispatcher();
  VlmDispatcher(const VlmDispatcher&) = delete;
  VlmDispatcher& operator=(const VlmDispatcher&) = delete;

  /// Queues a request and returns at once. Throws std::invalid_argument when ValidateRequest()
  /// rejects it (a bug in the caller; such a request does not count). Beyond the budget the
  /// ticket's answer is kBudgetExhausted, delivered by the next Poll().
  Ticket Submit(VlmRequest request, double now_s);

  /// Answers ready by now_s, ordered by receive time then ticket. Never waits for a model.
  [[nodiscard]] std::vector<VlmAnswer> Poll(double now_s);

  /// Earliest receive time of an answer held for a later Poll() (simulated back ends and
  /// refusals); empty when none is held. Blocking back ends' answers are not predictable.
  [[nodiscard]] std::optional<double> NextDeliveryTime() const;

  /// Waits up to max_wait_s of real time until a blocking back end has finished an answer (for
  /// stop-and-infer modes). Returns true when such an answer waits for Poll(). Answers held for
  /// a simulated time are not waited for: see NextDeliveryTime().
  bool WaitForReady(double max_wait_s);

  [[nodiscard]] int queries_used() const { return queries_used_; }
  /// Failed queries delivered so far, by kind (CloseUnanswered's included).
  [[nodiscard]] const VlmErrorCounts& error_counts() const { return error_counts_; }
  /// Failures in a row (reset by a good answer) and the earliest time the next request is sent.
  [[nodiscard]] int consecutive_failures() const { return consecutive_failures_; }
  [[nodiscard]] double backoff_until_s() const { return backoff_until_s_; }
  [[nodiscard]] int queries_remaining() const { return options_.query_budget - queries_used_; }
  /// Submitted requests whose answers have not been delivered by Poll() yet.
  [[nodiscard]] int pending() const { return static_cast<int>(summaries_.size()); }
  /// Every delivered answer so far, in delivery order.
  [[nodiscard]] const std::vector<QueryLogRecord>& log() const { return log_; }
  /// When the episode ends with queries in flight: logs each of them as failed (kTimeout, "the
  /// episode ended before the answer arrived", received at now_s) so the log holds every query
  /// counted in queries_used(), and forgets them (an answer that arrives later is dropped).
  /// Returns how many were closed.
  int CloseUnanswered(double now_s);
  /// Moves the log out (a replay writer drains it as it goes); log() is empty afterwards.
  [[nodiscard]] std::vector<QueryLogRecord> TakeLog() { return std::exchange(log_, {}); }
  [[nodiscard]] const VlmBackend& backend() const { return *backend_; }
  [[nodiscard]] const DispatcherOptions& options() const { return options_; }

 private:
  struct Job {
    Ticket ticket;
    VlmRequest request;
    double send_time_s = 0.0;
    double not_before_s = 0.0;  // back-off: the worker waits until then (clock time)
  };
  void WorkerLoop(const std::stop_token& stop);
  VlmAnswer Complete(const Job& job, BackendReply reply, double receive_time_s) const;
  // The two above with every exception turned into a failed answer (none may leave a worker).
  static BackendReply AnswerCatching(VlmBackend& backend, const VlmRequest& request, double send_time_s,
                                     std::stop_token stop);
  VlmAnswer CompleteCatching(const Job& job, BackendReply reply, double receive_time_s) const;
  // Counts a delivered answer's outcome and moves the back-off.
  void RecordOutcome(const VlmAnswer& answer);

  std::unique_ptr<VlmBackend> backend_;
  const Clock* clock_;
  DispatcherOptions options_;

  // Owner-thread state.
  std::uint64_t next_ticket_ = 1;
  int queries_used_ = 0;
  std::vector<VlmAnswer> held_;                          // simulated answers and refusals
  struct Pending {
    VlmTask task = VlmTask::kTask0;
    double send_time_s = 0.0;
    nlohmann::json summary;
  };
  std::map<std::uint64_t, Pending> summaries_;           // pending tickets -> what was asked
  std::vector<QueryLogRecord> log_;
  VlmErrorCounts error_counts_;
  int consecutive_failures_ = 0;
  double backoff_until_s_ = 0.0;

  // Shared with the workers, guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable_any jobs_cv_;
  std::condition_variable ready_cv_;
  std::deque<Job> jobs_;
  std::vector<VlmAnswer> completed_;

  std::vector<std::jthread> workers_;  // last: joined before the state above is destroyed
};

}  // namespace airhunt::reasoning
