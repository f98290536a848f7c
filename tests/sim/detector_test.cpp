#include "airhunt/sim/detector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/map/camera.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

using ::testing::HasSubstr;

constexpr std::uint32_t kTentId = 5;

// One 1 m cube-sized tent whose base centre is 10 m ahead of a camera at (0, 0, 0.5) looking
// along +x with f = 100 px: unoccluded it covers 1 m x 1 m x 100^2 / 10^2 = 100 pixels.
world::Scene TentScene() {
  world::Scene scene;
  world::SceneObject tent;
  tent.instance_id = kTentId;
  tent.category = *world::CategoryFromName("tent");
  tent.colour = "orange";
  tent.p_W = Vec3d(10, 0, 0);
  tent.size_m = Vec3d(1, 1, 1);
  tent.surface = world::SurfaceClass::kBeach;
  scene.objects.push_back(tent);
  return scene;
}

perception::CameraFrame GrassFrame(double t_s = 0.0) {
  perception::CameraFrame f;
  f.camera = "front";
  f.t_s = t_s;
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
  return f;
}

void Paint(perception::CameraFrame& f, int u0, int v0, int u1, int v1, std::uint32_t label, std::uint32_t instance) {
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      f.labels->class_ids[f.Index(u, v)] = label;
      f.labels->instance_ids[f.Index(u, v)] = instance;
    }
  }
}

perception::CameraFrame TentFrame(int visible_columns = 10) {
  perception::CameraFrame f = GrassFrame();
  Paint(f, 15, 10, 15 + visible_columns, 20, world::LabelOfCategory(*world::CategoryFromName("tent")), kTentId);
  return f;
}

// Detections by value (a range-for over *dut.Detect(...) would outlive the temporary Result).
std::vector<perception::Detection> DetectAll(SimulatedDetector& dut, const perception::CameraFrame& frame,
                                             std::span<const std::string> categories) {
  Result<std::vector<perception::Detection>> r = dut.Detect(frame, categories);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : std::vector<perception::Detection>{};
}

SimulatedDetectorOptions NoErrors() {
  SimulatedDetectorOptions o;
  o.max_detection_probability = 1.0;
  o.lookalike_rate = 0.0;
  o.surface_confusion_rate = 0.0;
  o.hallucination_rate = 0.0;
  o.reference_width_px = 0;  // the pixel counts in this file are the frame's own
  return o;
}

TEST(SimulatedDetectorTest, ProbabilityFallsWithDistanceAreaAndOcclusion) {
  const SimulatedDetector dut(TentScene(), SimulatedDetectorOptions{}, 1);
  const double best = dut.DetectionProbability(10.0, 200, 1.0);
  EXPECT_DOUBLE_EQ(best, 0.95);
  EXPECT_LT(dut.DetectionProbability(40.0, 200, 1.0), best);
  EXPECT_LT(dut.DetectionProbability(60.0, 200, 1.0), dut.DetectionProbability(40.0, 200, 1.0));
  EXPECT_EQ(dut.DetectionProbability(70.0, 200, 1.0), 0.0);
  EXPECT_LT(dut.DetectionProbability(10.0, 30, 1.0), best);
  EXPECT_EQ(dut.DetectionProbability(10.0, 5, 1.0), 0.0);
  EXPECT_LT(dut.DetectionProbability(10.0, 200, 0.4), best);
  EXPECT_EQ(dut.DetectionProbability(10.0, 200, 0.1), 0.0);
}

TEST(SimulatedDetectorTest, UnoccludedNearObjectIsDetectedWithItsMaskAndBaseScore) {
  SimulatedDetectorOptions o = NoErrors();
  o.score_noise_stddev = 0.0;
  SimulatedDetector dut(TentScene(), o, 1);
  const perception::CameraFrame frame = TentFrame();
  const Result<std::vector<perception::Detection>> r = dut.Detect(frame, {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 1u);
  const perception::Detection& d = r->front();
  EXPECT_EQ(d.category, "tent");
  EXPECT_EQ(d.mask.size(), 100u);
  EXPECT_EQ(d.box.x_min, 15.0);
  EXPECT_EQ(d.box.x_max, 25.0);
  EXPECT_EQ(d.box.y_min, 10.0);
  EXPECT_EQ(d.box.y_max, 20.0);
  EXPECT_DOUBLE_EQ(d.score, 0.85);
  EXPECT_EQ(d.camera, "front");
  std::vector<std::uint32_t> instances;
  SimulatedDetector again(TentScene(), NoErrors(), 7);
  ASSERT_TRUE(again.DetectWithInstances(TentFrame(), {}, &instances).ok());
  EXPECT_EQ(instances, std::vector<std::uint32_t>{kTentId}) << "the ground truth: the tent's instance";
}

TEST(SimulatedDetectorTest, HalfHiddenObjectIsDetectedAtTheRampRate) {
  SimulatedDetector dut(TentScene(), NoErrors(), 7);
  const perception::CameraFrame frame = TentFrame(5);  // 50 of its 100 pixels visible
  int hits = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) hits += static_cast<int>(dut.Detect(frame, {})->size());
  // g_area = (50 - 6) / (60 - 6), g_vis = (0.5 - 0.15) / (0.6 - 0.15).
  const double expected = (44.0 / 54.0) * (0.35 / 0.45);
  EXPECT_NEAR(static_cast<double>(hits) / n, expected, 0.035);
}

TEST(SimulatedDetectorTest, PixelThresholdsReferToTheReferenceCamera) {
  // The 40 px frame stands for an 80 px camera: every pixel counts (80 / 40)² = 4 times.
  SimulatedDetectorOptions o = NoErrors();
  o.reference_width_px = 80;
  SimulatedDetector dut(TentScene(), o, 7);
  const perception::CameraFrame frame = TentFrame(5);  // 50 px here = 200 reference px
  int hits = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) hits += static_cast<int>(dut.Detect(frame, {})->size());
  // g_area = 1 (200 >= 60), g_vis unchanged = (0.5 - 0.15) / (0.6 - 0.15).
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.35 / 0.45, 0.035);

  // A 2 px fence region is 8 reference px: above min_pixels = 6, so it can be confused now.
  o.surface_confusion_rate = 1.0;
  SimulatedDetector confusing(TentScene(), o, 13);
  perception::CameraFrame fence = GrassFrame();
  Paint(fence, 20, 3, 22, 4, world::LabelOf(world::SurfaceClass::kFence), 0);
  const std::vector<std::string> wanted{"bridge"};
  const Result<std::vector<perception::Detection>> r = confusing.Detect(fence, wanted);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ(r->front().mask.size(), 2u);
}

TEST(SimulatedDetectorTest, MostlyHiddenObjectIsNeverDetected) {
  SimulatedDetector dut(TentScene(), NoErrors(), 7);
  const perception::CameraFrame frame = TentFrame(1);  // 10 of 100 pixels
  for (int i = 0; i < 300; ++i) EXPECT_TRUE(dut.Detect(frame, {})->empty());
}

TEST(SimulatedDetectorTest, LookAlikeConfusionRateMatchesItsSetting) {
  SimulatedDetectorOptions o = NoErrors();
  o.lookalike_rate = 0.3;
  SimulatedDetector dut(TentScene(), o, 11);
  const perception::CameraFrame frame = TentFrame();
  int confused = 0, total = 0;
  for (int i = 0; i < 3000; ++i) {
    for (const perception::Detection& d : DetectAll(dut, frame, {})) {
      ++total;
      if (d.category == "beach_umbrella") ++confused;  // the tent's only catalogue look-alike
      else EXPECT_EQ(d.category, "tent");
    }
  }
  ASSERT_EQ(total, 3000);
  EXPECT_NEAR(static_cast<double>(confused) / total, 0.3, 0.035);
}

TEST(SimulatedDetectorTest, SurfaceLookAlikeRatesMatchTheirSetting) {
  SimulatedDetectorOptions o = NoErrors();
  o.surface_confusion_rate = 0.2;
  SimulatedDetector dut(TentScene(), o, 13);
  perception::CameraFrame frame = GrassFrame();
  Paint(frame, 0, 0, 20, 5, world::LabelOf(world::SurfaceClass::kFence), 0);
  Paint(frame, 0, 20, 10, 30, world::LabelOf(world::SurfaceClass::kDarkPatch), 0);
  Paint(frame, 30, 20, 40, 30, world::LabelOf(world::SurfaceClass::kStairs), 0);
  std::map<std::string, int> counts;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    for (const perception::Detection& d : DetectAll(dut, frame, {})) {
      ++counts[d.category];
    }
  }
  EXPECT_EQ(counts.size(), 3u);
  EXPECT_NEAR(counts["bridge"] / static_cast<double>(n), 0.2, 0.03);
  EXPECT_NEAR(counts["pool"] / static_cast<double>(n), 0.2, 0.03);
  EXPECT_NEAR(counts["bench"] / static_cast<double>(n), 0.2, 0.03);
}

TEST(SimulatedDetectorTest, SurfaceLookAlikeMaskIsTheConnectedRegion) {
  SimulatedDetectorOptions o = NoErrors();
  o.surface_confusion_rate = 1.0;
  SimulatedDetector dut(TentScene(), o, 13);
  perception::CameraFrame frame = GrassFrame();
  Paint(frame, 2, 3, 8, 6, world::LabelOf(world::SurfaceClass::kFence), 0);
  Paint(frame, 20, 3, 22, 4, world::LabelOf(world::SurfaceClass::kFence), 0);  // 2 px: below min_pixels
  const std::vector<std::string> wanted{"bridge"};
  const Result<std::vector<perception::Detection>> r = dut.Detect(frame, wanted);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ(r->front().mask.size(), 18u);
  EXPECT_EQ(r->front().box.x_min, 2.0);
  EXPECT_EQ(r->front().box.y_max, 6.0);
}

TEST(SimulatedDetectorTest, HallucinationRateMatchesItsSetting) {
  SimulatedDetectorOptions o = NoErrors();
  o.hallucination_rate = 0.1;
  SimulatedDetector dut(TentScene(), o, 17);
  const perception::CameraFrame frame = GrassFrame();
  const std::vector<std::string> wanted{"tent"};
  int hallucinated = 0;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    for (const perception::Detection& d : DetectAll(dut, frame, wanted)) {
      ++hallucinated;
      EXPECT_EQ(d.category, "tent");
      EXPECT_GE(static_cast<int>(d.mask.size()), o.min_pixels);
    }
  }
  EXPECT_NEAR(static_cast<double>(hallucinated) / n, 0.1, 0.02);
}

TEST(SimulatedDetectorTest, OnlyRequestedCategoriesAreReported) {
  SimulatedDetector dut(TentScene(), NoErrors(), 1);
  const std::vector<std::string> wanted{"car", "not_a_category"};
  EXPECT_TRUE(dut.Detect(TentFrame(), wanted)->empty());
  const std::vector<std::string> tent{"tent"};
  EXPECT_EQ(dut.Detect(TentFrame(), tent)->size(), 1u);
}

TEST(SimulatedDetectorTest, SameSeedSameDetections) {
  SimulatedDetectorOptions o;
  o.hallucination_rate = 0.3;
  o.lookalike_rate = 0.3;
  SimulatedDetector a(TentScene(), o, 99), b(TentScene(), o, 99), c(TentScene(), o, 100);
  const perception::CameraFrame frame = TentFrame(6);
  bool any_difference = false;
  for (int i = 0; i < 50; ++i) {
    const auto da = *a.Detect(frame, {}), db = *b.Detect(frame, {}), dc = *c.Detect(frame, {});
    ASSERT_EQ(da.size(), db.size());
    for (std::size_t k = 0; k < da.size(); ++k) {
      EXPECT_EQ(da[k].category, db[k].category);
      EXPECT_EQ(da[k].score, db[k].score);
      EXPECT_EQ(da[k].mask, db[k].mask);
    }
    if (da.size() != dc.size() || (!da.empty() && da[0].score != dc[0].score)) any_difference = true;
  }
  EXPECT_TRUE(any_difference);
}

TEST(SimulatedDetectorTest, FramesWithoutLabelsOrWithBadSizesAreRejected) {
  SimulatedDetector dut(TentScene(), NoErrors(), 1);
  perception::CameraFrame frame = GrassFrame();
  frame.labels.reset();
  const Result<std::vector<perception::Detection>> r = dut.Detect(frame, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("needs class/instance labels"));
  frame = GrassFrame();
  frame.depth_m.resize(3);
  EXPECT_THAT(dut.Detect(frame, {}).status().message(), HasSubstr("depth_m has 3 values"));
}

TEST(SimulatedDetectorTest, BadOptionsAreRejected) {
  SimulatedDetectorOptions o;
  o.max_range_m = 10.0;
  EXPECT_THAT(o.Validate(), HasSubstr("max_range_m = 10"));
  EXPECT_THROW(SimulatedDetector(TentScene(), o, 1), std::invalid_argument);
  o = SimulatedDetectorOptions{};
  o.lookalike_rate = 2.0;
  EXPECT_THAT(o.Validate(), HasSubstr("lookalike_rate = 2"));
  SimulatedDetectorOptions loaded;
  ASSERT_TRUE(LoadOptionsFromYaml("lookalike_rate: 0.5\nhallucination_rate: 0\n", "d.yaml", &loaded).ok());
  EXPECT_EQ(loaded.lookalike_rate, 0.5);
  EXPECT_EQ(loaded.hallucination_rate, 0.0);
}

TEST(ToCameraFrameTest, CopiesPixelsLabelsAndGeometry) {
  CameraImage image;
  image.name = "left";
  image.t_s = 4.2;
  image.width = 4;
  image.height = 3;
  image.intrinsics = CameraIntrinsics::FromFov(4, 3, kPi / 2, kPi / 3);
  image.X_WC = map::CameraPoseLookingAlong(Vec3d(1, 2, 3), 0.7, 0.2);
  image.depth_m.assign(12, 6.0f);
  image.depth_m[5] = 0.0f;
  image.class_id.assign(12, world::LabelOf(world::SurfaceClass::kRoad));
  image.class_id[7] = world::LabelOfCategory(3);
  image.instance_id.assign(12, 0);
  image.instance_id[7] = 9;
  image.rgb.assign(36, 17);
  const perception::CameraFrame dut = ToCameraFrame(image);
  EXPECT_EQ(dut.Validate(), "");
  EXPECT_EQ(dut.camera, "left");
  EXPECT_EQ(dut.t_s, 4.2);
  ASSERT_TRUE(dut.labels.has_value());
  EXPECT_EQ(dut.labels->class_ids[7], world::LabelOfCategory(3));
  EXPECT_EQ(dut.labels->instance_ids[7], 9u);
  EXPECT_EQ(dut.rgb, image.rgb);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      const std::optional<Vec3d> expected = image.Unproject(u, v);
      const std::optional<Vec3d> actual = dut.Unproject(u, v);
      ASSERT_EQ(expected.has_value(), actual.has_value()) << u << "," << v;
      if (expected) {
        EXPECT_LT((*expected - *actual).norm(), 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace airhunt::sim
