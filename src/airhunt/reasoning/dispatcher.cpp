#include "airhunt/reasoning/dispatcher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "airhunt/core/logging.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/text.hpp"
#include "airhunt/reasoning/answer_parser.hpp"

namespace airhunt::reasoning {
namespace {

using nlohmann::json;

json SummariseRequest(const VlmRequest& request) {
  json s;
  s["task"] = VlmTaskName(TaskOf(request));
  s["instruction"] = InstructionOf(request);
  if (const auto* r0 = std::get_if<Task0Request>(&request)) {
    s["k"] = r0->k;
  } else if (const auto* r1 = std::get_if<Task1Request>(&request)) {
    json ids = json::array();
    for (const Keyframe& k : r1->keyframes) ids.push_back(k.id);
    s["keyframe_ids"] = std::move(ids);
  } else if (const auto* r2 = std::get_if<Task2Request>(&request)) {
    json ids = json::array();
    json candidates = json::array();
    for (const TaskKeyframe& k : r2->keyframes) {
      ids.push_back(k.keyframe.id);
      json per = json::array();
      for (const CandidateObject& c : k.candidates) per.push_back({{"id", c.id}, {"category", c.category}});
      candidates.push_back(std::move(per));
    }
    s["keyframe_ids"] = std::move(ids);
    s["candidates"] = std::move(candidates);
  }
  return s;
}

bool DeliveredBefore(const VlmAnswer& a, const VlmAnswer& b) {
  if (a.receive_time_s != b.receive_time_s) return a.receive_time_s < b.receive_time_s;
  return a.ticket < b.ticket;
}

}  // namespace

const char* QueryStatusName(QueryStatus status) {
  switch (status) {
    case QueryStatus::kOk: return "ok";
    case QueryStatus::kFailed: return "failed";
    case QueryStatus::kInvalidAnswer: return "invalid_answer";
    case QueryStatus::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

const char* VlmErrorKindName(VlmErrorKind kind) {
  switch (kind) {
    case VlmErrorKind::kTimeout: return "timeout";
    case VlmErrorKind::kConnection: return "connection";
    case VlmErrorKind::kRateLimited: return "rate_limited";
    case VlmErrorKind::kServerError: return "server_error";
    case VlmErrorKind::kClientError: return "client_error";
    case VlmErrorKind::kBadResponse: return "bad_response";
    case VlmErrorKind::kInvalidAnswer: return "invalid_answer";
    case VlmErrorKind::kUnanswered: return "unanswered";
    case VlmErrorKind::kOther: return "other";
  }
  return "other";
}

VlmErrorKind ErrorKindOf(const VlmAnswer& answer) {
  if (answer.status == QueryStatus::kInvalidAnswer) return VlmErrorKind::kInvalidAnswer;
  const int http = answer.usage.http_status;
  switch (answer.error.code()) {
    case StatusCode::kTimeout: return VlmErrorKind::kTimeout;
    case StatusCode::kParseError: return VlmErrorKind::kBadResponse;
    case StatusCode::kUnavailable:
    case StatusCode::kInvalidArgument:
      if (http == 429) return VlmErrorKind::kRateLimited;
      if (http >= 500) return VlmErrorKind::kServerError;
      if (http >= 400) return VlmErrorKind::kClientError;
      if (http >= 200 && http < 300) return VlmErrorKind::kBadResponse;
      return answer.error.code() == StatusCode::kUnavailable ? VlmErrorKind::kConnection : VlmErrorKind::kOther;
    default: return VlmErrorKind::kOther;
  }
}

int VlmErrorCounts::total() const {
  int n = 0;
  for (const int c : by_kind) n += c;
  return n;
}

json ToJson(const VlmErrorCounts& counts) {
  json j = json::object();
  for (int k = 0; k < kVlmErrorKindCount; ++k) {
    j[VlmErrorKindName(static_cast<VlmErrorKind>(k))] = counts.by_kind[static_cast<std::size_t>(k)];
  }
  j["total"] = counts.total();
  return j;
}

json AnswerValueToJson(const VlmAnswerValue& value) {
  if (const auto* a0 = std::get_if<Task0Answer>(&value)) return {{"categories", a0->categories}};
  if (const auto* a1 = std::get_if<Task1Answer>(&value)) return {{"values", a1->values}};
  if (const auto* a2 = std::get_if<Task2Answer>(&value)) {
    json j = {{"found", a2->found}, {"reason", a2->reason}};
    if (a2->found) {
      j["keyframe_index"] = a2->keyframe_index;
      j["object_id"] = a2->object_id;
    }
    return j;
  }
  return nullptr;
}

json ToJson(const QueryLogRecord& record) {
  const VlmAnswer& a = record.answer;
  json j;
  j["ticket"] = a.ticket.id;
  j["task"] = VlmTaskName(a.task);
  j["status"] = QueryStatusName(a.status);
  j["error"] = a.error.ok() ? "" : a.error.ToString();
  j["send_time_s"] = a.send_time_s;
  j["receive_time_s"] = a.receive_time_s;
  j["latency_s"] = a.receive_time_s - a.send_time_s;
  j["usage"] = {{"attempts", a.usage.attempts},
                {"http_status", a.usage.http_status},
                {"prompt_tokens", a.usage.prompt_tokens},
                {"completion_tokens", a.usage.completion_tokens},
                {"total_tokens", a.usage.total_tokens},
                {"call_latency_s", a.usage.latency_s},
                {"request_bytes", a.usage.request_bytes}};
  j["raw_text"] = a.raw_text;
  j["answer"] = AnswerValueToJson(a.value);
  j["request"] = record.request_summary;
  return j;
}

std::string DispatcherOptions::Validate() const {
  if (query_budget < 0) return "query_budget = " + std::to_string(query_budget) + ": must be >= 0";
  if (worker_threads < 1 || worker_threads > 64) {
    return "worker_threads = " + std::to_string(worker_threads) + ": must be in [1, 64]";
  }
  if (!(failure_backoff_s >= 0.0 && failure_backoff_s <= 600.0)) {
    return airhunt::FieldError("failure_backoff_s", failure_backoff_s, "must be in [0, 600]");
  }
  if (!(max_failure_backoff_s >= failure_backoff_s && max_failure_backoff_s <= 3600.0)) {
    return airhunt::FieldError("max_failure_backoff_s", max_failure_backoff_s, "must be in [failure_backoff_s, 3600]");
  }
  return "";
}

void VisitFields(FieldVisitor& v, DispatcherOptions& o) {
  v.Field("query_budget", &o.query_budget, "VLM queries accepted per episode (paper: 50)");
  v.Field("worker_threads", &o.worker_threads, "threads running a blocking (HTTP) back end");
  v.Field("failure_backoff_s", &o.failure_backoff_s,
          "after a failed query the next is sent this much later, doubling per failure in a row [s]");
  v.Field("max_failure_backoff_s", &o.max_failure_backoff_s, "cap on that wait [s]");
}

VlmDispatcher::VlmDispatcher(std::unique_ptr<VlmBackend> backend, const Clock& clock, DispatcherOptions options)
    : backend_(std::move(backend)), clock_(&clock), options_(options) {
  if (!backend_) throw std::invalid_argument("VlmDispatcher: backend is null");
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("DispatcherOptions: " + why);
  }
  if (backend_->IsBlocking()) {
    workers_.reserve(static_cast<std::size_t>(options_.worker_threads));
    for (int i = 0; i < options_.worker_threads; ++i) {
      workers_.emplace_back([this](std::stop_token stop) { WorkerLoop(stop); });
    }
  }
}

VlmDispatcher::~VlmDispatcher() {
  for (std::jthread& w : workers_) w.request_stop();
  workers_.clear();  // joins; in-flight calls see the stop request and return promptly
}

Ticket VlmDispatcher::Submit(VlmRequest request, double now_s) {
  if (Status s = ValidateRequest(request); !s.ok()) throw std::invalid_argument(s.ToString());
  const Ticket ticket{next_ticket_++};
  summaries_[ticket.id] = Pending{TaskOf(request), now_s, SummariseRequest(request)};
  if (queries_used_ >= options_.query_budget) {
    VlmAnswer refused;
    refused.ticket = ticket;
    refused.task = TaskOf(request);
    refused.status = QueryStatus::kBudgetExhausted;
    refused.error = Status(StatusCode::kInfeasible, "query budget of " + std::to_string(options_.query_budget) +
                                                        " VLM queries is used up");
    refused.send_time_s = now_s;
    refused.receive_time_s = now_s;
    held_.push_back(std::move(refused));
    return ticket;
  }
  ++queries_used_;
  // After failures the request waits (DispatcherOptions): it is sent at start_s.
  const double start_s = std::max(now_s, backoff_until_s_);
  Job job{ticket, std::move(request), now_s, start_s};
  if (!backend_->IsBlocking()) {
    BackendReply reply = AnswerCatching(*backend_, job.request, start_s, std::stop_token{});
    const double receive_s = reply.receive_time_s.value_or(start_s);
    AIRHUNT_CHECK(receive_s >= start_s);  // a simulated answer cannot arrive before it was asked
    held_.push_back(CompleteCatching(job, std::move(reply), receive_s));
    return ticket;
  }
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  jobs_cv_.notify_one();
  return ticket;
}

std::vector<VlmAnswer> VlmDispatcher::Poll(double now_s) {
  std::vector<VlmAnswer> out;
  {
    std::lock_guard lock(mutex_);
    out.swap(completed_);
  }
  const auto due = std::stable_partition(held_.begin(), held_.end(),
                                         [now_s](const VlmAnswer& a) { return a.receive_time_s <= now_s; });
  std::move(held_.begin(), due, std::back_inserter(out));
  held_.erase(held_.begin(), due);
  std::sort(out.begin(), out.end(), DeliveredBefore);
  // An answer whose ticket CloseUnanswered() closed is dropped: it was logged as unanswered.
  std::erase_if(out, [&](const VlmAnswer& a) { return summaries_.find(a.ticket.id) == summaries_.end(); });
  for (const VlmAnswer& a : out) {
    RecordOutcome(a);
    const auto it = summaries_.find(a.ticket.id);
    log_.push_back(QueryLogRecord{a, std::move(it->second.summary)});
    summaries_.erase(it);
    if (!a.ok()) {
      Logger().warn("vlm {} ticket {}: {}: {}", VlmTaskName(a.task), a.ticket.id, QueryStatusName(a.status),
                    a.error.message());
    }
  }
  return out;
}

int VlmDispatcher::CloseUnanswered(double now_s) {
  for (auto& [id, p] : summaries_) {
    VlmAnswer a;
    a.ticket = Ticket{id};
    a.task = p.task;
    a.status = QueryStatus::kFailed;
    a.error = Status(StatusCode::kTimeout, "the episode ended before the answer arrived");
    a.send_time_s = p.send_time_s;
    a.receive_time_s = now_s;
    ++error_counts_.by_kind[static_cast<std::size_t>(VlmErrorKind::kUnanswered)];
    log_.push_back(QueryLogRecord{std::move(a), std::move(p.summary)});
  }
  const int closed = static_cast<int>(summaries_.size());
  summaries_.clear();
  held_.clear();
  return closed;
}

std::optional<double> VlmDispatcher::NextDeliveryTime() const {
  std::optional<double> next;
  for (const VlmAnswer& a : held_) {
    if (!next || a.receive_time_s < *next) next = a.receive_time_s;
  }
  return next;
}

bool VlmDispatcher::WaitForReady(double max_wait_s) {
  std::unique_lock lock(mutex_);
  ready_cv_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, max_wait_s)),
                     [this] { return !completed_.empty(); });
  return !completed_.empty();
}

void VlmDispatcher::WorkerLoop(const std::stop_token& stop) {
  while (true) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      if (!jobs_cv_.wait(lock, stop, [this] { return !jobs_.empty(); })) return;  // stop requested
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    if (const double wait_s = job.not_before_s - clock_->NowSeconds(); wait_s > 0.0) {
      // Back-off after failures; a stop request ends the wait at once.
      std::mutex m;
      std::condition_variable_any cv;
      std::unique_lock lock(m);
      cv.wait_for(lock, stop, std::chrono::duration<double>(wait_s), [] { return false; });
      if (stop.stop_requested()) return;
    }
    BackendReply reply = AnswerCatching(*backend_, job.request, job.send_time_s, stop);
    if (stop.stop_requested()) return;  // shutting down: nobody will poll this answer
    // Parsing runs here, off the owner thread; the receive time is when the reply was complete.
    VlmAnswer answer = CompleteCatching(job, std::move(reply), std::max(job.send_time_s, clock_->NowSeconds()));
    {
      std::lock_guard lock(mutex_);
      completed_.push_back(std::move(answer));
    }
    ready_cv_.notify_all();
  }
}

void VlmDispatcher::RecordOutcome(const VlmAnswer& answer) {
  if (answer.status == QueryStatus::kBudgetExhausted) return;
  if (answer.ok()) {
    consecutive_failures_ = 0;
    backoff_until_s_ = 0.0;
    return;
  }
  ++error_counts_.by_kind[static_cast<std::size_t>(ErrorKindOf(answer))];
  ++consecutive_failures_;
  const double wait_s = std::min(options_.max_failure_backoff_s,
                                 options_.failure_backoff_s * std::pow(2.0, std::min(consecutive_failures_ - 1, 30)));
  backoff_until_s_ = std::max(backoff_until_s_, answer.receive_time_s + wait_s);
}

BackendReply VlmDispatcher::AnswerCatching(VlmBackend& backend, const VlmRequest& request, double send_time_s,
                                           std::stop_token stop) {
  // No exception may leave a worker thread (std::terminate); one from a back end is a failed query.
  try {
    return backend.Answer(request, send_time_s, std::move(stop));
  } catch (const std::exception& e) {
    BackendReply reply;
    reply.status = Internal(std::string("VLM back end failed: ") + RepairUtf8(e.what()));
    return reply;
  } catch (...) {
    BackendReply reply;
    reply.status = Internal("VLM back end failed with an unknown exception");
    return reply;
  }
}

VlmAnswer VlmDispatcher::CompleteCatching(const Job& job, BackendReply reply, double receive_time_s) const {
  try {
    return Complete(job, std::move(reply), receive_time_s);
  } catch (const std::exception& e) {
    VlmAnswer a;
    a.ticket = job.ticket;
    a.task = TaskOf(job.request);
    a.send_time_s = job.send_time_s;
    a.receive_time_s = receive_time_s;
    a.status = QueryStatus::kInvalidAnswer;
    a.error = Internal(std::string("parsing the answer failed: ") + RepairUtf8(e.what()));
    return a;
  }
}

VlmAnswer VlmDispatcher::Complete(const Job& job, BackendReply reply, double receive_time_s) const {
  VlmAnswer a;
  a.ticket = job.ticket;
  a.task = TaskOf(job.request);
  a.send_time_s = job.send_time_s;
  a.receive_time_s = receive_time_s;
  a.usage = reply.usage;
  // Every back end's text is repaired here, where it enters: logs, events and replays are JSON.
  a.raw_text = RepairUtf8(reply.raw_text);
  if (!reply.status.ok()) {
    a.status = QueryStatus::kFailed;
    a.error = reply.status;
    return a;
  }
  Result<VlmAnswerValue> parsed = ParseAnswer(a.raw_text, job.request);
  if (!parsed.ok()) {
    a.status = QueryStatus::kInvalidAnswer;
    a.error = parsed.status();
    return a;
  }
  a.status = QueryStatus::kOk;
  a.value = std::move(parsed).value();
  return a;
}

}  // namespace airhunt::reasoning
