#pragma once
/// @file
/// A VLM back end for any OpenAI-compatible chat-completions endpoint: DashScope's compatible
/// mode for Qwen-VL (base_url https://dashscope.aliyuncs.com/compatible-mode/v1, model
/// qwen-vl-max), vLLM (http://HOST:8000/v1), Ollama (http://localhost:11434/v1), OpenAI.
///
/// One query = one POST to `{base_url}/chat/completions` with a system message and a user message
/// holding the rendered prompt and the keyframe images as base64 data URLs, asking for
/// `response_format: {"type": "json_object"}`. Retries with exponential back-off on 429, 408,
/// 5xx, refused or dropped connections (and timeouts unless disabled); never on other 4xx.
///
/// The API key: the library reads no environment variables (STYLE.md habit 1). Options name the
/// variable (`api_key_env`); the application reads it and passes the key to the constructor.

#include <memory>
#include <stop_token>
#include <string>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/reasoning/image_codec.hpp"
#include "airhunt/reasoning/prompt_template.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"

namespace airhunt::reasoning {

/// Settings of the HTTP client. The paper does not give these; the defaults are ours: a
/// deterministic temperature, JPEG images (for camera or rendered frames usually several times
/// smaller than PNG, so uploads take less of the latency budget; not for flat synthetic images),
/// and attempts/timeouts that bound one query to about a minute and a half.
struct OpenAiClientOptions {
  std::string base_url = "https://dashscope.aliyuncs.com/compatible-mode/v1";  ///< without /chat/completions
  std::string model = "qwen-vl-max";
  std::string api_key_env = "DASHSCOPE_API_KEY";  ///< NAME of the variable the app reads; may be ""
  double temperature = 0.0;
  int max_tokens = 512;                ///< 0 = let the server decide
  bool json_response_format = true;    ///< send response_format json_object (off for servers that reject it)
  ImageFormat image_format = ImageFormat::kJpeg;
  int jpeg_quality = 85;               ///< [1, 100]
  int max_image_side_px = 1024;        ///< images are box-downscaled to fit; 0 = send as they are
  double connect_timeout_s = 5.0;      ///< per attempt
  double request_timeout_s = 30.0;     ///< per attempt, whole transfer
  int max_attempts = 3;                ///< >= 1; first try included
  double initial_backoff_s = 1.0;      ///< wait before the 2nd attempt
  double backoff_multiplier = 2.0;     ///< each further wait grows by this factor
  double max_backoff_s = 8.0;          ///< cap on one wait (a Retry-After header is honoured up to it)
  bool retry_on_timeout = true;        ///< a timed-out attempt is retried like a dropped connection
  int max_response_bytes = 4 << 20;    ///< a larger reply body is cut off and reported

  /// "" when valid, else the first bad field with its value.
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, OpenAiClientOptions& o);

/// OpenAI-compatible chat-completions client. Thread-safe: Answer() may run on several threads.
class OpenAiCompatibleVlm final : public VlmBackend {
 public:
  /// `api_key` is the value of the variable named by options.api_key_env (read by the caller);
  /// empty sends no Authorization header (local vLLM/Ollama). `clock` times each call and must
  /// be safe to read from several threads (SteadyClock). Throws std::invalid_argument when
  /// options.Validate() fails.
  OpenAiCompatibleVlm(OpenAiClientOptions options, PromptSet prompts, std::string api_key, const Clock& clock);

  [[nodiscard]] std::string Name() const override;
  [[nodiscard]] bool IsBlocking() const override { return true; }
  BackendReply Answer(const VlmRequest& request, double send_time_s, std::stop_token stop) override;

  /// The JSON body that Answer() POSTs (for tests and dry runs); errors for invalid requests.
  [[nodiscard]] Result<nlohmann::json> BuildRequestBody(const VlmRequest& request) const;
  /// `{base_url}/chat/completions` without a doubled slash.
  [[nodiscard]] std::string Endpoint() const;
  [[nodiscard]] const OpenAiClientOptions& options() const { return options_; }

 private:
  OpenAiClientOptions options_;
  PromptSet prompts_;
  std::string api_key_;
  const Clock* clock_;
};

/// The assistant text of a chat-completions response body (`choices[0].message.content`, a
/// string or a list of text parts), with token usage copied into `*usage` when reported.
Result<std::string> ExtractChatContent(const std::string& body, CallUsage* usage);

}  // namespace airhunt::reasoning
