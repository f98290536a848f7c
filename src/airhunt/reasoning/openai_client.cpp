#include "airhunt/reasoning/openai_client.hpp"

#include <curl/curl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "airhunt/core/options.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/text.hpp"

namespace airhunt::reasoning {
namespace {

using nlohmann::json;

void EnsureCurlInitialised() {
  // curl_global_init must run once per process before threads use curl; a function-local
  // once_flag is the narrowest way to guarantee that without asking every caller to do it.
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

std::string Excerpt(const std::string& s) {
  constexpr std::size_t kMax = 200;
  std::string e = s.substr(0, kMax);
  for (char& c : e) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  // A reply is outside text: repaired here so no error message or log carries invalid UTF-8.
  return RepairUtf8(s.size() > kMax ? e + "..." : e);
}

// Sleeps unless `stop` is requested first; returns false when stopped.
bool SleepUnlessStopped(double seconds, const std::stop_token& stop) {
  std::mutex m;
  std::condition_variable_any cv;
  std::unique_lock lock(m);
  cv.wait_for(lock, stop, std::chrono::duration<double>(seconds), [] { return false; });
  return !stop.stop_requested();
}

struct Transfer {
  std::string body;
  std::size_t max_bytes = 0;
  bool truncated = false;
  double retry_after_s = 0.0;
  const std::stop_token* stop = nullptr;
};

std::size_t OnBody(char* data, std::size_t size, std::size_t count, void* user) {
  auto* t = static_cast<Transfer*>(user);
  const std::size_t n = size * count;
  if (t->body.size() + n > t->max_bytes) {
    t->truncated = true;
    return 0;  // aborts the transfer (CURLE_WRITE_ERROR)
  }
  t->body.append(data, n);
  return n;
}

std::size_t OnHeader(char* data, std::size_t size, std::size_t count, void* user) {
  auto* t = static_cast<Transfer*>(user);
  const std::size_t n = size * count;
  std::string line(data, n);
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.rfind("retry-after:", 0) == 0) {
    try {
      t->retry_after_s = std::max(0.0, std::stod(line.substr(12)));
    } catch (const std::exception&) {
      t->retry_after_s = 0.0;  // an HTTP date: ignore and use our own back-off
    }
  }
  return n;
}

int OnProgress(void* user, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
  const auto* t = static_cast<const Transfer*>(user);
  return t->stop->stop_requested() ? 1 : 0;
}

enum class Verdict { kSuccess, kRetry, kFail };

struct Attempt {
  Verdict verdict = Verdict::kFail;
  Status status;
  std::string body;
  long http_status = 0;
  double retry_after_s = 0.0;
};

}  // namespace

std::string OpenAiClientOptions::Validate() const {
  const auto bad = [](const char* field, const std::string& value, const char* rule) {
    return std::string(field) + " = " + value + ": " + rule;
  };
  if (base_url.rfind("http://", 0) != 0 && base_url.rfind("https://", 0) != 0) {
    return bad("base_url", "'" + base_url + "'", "must start with http:// or https://");
  }
  if (model.empty()) return bad("model", "''", "must not be empty");
  if (!(temperature >= 0.0 && temperature <= 2.0)) return bad("temperature", FormatValue(temperature), "must be in [0, 2]");
  if (max_tokens < 0) return bad("max_tokens", std::to_string(max_tokens), "must be >= 0");
  if (jpeg_quality < 1 || jpeg_quality > 100) {
    return bad("jpeg_quality", std::to_string(jpeg_quality), "must be in [1, 100]");
  }
  if (max_image_side_px < 0) return bad("max_image_side_px", std::to_string(max_image_side_px), "must be >= 0");
  if (!(connect_timeout_s > 0.0)) return bad("connect_timeout_s", FormatValue(connect_timeout_s), "must be > 0");
  if (!(request_timeout_s > 0.0)) return bad("request_timeout_s", FormatValue(request_timeout_s), "must be > 0");
  if (max_attempts < 1 || max_attempts > 20) {
    return bad("max_attempts", std::to_string(max_attempts), "must be in [1, 20]");
  }
  if (!(initial_backoff_s >= 0.0)) return bad("initial_backoff_s", FormatValue(initial_backoff_s), "must be >= 0");
  if (!(backoff_multiplier >= 1.0)) return bad("backoff_multiplier", FormatValue(backoff_multiplier), "must be >= 1");
  if (!(max_backoff_s >= initial_backoff_s)) {
    return bad("max_backoff_s", FormatValue(max_backoff_s), "must be >= initial_backoff_s");
  }
  if (max_response_bytes < 1024) {
    return bad("max_response_bytes", std::to_string(max_response_bytes), "must be >= 1024");
  }
  return "";
}

void VisitFields(FieldVisitor& v, OpenAiClientOptions& o) {
  v.Field("base_url", &o.base_url, "OpenAI-compatible API root, without /chat/completions");
  v.Field("model", &o.model, "model name, e.g. qwen-vl-max");
  v.Field("api_key_env", &o.api_key_env, "name of the environment variable holding the API key (read by the app)");
  v.Field("temperature", &o.temperature, "sampling temperature [0, 2]");
  v.Field("max_tokens", &o.max_tokens, "reply token cap; 0 = server default");
  v.Field("json_response_format", &o.json_response_format, "send response_format {type: json_object}");
  v.Enum("image_format", &o.image_format, {{"png", ImageFormat::kPng}, {"jpeg", ImageFormat::kJpeg}},
         "how images are encoded in the data URLs");
  v.Field("jpeg_quality", &o.jpeg_quality, "JPEG quality [1, 100]");
  v.Field("max_image_side_px", &o.max_image_side_px, "downscale images to fit this side [px]; 0 = never");
  v.Field("connect_timeout_s", &o.connect_timeout_s, "connection timeout per attempt [s]");
  v.Field("request_timeout_s", &o.request_timeout_s, "whole-transfer timeout per attempt [s]");
  v.Field("max_attempts", &o.max_attempts, "attempts per query, retries included");
  v.Field("initial_backoff_s", &o.initial_backoff_s, "wait before the second attempt [s]");
  v.Field("backoff_multiplier", &o.backoff_multiplier, "growth factor of successive waits");
  v.Field("max_backoff_s", &o.max_backoff_s, "cap on one wait [s]");
  v.Field("retry_on_timeout", &o.retry_on_timeout, "retry attempts that timed out");
  v.Field("max_response_bytes", &o.max_response_bytes, "cap on a reply body [bytes]");
}

Result<std::string> ExtractChatContent(const std::string& body, CallUsage* usage) {
  const json root = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object()) {
    return ParseError("response body is not a JSON object: '" + Excerpt(body) + "'");
  }
  if (usage != nullptr && root.contains("usage") && root["usage"].is_object()) {
    const json& u = root["usage"];
    const auto get = [&](const char* key) -> std::int64_t {
      return u.contains(key) && u[key].is_number_integer() ? u[key].get<std::int64_t>() : 0;
    };
    usage->prompt_tokens = get("prompt_tokens");
    usage->completion_tokens = get("completion_tokens");
    usage->total_tokens = get("total_tokens");
  }
  if (!root.contains("choices") || !root["choices"].is_array() || root["choices"].empty()) {
    return ParseError("response field 'choices': missing or empty in '" + Excerpt(body) + "'");
  }
  const json& choice = root["choices"][0];
  if (!choice.is_object() || !choice.contains("message") || !choice["message"].is_object()) {
    return ParseError("response field 'choices[0].message': missing");
  }
  const json& message = choice["message"];
  if (!message.contains("content")) return ParseError("response field 'choices[0].message.content': missing");
  const json& content = message["content"];
  if (content.is_string()) return content.get<std::string>();
  if (content.is_array()) {
    std::string text;
    for (const json& part : content) {
      if (part.is_object() && part.contains("text") && part["text"].is_string()) text += part["text"].get<std::string>();
    }
    return text;
  }
  return ParseError("response field 'choices[0].message.content': expected text, got " + content.dump());
}

OpenAiCompatibleVlm::OpenAiCompatibleVlm(OpenAiClientOptions options, PromptSet prompts, std::string api_key,
                                         const Clock& clock)
    : options_(std::move(options)), prompts_(std::move(prompts)), api_key_(std::move(api_key)), clock_(&clock) {
  if (const std::string why = options_.Validate(); !why.empty()) {
    throw std::invalid_argument("OpenAiClientOptions: " + why);
  }
  EnsureCurlInitialised();
}

std::string OpenAiCompatibleVlm::Name() const { return "openai:" + options_.model + "@" + options_.base_url; }

std::string OpenAiCompatibleVlm::Endpoint() const {
  std::string base = options_.base_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  return base + "/chat/completions";
}

Result<json> OpenAiCompatibleVlm::BuildRequestBody(const VlmRequest& request) const {
  AIRHUNT_RETURN_IF_ERROR(ValidateRequest(request));
  const std::string text = RenderUserPrompt(prompts_, request);
  json user;
  user["role"] = "user";

  std::vector<const Image*> images;
  if (const auto* r1 = std::get_if<Task1Request>(&request)) {
    for (const Keyframe& k : r1->keyframes) images.push_back(&k.image);
  } else if (const auto* r2 = std::get_if<Task2Request>(&request)) {
    for (const TaskKeyframe& k : r2->keyframes) images.push_back(&k.keyframe.image);
  }
  if (images.empty()) {
    user["content"] = text;
  } else {
    json parts = json::array();
    parts.push_back({{"type", "text"}, {"text", text}});
    for (std::size_t i = 0; i < images.size(); ++i) {
      // A label before each image lets the model refer to "Image i" as the prompt does.
      parts.push_back({{"type", "text"}, {"text", "Image " + std::to_string(i + 1) + ":"}});
      Result<std::string> url =
          options_.max_image_side_px > 0
              ? ImageDataUrl(DownscaleToFit(*images[i], options_.max_image_side_px), options_.image_format,
                             options_.jpeg_quality)
              : ImageDataUrl(*images[i], options_.image_format, options_.jpeg_quality);
      if (!url.ok()) return url.status().WithContext("image " + std::to_string(i + 1));
      parts.push_back({{"type", "image_url"}, {"image_url", {{"url", std::move(url).value()}}}});
    }
    user["content"] = std::move(parts);
  }
  json body;
  body["model"] = options_.model;
  body["messages"] = json::array({json{{"role", "system"}, {"content", prompts_.system.Render({})}}, user});
  body["temperature"] = options_.temperature;
  if (options_.max_tokens > 0) body["max_tokens"] = options_.max_tokens;
  if (options_.json_response_format) body["response_format"] = {{"type", "json_object"}};
  body["stream"] = false;
  return body;
}

BackendReply OpenAiCompatibleVlm::Answer(const VlmRequest& request, double /*send_time_s*/, std::stop_token stop) {
  BackendReply reply;
  const double start_s = clock_->NowSeconds();
  Result<json> body = BuildRequestBody(request);
  if (!body.ok()) {
    reply.status = body.status();
    return reply;
  }
  const std::string payload = body->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  reply.usage.request_bytes = payload.size();
  const std::string url = Endpoint();
  const std::string where = "POST " + url;

  Attempt last;
  for (int attempt = 1; attempt <= options_.max_attempts; ++attempt) {
    if (stop.stop_requested()) {
      last = {Verdict::kFail, Unavailable("cancelled"), "", last.http_status, 0.0};
      break;
    }
    reply.usage.attempts = attempt;
    Transfer transfer;
    transfer.max_bytes = static_cast<std::size_t>(options_.max_response_bytes);
    transfer.stop = &stop;

    CURL* curl = curl_easy_init();
    if (curl == nullptr) {
      last = {Verdict::kFail, Internal("curl_easy_init failed"), "", 0, 0.0};
      break;
    }
    curl_slist* headers = nullptr;
    headers = curl_slist_append(headers, "Content-Type: application/json");
    headers = curl_slist_append(headers, "Accept: application/json");
    const std::string auth = "Authorization: Bearer " + api_key_;
    if (!api_key_.empty()) headers = curl_slist_append(headers, auth.c_str());
    curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(curl, CURLOPT_POST, 1L);
    curl_easy_setopt(curl, CURLOPT_POSTFIELDS, payload.data());
    curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(payload.size()));
    curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);  // signals and threads do not mix
    curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(std::ceil(options_.connect_timeout_s * 1000)));
    curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(std::ceil(options_.request_timeout_s * 1000)));
    curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, OnBody);
    curl_easy_setopt(curl, CURLOPT_WRITEDATA, &transfer);
    curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, OnHeader);
    curl_easy_setopt(curl, CURLOPT_HEADERDATA, &transfer);
    curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, OnProgress);
    curl_easy_setopt(curl, CURLOPT_XFERINFODATA, &transfer);
    curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
    curl_easy_setopt(curl, CURLOPT_USERAGENT, "airhunt-vlm/0.1");
    // Proxies from the environment would send loopback servers elsewhere; the URL is explicit.
    curl_easy_setopt(curl, CURLOPT_NOPROXY, "127.0.0.1,localhost,::1");

    const CURLcode code = curl_easy_perform(curl);
    long http = 0;
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &http);
    curl_slist_free_all(headers);
    curl_easy_cleanup(curl);

    last = Attempt{};
    last.http_status = http;
    last.body = std::move(transfer.body);
    last.retry_after_s = transfer.retry_after_s;
    const std::string attempt_text = " (attempt " + std::to_string(attempt) + " of " +
                                     std::to_string(options_.max_attempts) + ")";
    if (code != CURLE_OK) {
      const std::string what = curl_easy_strerror(code);
      switch (code) {
        case CURLE_ABORTED_BY_CALLBACK:
          last.verdict = Verdict::kFail;
          last.status = Unavailable("cancelled");
          break;
        case CURLE_OPERATION_TIMEDOUT:
          last.verdict = options_.retry_on_timeout ? Verdict::kRetry : Verdict::kFail;
          last.status = Timeout(where + ": no complete reply within " + FormatValue(options_.request_timeout_s) +
                                " s (connect " + FormatValue(options_.connect_timeout_s) + " s)" + attempt_text);
          break;
        case CURLE_WRITE_ERROR:
          last.verdict = Verdict::kFail;
          last.status = transfer.truncated
                            ? ParseError(where + ": reply larger than max_response_bytes = " +
                                         std::to_string(options_.max_response_bytes))
                            : Unavailable(where + ": " + what + attempt_text);
          break;
        case CURLE_COULDNT_CONNECT:
        case CURLE_COULDNT_RESOLVE_HOST:
        case CURLE_GOT_NOTHING:
        case CURLE_RECV_ERROR:
        case CURLE_SEND_ERROR:
        case CURLE_PARTIAL_FILE:
        case CURLE_HTTP2:
        case CURLE_HTTP2_STREAM:
          last.verdict = Verdict::kRetry;
          last.status = Unavailable(where + ": " + what + attempt_text);
          break;
        default:
          last.verdict = Verdict::kFail;
          last.status = Unavailable(where + ": " + what);
          break;
      }
    } else if (http >= 200 && http < 300) {
      Result<std::string> content = ExtractChatContent(last.body, &reply.usage);
      if (content.ok()) {
        last.verdict = Verdict::kSuccess;
        reply.raw_text = std::move(content).value();
      } else {
        last.verdict = Verdict::kFail;
        last.status = content.status().WithContext(where);
        reply.raw_text = RepairUtf8(last.body);
      }
    } else if (http == 429 || http == 408 || http >= 500) {
      last.verdict = Verdict::kRetry;
      last.status = Unavailable(where + ": HTTP " + std::to_string(http) + attempt_text + ": " + Excerpt(last.body));
    } else {
      last.verdict = Verdict::kFail;
      std::string hint;
      if (http == 401 || http == 403) {
        hint = " (check the API key in the environment variable '" + options_.api_key_env + "')";
      } else if (http == 404) {
        hint = " (check base_url '" + options_.base_url + "' and model '" + options_.model + "')";
      }
      last.status = InvalidArgument(where + ": HTTP " + std::to_string(http) + hint + ": " + Excerpt(last.body));
    }
    if (last.verdict != Verdict::kRetry) break;
    if (attempt == options_.max_attempts) {
      last.status = Status(last.status.code(), last.status.message() + "; giving up after " +
                                                   std::to_string(attempt) + (attempt == 1 ? " attempt" : " attempts"));
      break;
    }
    double wait_s = std::min(options_.max_backoff_s,
                             options_.initial_backoff_s * std::pow(options_.backoff_multiplier, attempt - 1));
    if (last.retry_after_s > 0.0) wait_s = std::max(wait_s, std::min(last.retry_after_s, options_.max_backoff_s));
    Logger().debug("vlm: {}; retrying in {:.2f} s", last.status.message(), wait_s);
    if (!SleepUnlessStopped(wait_s, stop)) {
      last.status = Unavailable("cancelled");
      break;
    }
  }
  reply.usage.http_status = static_cast<int>(last.http_status);
  reply.usage.latency_s = clock_->NowSeconds() - start_s;
  if (last.verdict != Verdict::kSuccess) reply.status = last.status;
  return reply;
}

}  // namespace airhunt::reasoning
