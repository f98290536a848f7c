// Real time with a VLM that takes 5 s per answer: the planning pathway must keep ticking at its
// rate (gap <= 150 ms) while both answers are in flight on the dispatcher's worker threads.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "airhunt/mission/executor.hpp"
#include "airhunt/reasoning/dispatcher.hpp"

namespace airhunt::mission {
namespace {

class SlowVlm final : public reasoning::VlmBackend {
 public:
  [[nodiscard]] std::string Name() const override { return "slow-fake"; }
  [[nodiscard]] bool IsBlocking() const override { return true; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest&, double, std::stop_token stop) override {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < end) {
      if (stop.stop_requested()) return {Unavailable("cancelled"), "", {}, std::nullopt};
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    reasoning::BackendReply r;
    r.raw_text = R"({"values": [0.5]})";
    r.usage.attempts = 1;
    return r;
  }
};

reasoning::Task1Request OneKeyframe() {
  reasoning::Task1Request t;
  t.instruction = "the tent on the beach";
  reasoning::Keyframe k;
  k.id = 1;
  k.image.width = 2;
  k.image.height = 2;
  k.image.rgb.assign(12, 100);
  t.keyframes.push_back(k);
  return t;
}

TEST(RealTimeExecutor, PlanningTicksKeepTheirRateWhileSlowAnswersAreInFlight) {
  RealTimeExecutor dut;
  dut.set_record_fire_times(true);
  reasoning::DispatcherOptions options;
  options.worker_threads = 2;
  reasoning::VlmDispatcher dispatcher(std::make_unique<SlowVlm>(), dut.clock(), options);
  int answers = 0;
  int ticks_while_pending = 0;
  bool submitted = false;
  volatile double sink = 0.0;
  const int planning = dut.AddPeriodic("planning", 0.1, 0.0, [&](double now) {
    if (!submitted) {
      dispatcher.Submit(OneKeyframe(), now);
      dispatcher.Submit(OneKeyframe(), now);
      submitted = true;
    }
    answers += static_cast<int>(dispatcher.Poll(now).size());
    if (dispatcher.pending() > 0) ++ticks_while_pending;
    for (int i = 0; i < 20000; ++i) sink = sink + i * 1e-9;  // a little planning work
  });
  dut.Run([&] { return answers >= 2; }, 8.0);
  ASSERT_EQ(answers, 2) << "both 5 s answers arrive within 8 s";
  const std::vector<double>& t = dut.FireTimes(planning);
  ASSERT_GE(t.size(), 45u);
  double worst = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) worst = std::max(worst, t[i] - t[i - 1]);
  EXPECT_LE(worst, 0.150) << "largest gap between planning ticks";
  EXPECT_GE(ticks_while_pending, 45) << "the pathway kept ticking while the VLM worked";
}

}  // namespace
}  // namespace airhunt::mission
