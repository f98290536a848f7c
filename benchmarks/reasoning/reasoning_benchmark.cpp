// Micro-benchmarks of the reasoning hot paths that run per VLM query: answer parsing, image
// encoding for upload, and the dispatcher's submit/poll overhead with an instant back end.
#include <benchmark/benchmark.h>

#include <string>

#include "airhunt/core/clock.hpp"
#include "airhunt/reasoning/answer_parser.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/image_codec.hpp"

namespace airhunt::reasoning {
namespace {

Image TestImage(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  // Smooth gradients plus texture: closer to a rendered outdoor frame than noise or a flat fill.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>((x / 3 + (y % 7) * 5) % 256);
      p[1] = static_cast<std::uint8_t>((y / 2 + (x % 5) * 3) % 256);
      p[2] = static_cast<std::uint8_t>(((x + y) / 4) % 256);
    }
  }
  return img;
}

Task1Request Task1WithKeyframes(int n) {
  Task1Request r;
  r.instruction = "find the tent on the beach";
  for (int i = 0; i < n; ++i) r.keyframes.push_back(Keyframe{static_cast<std::uint64_t>(i), 0.0, TestImage(4, 4)});
  return r;
}

std::string Task1Reply(int n) {
  std::string values;
  for (int i = 0; i < n; ++i) {
    values += (i ? ", " : "") + std::string("{\"image\": ") + std::to_string(i + 1) +
              ", \"value\": 0." + std::to_string(i % 10) + ", \"reason\": \"sandy shore next to the water\"}";
  }
  return "Here is my assessment of the images.\n```json\n{\"values\": [" + values + "]}\n```\nLet me know.";
}

void BM_ParseTask1Answer(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Task1Request request = Task1WithKeyframes(n);
  const std::string reply = Task1Reply(n);
  for (auto _ : state) {
    Result<Task1Answer> a = ParseTask1Answer(reply, request);
    benchmark::DoNotOptimize(a);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(reply.size()));
}
BENCHMARK(BM_ParseTask1Answer)->Arg(4)->Arg(16);

void BM_ImageDataUrl(benchmark::State& state) {
  const Image img = TestImage(640, 480);
  const ImageFormat format = state.range(0) == 0 ? ImageFormat::kPng : ImageFormat::kJpeg;
  std::size_t bytes = 0;
  for (auto _ : state) {
    Result<std::string> url = ImageDataUrl(img, format, 85);
    bytes = url->size();
    benchmark::DoNotOptimize(url);
  }
  state.SetLabel(std::string(format == ImageFormat::kPng ? "png" : "jpeg q85") + " 640x480, " +
                 std::to_string(bytes / 1024) + " KiB url");
}
BENCHMARK(BM_ImageDataUrl)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DownscaleToFit(benchmark::State& state) {
  const Image img = TestImage(1920, 1080);
  for (auto _ : state) {
    Image small = DownscaleToFit(img, 1024);
    benchmark::DoNotOptimize(small);
  }
}
BENCHMARK(BM_DownscaleToFit)->Unit(benchmark::kMillisecond);

// An instant simulated back end: isolates the dispatcher's own bookkeeping and parsing.
class InstantBackend final : public VlmBackend {
 public:
  [[nodiscard]] std::string Name() const override { return "instant"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  BackendReply Answer(const VlmRequest&, double send_time_s, std::stop_token) override {
    BackendReply b;
    b.raw_text = R"({"values": [0.1, 0.5, 0.9, 0.3]})";
    b.receive_time_s = send_time_s + 3.5;
    return b;
  }
};

void BM_DispatcherSubmitPoll(benchmark::State& state) {
  SimClock clock;
  DispatcherOptions options;
  options.query_budget = 1 << 30;
  VlmDispatcher dut(std::make_unique<InstantBackend>(), clock, options);
  const Task1Request request = Task1WithKeyframes(4);
  double t = 0.0;
  for (auto _ : state) {
    dut.Submit(request, t);
    t += 4.0;
    std::vector<VlmAnswer> answers = dut.Poll(t);
    benchmark::DoNotOptimize(answers);
    if (dut.log().size() >= 1024) benchmark::DoNotOptimize(dut.TakeLog());  // bound memory
  }
}
BENCHMARK(BM_DispatcherSubmitPoll);

}  // namespace
}  // namespace airhunt::reasoning

BENCHMARK_MAIN();
