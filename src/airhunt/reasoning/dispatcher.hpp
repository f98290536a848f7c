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

/// Dispatcher settings. The paper fixes the budget at 50 queries per task episode; the worker
/// count is ours: two requests in flight let Task 1 and Task 2 overlap without flooding a rate-
/// limited API.
struct DispatcherOptions {
  int query_budget = 50;   ///< accepted requests per episode; >= 0
  int worker_threads = 2;  ///< threads for blocking back ends, [1, 64]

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
  };
  void WorkerLoop(const std::stop_token& stop);
  VlmAnswer Complete(const Job& job, BackendReply reply, double receive_time_s) const;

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

  // Shared with the workers, guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable_any jobs_cv_;
  std::condition_variable ready_cv_;
  std::deque<Job> jobs_;
  std::vector<VlmAnswer> completed_;

  std::vector<std::jthread> workers_;  // last: joined before the state above is destroyed
};

}  // namespace airhunt::reasoning
