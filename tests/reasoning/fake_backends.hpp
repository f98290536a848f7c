#pragma once
// Scripted VLM back ends for dispatcher tests: one blocking (runs on the dispatcher's workers and
// waits at a gate the test opens), one simulated (answers at once with a scripted latency).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

#include "airhunt/reasoning/vlm_backend.hpp"

namespace airhunt::reasoning::testing {

// The reply text a well-behaved model would give: task 0 one category, task 1 the value
// (keyframe id mod 10) / 10 per image, task 2 the first candidate of the first image.
inline std::string CannedReply(const VlmRequest& request) {
  if (std::holds_alternative<Task0Request>(request)) return R"({"categories": ["tent"]})";
  if (const auto* r1 = std::get_if<Task1Request>(&request)) {
    std::string values;
    for (const Keyframe& k : r1->keyframes) {
      values += (values.empty() ? "" : ", ") + std::to_string(static_cast<double>(k.id % 10) / 10.0);
    }
    return "{\"values\": [" + values + "]}";
  }
  const auto& r2 = std::get<Task2Request>(request);
  return "{\"found\": true, \"image\": 1, \"object_id\": " + std::to_string(r2.keyframes[0].candidates[0].id) + "}";
}

class GatedBackend final : public VlmBackend {
 public:
  using Script = std::function<BackendReply(const VlmRequest&)>;
  explicit GatedBackend(bool open = false, Script script = nullptr) : open_(open), script_(std::move(script)) {}

  [[nodiscard]] std::string Name() const override { return "gated"; }
  [[nodiscard]] bool IsBlocking() const override { return true; }
  BackendReply Answer(const VlmRequest& request, double, std::stop_token stop) override {
    ++entered_;
    {
      std::unique_lock lock(mutex_);
      // Bounded wait: a test that forgets to open the gate fails instead of hanging.
      cv_.wait_for(lock, stop, std::chrono::seconds(30), [this] { return open_; });
    }
    ++calls_;
    if (stop.stop_requested()) return BackendReply{Unavailable("cancelled"), "", {}, std::nullopt};
    if (script_) return script_(request);
    BackendReply reply;
    reply.raw_text = CannedReply(request);
    reply.usage.attempts = 1;
    return reply;
  }

  void Open() {
    {
      std::lock_guard lock(mutex_);
      open_ = true;
    }
    cv_.notify_all();
  }
  [[nodiscard]] int entered() const { return entered_.load(); }
  [[nodiscard]] int calls() const { return calls_.load(); }

 private:
  std::mutex mutex_;
  std::condition_variable_any cv_;
  bool open_;
  Script script_;
  std::atomic<int> entered_{0};
  std::atomic<int> calls_{0};
};

class ScriptedSimBackend final : public VlmBackend {
 public:
  // `latency_s(call_index)` gives each answer's delay; `text(request, call_index)` its reply.
  std::function<double(int)> latency_s = [](int) { return 1.0; };
  std::function<BackendReply(const VlmRequest&, int)> reply = [](const VlmRequest& r, int) {
    BackendReply b;
    b.raw_text = CannedReply(r);
    return b;
  };

  [[nodiscard]] std::string Name() const override { return "scripted-sim"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  BackendReply Answer(const VlmRequest& request, double send_time_s, std::stop_token) override {
    const int index = calls_++;
    BackendReply b = reply(request, index);
    b.usage.attempts = 1;
    b.receive_time_s = send_time_s + latency_s(index);
    return b;
  }
  [[nodiscard]] int calls() const { return calls_; }

 private:
  int calls_ = 0;
};

}  // namespace airhunt::reasoning::testing
