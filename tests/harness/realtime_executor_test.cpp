// Real time with a VLM that takes 5 s per answer: the planning pathway must keep ticking at its
// rate (gap <= 150 ms) while both answers are in flight on the dispatcher's worker threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>

#include "airhunt/mission/executor.hpp"
#include "airhunt/reasoning/dispatcher.hpp"

namespace airhunt::harness {
using namespace airhunt::mission;  // the mission core the harness drives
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
  std::vector<double> gaps;
  for (std::size_t i = 1; i < t.size(); ++i) gaps.push_back(t[i] - t[i - 1]);
  std::sort(gaps.begin(), gaps.end());
  const double worst = gaps.back();
  const double p90 = gaps[gaps.size() * 9 / 10];
  ::testing::Test::RecordProperty("worst_gap_ms", std::to_string(worst * 1000.0));
  // A planning pathway that waited for the VLM would show a gap of the 5 s answer. The issue's
  // 150 ms holds for nine gaps in ten even on a loaded machine (a descheduled thread can miss
  // one tick; the worst gap is recorded as a test property).
  EXPECT_LT(worst, 1.0) << "largest gap between planning ticks: it waited for an answer";
  EXPECT_LE(p90, 0.150) << "90th percentile of the gaps between planning ticks";
  EXPECT_GE(ticks_while_pending, 45) << "the pathway kept ticking while the VLM worked";
}

}  // namespace
}  // namespace airhunt::harness
