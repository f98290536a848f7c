#include "airhunt/perception/object_map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A frame from camera position p_W (looking along +x) at depth 12 m whose centred 3x3 detection
// lies at p_W + (12, 0, 0).
struct View {
  CameraFrame frame;
  Detection detection;
};

View ViewFrom(const Vec3d& p_W, const std::string& category, double score, double t_s = 0.0) {
  View view{testing::FlatFrame(5, 5, 12.0f, p_W, t_s), {}};
  view.detection = testing::MakeDetection(view.frame, category, testing::Block(view.frame, 1, 1, 4, 4), score);
  return view;
}

TEST(ObjectMapTest, RepeatedDetectionsOfOneObjectAreFused) {
  ObjectMap dut;
  const View a = ViewFrom(Vec3d(0, 0, 10), "tent", 0.8, 1.0);
  const View b = ViewFrom(Vec3d(0, 1, 10), "tent", 0.4, 2.0);  // the object reads 1 m to the side
  const IntegrateResult ra = dut.Integrate(std::span(&a.detection, 1), a.frame, 11);
  const IntegrateResult rb = dut.Integrate(std::span(&b.detection, 1), b.frame, 12);
  EXPECT_THAT(ra.object_ids, ElementsAre(1));
  EXPECT_THAT(rb.object_ids, ElementsAre(1));
  EXPECT_EQ(ra.created, 1);
  EXPECT_EQ(rb.merged, 1);
  ASSERT_EQ(dut.size(), 1u);
  const MapObject* o = dut.Find(1);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->category, "tent");
  EXPECT_EQ(o->observations, 2);
  // Score-weighted position: (0.8 * 0 + 0.4 * 1) / 1.2 in y.
  EXPECT_NEAR(o->p_W.x(), 12.0, 1e-9);
  EXPECT_NEAR(o->p_W.y(), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(o->p_W.z(), 10.0, 1e-9);
  EXPECT_NEAR(o->score, 0.6, 1e-12);
  EXPECT_NEAR(o->max_score, 0.8, 1e-12);
  EXPECT_EQ(o->first_seen_s, 1.0);
  EXPECT_EQ(o->last_seen_s, 2.0);
  EXPECT_THAT(o->keyframe_ids, ElementsAre(11, 12));
}

TEST(ObjectMapTest, OtherCategoryAtTheSamePlaceIsAnotherObject) {
  ObjectMap dut;
  const View a = ViewFrom(Vec3d(0, 0, 10), "tent", 0.8);
  const View b = ViewFrom(Vec3d(0, 0, 10), "beach_umbrella", 0.8);
  (void)dut.Integrate(std::span(&a.detection, 1), a.frame, 1);
  const IntegrateResult rb = dut.Integrate(std::span(&b.detection, 1), b.frame, 2);
  EXPECT_THAT(rb.object_ids, ElementsAre(2));
  EXPECT_EQ(dut.size(), 2u);
  EXPECT_EQ(dut.OfCategory("tent").size(), 1u);
  EXPECT_EQ(dut.OfCategory("beach_umbrella").front()->id, 2);
}

TEST(ObjectMapTest, BeyondTheGateIsANewObjectAndIdsStayStable) {
  ObjectMapOptions options;
  options.association_distance_m = 3.0;
  ObjectMap dut(options);
  const View a = ViewFrom(Vec3d(0, 0, 10), "car", 0.9);
  const View far = ViewFrom(Vec3d(0, 3.5, 10), "car", 0.9);
  const View near = ViewFrom(Vec3d(0, 2.5, 10), "car", 0.9);
  EXPECT_THAT(dut.Integrate(std::span(&a.detection, 1), a.frame, 1).object_ids, ElementsAre(1));
  EXPECT_THAT(dut.Integrate(std::span(&far.detection, 1), far.frame, 2).object_ids, ElementsAre(2));
  // 2.5 m from object 1 and 1 m from object 2: the nearer one wins.
  EXPECT_THAT(dut.Integrate(std::span(&near.detection, 1), near.frame, 3).object_ids, ElementsAre(2));
  EXPECT_EQ(dut.Find(1)->observations, 1);
  EXPECT_EQ(dut.Find(2)->observations, 2);
  EXPECT_EQ(dut.Find(3), nullptr);
  EXPECT_EQ(dut.Find(0), nullptr);
}

TEST(ObjectMapTest, TwoDetectionsOfOneFrameDoNotShareAnObject) {
  ObjectMap dut;
  const View first = ViewFrom(Vec3d(0, 0, 10), "bench", 0.5);
  (void)dut.Integrate(std::span(&first.detection, 1), first.frame, 1);
  // Two benches side by side in one frame, both within the gate of object 1.
  View pair = ViewFrom(Vec3d(0, 0, 10), "bench", 0.6);
  pair.frame = testing::FlatFrame(9, 5, 12.0f, Vec3d(0, 0, 10));
  std::vector<Detection> detections{
      testing::MakeDetection(pair.frame, "bench", testing::Block(pair.frame, 0, 1, 3, 4), 0.6),
      testing::MakeDetection(pair.frame, "bench", testing::Block(pair.frame, 3, 1, 6, 4), 0.9)};
  const IntegrateResult r = dut.Integrate(detections, pair.frame, 2);
  // The surer detection (index 1, the centred one) takes object 1; the other starts object 2.
  EXPECT_THAT(r.object_ids, ElementsAre(2, 1));
  EXPECT_EQ(r.created, 1);
  EXPECT_EQ(r.merged, 1);
}

TEST(ObjectMapTest, LowScoresAndDepthlessMasksAreSkipped) {
  ObjectMapOptions options;
  options.min_score = 0.5;
  ObjectMap dut(options);
  View low = ViewFrom(Vec3d(0, 0, 10), "tent", 0.3);
  View sky = ViewFrom(Vec3d(0, 0, 10), "tent", 0.9);
  std::fill(sky.frame.depth_m.begin(), sky.frame.depth_m.end(), 0.0f);
  const IntegrateResult r1 = dut.Integrate(std::span(&low.detection, 1), low.frame, 1);
  const IntegrateResult r2 = dut.Integrate(std::span(&sky.detection, 1), sky.frame, 2);
  EXPECT_THAT(r1.object_ids, ElementsAre(0));
  EXPECT_THAT(r2.object_ids, ElementsAre(0));
  EXPECT_EQ(r1.skipped + r2.skipped, 2);
  EXPECT_EQ(dut.size(), 0u);
}

TEST(ObjectMapTest, KeepsTheNewestKeyframeIds) {
  ObjectMapOptions options;
  options.max_keyframes_per_object = 2;
  ObjectMap dut(options);
  const View v = ViewFrom(Vec3d(0, 0, 10), "tent", 0.8);
  for (std::uint64_t id : {5u, 6u, 6u, 7u}) (void)dut.Integrate(std::span(&v.detection, 1), v.frame, id);
  EXPECT_THAT(dut.Find(1)->keyframe_ids, ElementsAre(6, 7));
  EXPECT_EQ(dut.Find(1)->observations, 4);
}

TEST(ObjectMapTest, BadOptionsThrowQuotingTheValue) {
  ObjectMapOptions options;
  options.association_distance_m = -1.0;
  EXPECT_THAT(options.Validate(), HasSubstr("association_distance_m = -1"));
  EXPECT_THROW(ObjectMap{options}, std::invalid_argument);
  ObjectMapOptions nested;
  ASSERT_TRUE(LoadOptionsFromYaml("association_distance_m: 2\nposition:\n  min_points: 5\n", "t.yaml", &nested).ok());
  EXPECT_EQ(nested.association_distance_m, 2.0);
  EXPECT_EQ(nested.position.min_points, 5);
}

// Extent (MapObject::bounds_W): a 41 x 21 px mask on a wall 10 m ahead (f = 100 px) spans
// 40 x 20 pixel pitches of 0.1 m between its outer pixel centres; the 10-90 % quantile box keeps
// 0.8 of that: 3.2 m across (world y), 1.6 m high (z), and no depth (a flat wall, x).
TEST(ObjectMapTest, ObjectsGetTheExtentOfTheirMaskPointsWithoutTheBorderQuantiles) {
  ObjectMap dut;
  const CameraFrame frame = testing::FlatFrame(101, 61, 10.0f, Vec3d(0, 0, 10), 1.0);
  const Detection d = testing::MakeDetection(frame, "tent", testing::Block(frame, 30, 20, 71, 41), 0.8);
  (void)dut.Integrate(std::span(&d, 1), frame, 1);
  const MapObject* o = dut.Find(1);
  ASSERT_NE(o, nullptr);
  const Vec3d size = o->bounds_W.Size();
  EXPECT_NEAR(size.x(), 0.0, 1e-6);
  EXPECT_NEAR(size.y(), 3.2, 0.11);
  EXPECT_NEAR(size.z(), 1.6, 0.11);
  EXPECT_TRUE(o->bounds_W.Contains(o->p_W));
  EXPECT_NEAR(o->extent_weight, 0.8, 1e-12);
}

TEST(ObjectMapTest, TheExtentIsTheScoreWeightedMeanOfTheObservations) {
  ObjectMap dut;
  const CameraFrame a = testing::FlatFrame(101, 61, 10.0f, Vec3d(0, 0, 10), 1.0);
  const CameraFrame b = testing::FlatFrame(101, 61, 10.0f, Vec3d(0, 1, 10), 2.0);  // 1 m to the side
  const Detection da = testing::MakeDetection(a, "tent", testing::Block(a, 30, 20, 71, 41), 0.8);
  const Detection db = testing::MakeDetection(b, "tent", testing::Block(b, 30, 20, 71, 41), 0.4);
  (void)dut.Integrate(std::span(&da, 1), a, 1);
  const Aabb first = dut.Find(1)->bounds_W;
  (void)dut.Integrate(std::span(&db, 1), b, 2);
  const MapObject* o = dut.Find(1);
  ASSERT_EQ(o->observations, 2);
  // Both boxes are alike, the second 1 m along y: weights 0.8 and 0.4 move it by 1/3 m.
  EXPECT_NEAR(o->bounds_W.min.y(), first.min.y() + 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(o->bounds_W.max.y(), first.max.y() + 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(o->bounds_W.Size().z(), first.Size().z(), 1e-9);
}

}  // namespace
}  // namespace airhunt::perception
