// The ground truth of detections stays on the harness side: ids go to the mission, instances
// to the harness's table and observer.
#include "airhunt/harness/ground_truth_detector.hpp"

#include <gtest/gtest.h>

#include "airhunt/map/camera.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt::harness {
namespace {

constexpr std::uint32_t kTentId = 5;

world::Scene TentScene() {
  world::Scene scene;
  world::SceneObject tent;
  tent.instance_id = kTentId;
  tent.category = *world::CategoryFromName("tent");
  tent.p_W = Vec3d(10, 0, 0);
  tent.size_m = Vec3d(1, 1, 1);
  tent.surface = world::SurfaceClass::kBeach;
  scene.objects.push_back(tent);
  return scene;
}

// A frame in which the tent covers 10 x 10 pixels, 10 m ahead.
perception::CameraFrame TentFrame() {
  perception::CameraFrame f;
  f.camera = "front";
  f.intrinsics.width = 40;
  f.intrinsics.height = 30;
  f.intrinsics.fx = f.intrinsics.fy = 100.0;
  f.intrinsics.cx = 20.0;
  f.intrinsics.cy = 15.0;
  f.X_WC = map::CameraPoseLookingAlong(Vec3d(0, 0, 0.5), 0.0);
  f.depth_m.assign(f.PixelCount(), 10.0f);
  f.rgb.assign(3 * f.PixelCount(), 90);
  f.labels = perception::FrameLabels{std::vector<std::uint32_t>(f.PixelCount(), world::LabelOf(world::SurfaceClass::kGrass)),
                                     std::vector<std::uint32_t>(f.PixelCount(), 0)};
  for (int v = 10; v < 20; ++v) {
    for (int u = 15; u < 25; ++u) {
      f.labels->class_ids[f.Index(u, v)] = world::LabelOfCategory(*world::CategoryFromName("tent"));
      f.labels->instance_ids[f.Index(u, v)] = kTentId;
    }
  }
  return f;
}

class RecordingObserver final : public EpisodeObserver {
 public:
  void OnDetections(const perception::CameraFrame&, std::span<const perception::Detection> detections,
                    std::span<const std::uint32_t> instance_ids) override {
    seen += static_cast<int>(detections.size());
    instances.assign(instance_ids.begin(), instance_ids.end());
  }
  int seen = 0;
  std::vector<std::uint32_t> instances;
};

TEST(GroundTruthDetectorTest, DetectionsCarryIdsAndTheTableMapsThemToInstances) {
  sim::SimulatedDetectorOptions o;
  o.max_detection_probability = 1.0;
  o.lookalike_rate = o.surface_confusion_rate = o.hallucination_rate = 0.0;
  o.reference_width_px = 0;
  sim::SimulatedDetector inner(TentScene(), o, 1);
  RecordingObserver observer;
  GroundTruthDetector dut(&inner, &observer);
  Result<std::vector<perception::Detection>> first = dut.Detect(TentFrame(), {});
  Result<std::vector<perception::Detection>> second = dut.Detect(TentFrame(), {});
  ASSERT_TRUE(first.ok() && second.ok());
  ASSERT_EQ(first->size(), 1u);
  ASSERT_EQ(second->size(), 1u);
  EXPECT_NE((*first)[0].detection_id, 0u);
  EXPECT_NE((*first)[0].detection_id, (*second)[0].detection_id) << "ids are unique within a run";
  EXPECT_EQ(dut.InstanceOf((*first)[0].detection_id), kTentId);
  EXPECT_EQ(dut.InstanceOf(0), 0u);
  EXPECT_EQ(dut.InstanceOf(12345), 0u);
  EXPECT_EQ(observer.seen, 2);
  EXPECT_EQ(observer.instances, std::vector<std::uint32_t>{kTentId});
}

}  // namespace
}  // namespace airhunt::harness
