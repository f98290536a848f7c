#pragma once
/// @file
/// The interface the VLM dispatcher drives. Two kinds of back end fit it:
///  - blocking (an HTTP client such as OpenAiCompatibleVlm): Answer() takes seconds; the
///    dispatcher calls it on its worker threads and stamps the receive time from its clock;
///  - simulated (SimulatedVlm, later): Answer() returns at once on the submitting thread, in
///    submission order, with the simulated receive time (send time + a drawn latency) filled in.
/// Back ends return the model's raw reply text; the dispatcher parses and validates it, so every
/// back end is held to the same answer schema (answer_parser.hpp).

#include <cstdint>
#include <optional>
#include <stop_token>
#include <string>

#include "airhunt/core/status.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning {

/// What one query cost. Token counts are 0 when the server did not report them.
struct CallUsage {
  int attempts = 0;                  ///< HTTP attempts made (retries included); 1 for simulated
  int http_status = 0;               ///< status of the last HTTP response; 0 when none was received
  std::int64_t prompt_tokens = 0;
  std::int64_t completion_tokens = 0;
  std::int64_t total_tokens = 0;
  double latency_s = 0.0;            ///< time spent answering, retries and back-off included
  std::size_t request_bytes = 0;     ///< size of the last request body sent
};

/// A back end's reply to one request.
struct BackendReply {
  /// Ok when raw_text holds the model's reply. Otherwise why it failed for good (after retries):
  /// kUnavailable (refused, dropped, 429/5xx), kTimeout, kInvalidArgument (400, 401, 403, 404),
  /// kParseError (the HTTP body was not a chat completion).
  Status status;
  std::string raw_text;  ///< the assistant message content (also kept when the body was odd)
  CallUsage usage;
  /// Simulated back ends: when the answer reaches the caller (>= send time). Blocking back ends
  /// leave it empty; the dispatcher uses its clock.
  std::optional<double> receive_time_s;
};

/// A vision-language model that can answer Task 0/1/2 requests.
class VlmBackend {
 public:
  virtual ~VlmBackend() = default;

  /// Short name for logs, e.g. "openai:qwen-vl-max@https://dashscope.aliyuncs.com/compatible-mode/v1".
  [[nodiscard]] virtual std::string Name() const = 0;

  /// True when Answer() blocks (network). Such a back end must accept concurrent Answer() calls
  /// from several worker threads. False for back ends that answer at once with receive_time_s.
  [[nodiscard]] virtual bool IsBlocking() const = 0;

  /// Answers a request that ValidateRequest() accepted. Never throws for expected failures; a
  /// blocking back end gives up promptly (kUnavailable "cancelled") once `stop` is requested.
  virtual BackendReply Answer(const VlmRequest& request, double send_time_s, std::stop_token stop) = 0;
};

}  // namespace airhunt::reasoning
