// Hot paths of the perception pathway at the default camera size (160 x 92): per frame the
// mission runs the detector, the object map and both keyframe offers; per query the simulated VLM.

#include <benchmark/benchmark.h>

#include <numeric>

#include "airhunt/map/camera.hpp"
#include "airhunt/perception/keyframes.hpp"
#include "airhunt/perception/object_map.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt {
namespace {

constexpr int kW = 160;
constexpr int kH = 92;

// A frame over grass with five 10 x 10 px objects (instances 1..5, category index 0..4) at 15 m
// and a fence strip; depth 15 m everywhere.
perception::CameraFrame Frame() {
  perception::CameraFrame f;
  f.camera = "front";
  f.intrinsics = map::PinholeCamera::FromFov(kW, kH, kPi / 2, kPi / 3);
  f.X_WC = map::CameraPoseLookingAlong(Vec3d(0, 0, 3), 0.0);
  f.depth_m.assign(f.PixelCount(), 15.0f);
  f.rgb.assign(3 * f.PixelCount(), 100);
  f.labels = perception::FrameLabels{std::vector<std::uint32_t>(f.PixelCount(), world::LabelOf(world::SurfaceClass::kGrass)),
                                     std::vector<std::uint32_t>(f.PixelCount(), 0)};
  for (int k = 0; k < 5; ++k) {
    for (int v = 50; v < 60; ++v) {
      for (int u = 10 + 30 * k; u < 20 + 30 * k; ++u) {
        f.labels->class_ids[f.Index(u, v)] = world::LabelOfCategory(k);
        f.labels->instance_ids[f.Index(u, v)] = static_cast<std::uint32_t>(k + 1);
      }
    }
  }
  for (int v = 70; v < 75; ++v) {
    for (int u = 0; u < kW; ++u) f.labels->class_ids[f.Index(u, v)] = world::LabelOf(world::SurfaceClass::kFence);
  }
  return f;
}

world::Scene Scene() {
  world::Scene s;
  for (int k = 0; k < 5; ++k) {
    world::SceneObject o;
    o.instance_id = static_cast<std::uint32_t>(k + 1);
    o.category = k;
    o.colour = "red";
    o.p_W = Vec3d(15, 0, 0);
    o.size_m = Vec3d(1.5, 1.5, 1.5);
    s.objects.push_back(o);
  }
  return s;
}

void BM_SimulatedDetector(benchmark::State& state) {
  const perception::CameraFrame frame = Frame();
  sim::SimulatedDetector detector(Scene(), sim::SimulatedDetectorOptions{}, 1);
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(frame, {}));
}
BENCHMARK(BM_SimulatedDetector)->Unit(benchmark::kMicrosecond);

void BM_ObjectMapIntegrate(benchmark::State& state) {
  const perception::CameraFrame frame = Frame();
  sim::SimulatedDetectorOptions o;
  o.max_detection_probability = 1.0;
  o.min_visible_fraction = 0.0;
  o.full_visible_fraction = 0.0;
  sim::SimulatedDetector detector(Scene(), o, 1);
  const std::vector<perception::Detection> detections = *detector.Detect(frame, {});
  perception::ObjectMap map;
  // Existing objects elsewhere (the map after a long flight).
  for (int i = 0; i < state.range(0); ++i) {
    perception::CameraFrame elsewhere = frame;
    elsewhere.X_WC.translation() = Vec3d(100.0 + 10.0 * i, 0, 3);
    (void)map.Integrate(detections, elsewhere, static_cast<std::uint64_t>(i));
  }
  std::uint64_t id = 1000000;
  for (auto _ : state) benchmark::DoNotOptimize(map.Integrate(detections, frame, ++id));
  state.counters["detections"] = static_cast<double>(detections.size());
}
BENCHMARK(BM_ObjectMapIntegrate)->Arg(0)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_CoverageOffer(benchmark::State& state) {
  perception::CoverageKeyframeOptions o;
  o.capacity = 1000000;  // never fires: measures the overlap tests against `range` keyframes
  o.timeout_s = 1e9;
  perception::CoverageKeyframeSet set(o);
  const perception::CameraFrame frame = Frame();
  for (int k = 0; k < state.range(0); ++k) {
    map::VisibilitySet s;
    s.keys.resize(2500);
    std::iota(s.keys.begin(), s.keys.end(), static_cast<std::uint64_t>(k) * 5000);
    (void)set.Offer(static_cast<std::uint64_t>(k), frame, std::move(s));
  }
  map::VisibilitySet probe;
  probe.keys.resize(2500);
  std::iota(probe.keys.begin(), probe.keys.end(), std::uint64_t{1250});
  for (auto _ : state) benchmark::DoNotOptimize(set.Offer(0, frame, probe));
}
BENCHMARK(BM_CoverageOffer)->Arg(5)->Unit(benchmark::kMicrosecond);

void BM_SimulatedVlmTask1(benchmark::State& state) {
  Result<sim::AffinityTable> affinity = sim::LoadAffinityTableFile(std::string(AIRHUNT_SOURCE_DIR) + "/data/affinity/affinity.yaml");
  if (!affinity.ok()) {
    state.SkipWithError(affinity.status().ToString().c_str());
    return;
  }
  sim::SimulatedVlm vlm(sim::SimulatedVlmOptions{}, 1, sim::BuildAppearanceTable(Scene()), *affinity);
  reasoning::Task1Request request;
  request.instruction = "the red car on the road";
  for (std::uint64_t k = 0; k < 5; ++k) request.keyframes.push_back({k, 0.0, perception::ToVlmImage(Frame())});
  for (auto _ : state) benchmark::DoNotOptimize(vlm.Answer(request, 0.0, {}));
}
BENCHMARK(BM_SimulatedVlmTask1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace airhunt

BENCHMARK_MAIN();
