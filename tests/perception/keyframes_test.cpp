#include "airhunt/perception/keyframes.hpp"

#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Voxel keys [first, first + count).
map::VisibilitySet Keys(std::uint64_t first, std::uint64_t count) {
  map::VisibilitySet s;
  s.keys.resize(count);
  std::iota(s.keys.begin(), s.keys.end(), first);
  return s;
}

std::vector<std::uint64_t> Ids(const std::vector<CoverageKeyframe>& batch) {
  std::vector<std::uint64_t> ids;
  for (const CoverageKeyframe& k : batch) ids.push_back(k.id);
  return ids;
}

CoverageKeyframeOptions SmallCoverage() {
  CoverageKeyframeOptions o;
  o.tau_cov = 0.5;
  o.capacity = 3;
  o.timeout_s = 10.0;
  o.min_visible_voxels = 5;
  return o;
}

TEST(CoverageKeyframeSetTest, JoinsOnlyBelowTauAgainstEveryKeyframeAndFiresAtCapacity) {
  CoverageKeyframeSet dut(SmallCoverage());
  const CameraFrame frame = testing::FlatFrame(4, 3, 5.0f);
  // Scripted sequence of 100-voxel views: each step shifts by the given amount.
  CoverageOffer o1 = dut.Offer(1, frame, Keys(0, 100));
  EXPECT_TRUE(o1.joined);
  EXPECT_EQ(o1.max_overlap, 0.0);
  CoverageOffer o2 = dut.Offer(2, frame, Keys(40, 100));  // overlap 0.6 with frame 1
  EXPECT_FALSE(o2.joined);
  EXPECT_NEAR(o2.max_overlap, 0.6, 1e-12);
  CoverageOffer o3 = dut.Offer(3, frame, Keys(60, 100));  // 0.4 with frame 1
  EXPECT_TRUE(o3.joined);
  CoverageOffer o4 = dut.Offer(4, frame, Keys(110, 100));  // 0.5 with frame 3: not below tau
  EXPECT_FALSE(o4.joined);
  EXPECT_NEAR(o4.max_overlap, 0.5, 1e-12);
  EXPECT_EQ(dut.size(), 2u);
  EXPECT_TRUE(o4.batch.empty());
  CoverageOffer o5 = dut.Offer(5, frame, Keys(300, 100));  // new ground: joins, set is full
  EXPECT_TRUE(o5.joined);
  EXPECT_EQ(o5.fired, FireReason::kCapacity);
  EXPECT_THAT(Ids(o5.batch), ElementsAre(1, 3, 5));
  EXPECT_EQ(dut.size(), 0u);
  // After the reset the next frame is compared with nothing and joins even if seen before.
  EXPECT_TRUE(dut.Offer(6, frame, Keys(0, 100)).joined);
}

TEST(CoverageKeyframeSetTest, OverlapIsNormalisedByTheCurrentFrame) {
  CoverageKeyframeSet dut(SmallCoverage());
  const CameraFrame frame = testing::FlatFrame(4, 3, 5.0f);
  ASSERT_TRUE(dut.Offer(1, frame, Keys(0, 1000)).joined);
  // 10 voxels, all inside keyframe 1: R = 1 although they are 1% of keyframe 1.
  const CoverageOffer inside = dut.Offer(2, frame, Keys(500, 10));
  EXPECT_FALSE(inside.joined);
  EXPECT_NEAR(inside.max_overlap, 1.0, 1e-12);
  // 10 voxels of which 4 are in keyframe 1: R = 0.4.
  const CoverageOffer mostly_new = dut.Offer(3, frame, Keys(996, 10));
  EXPECT_TRUE(mostly_new.joined);
  EXPECT_NEAR(mostly_new.max_overlap, 0.4, 1e-12);
}

TEST(CoverageKeyframeSetTest, FramesShowingTooFewVoxelsNeverJoin) {
  CoverageKeyframeSet dut(SmallCoverage());
  const CameraFrame frame = testing::FlatFrame(4, 3, 5.0f);
  const CoverageOffer o = dut.Offer(1, frame, Keys(0, 4));
  EXPECT_FALSE(o.joined);
  EXPECT_EQ(o.max_overlap, 1.0);
  EXPECT_FALSE(dut.Offer(2, frame, map::VisibilitySet{}).joined);
  EXPECT_EQ(dut.size(), 0u);
}

TEST(CoverageKeyframeSetTest, SlowDroneGetsValuesOnTimeout) {
  CoverageKeyframeSet dut(SmallCoverage());
  // Hovering: the same view over and over, one frame per second.
  for (int t = 0; t < 10; ++t) {
    const CoverageOffer o = dut.Offer(static_cast<std::uint64_t>(t), testing::FlatFrame(4, 3, 5.0f, Vec3d(0, 0, 10), t),
                                      Keys(0, 100));
    EXPECT_TRUE(o.batch.empty()) << "t = " << t;
  }
  const CoverageOffer o = dut.Offer(10, testing::FlatFrame(4, 3, 5.0f, Vec3d(0, 0, 10), 10.0), Keys(0, 100));
  EXPECT_EQ(o.fired, FireReason::kTimeout);
  EXPECT_THAT(Ids(o.batch), ElementsAre(0));
  EXPECT_EQ(dut.size(), 0u);
  // CheckTimeout does the same without a frame.
  ASSERT_TRUE(dut.Offer(11, testing::FlatFrame(4, 3, 5.0f, Vec3d(0, 0, 10), 11.0), Keys(0, 100)).joined);
  EXPECT_TRUE(dut.CheckTimeout(20.9).empty());
  EXPECT_THAT(Ids(dut.CheckTimeout(21.0)), ElementsAre(11));
  EXPECT_TRUE(dut.CheckTimeout(100.0).empty());
}

TEST(CoverageKeyframeSetTest, OptionsAreValidatedAndLoadFromYaml) {
  CoverageKeyframeOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.tau_cov = 1.5;
  EXPECT_THAT(o.Validate(), HasSubstr("tau_cov = 1.5"));
  EXPECT_THROW(CoverageKeyframeSet{o}, std::invalid_argument);
  CoverageKeyframeOptions loaded;
  ASSERT_TRUE(LoadOptionsFromYaml("tau_cov: 0.3\ncapacity: 8\n", "k.yaml", &loaded).ok());
  EXPECT_EQ(loaded.tau_cov, 0.3);
  EXPECT_EQ(loaded.capacity, 8);
  const Status bad = LoadOptionsFromYaml("tau: 0.3\n", "k.yaml", &loaded);
  EXPECT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), HasSubstr("tau"));
}

// Task-aware set ------------------------------------------------------------------------------

struct Scripted {
  CameraFrame frame;
  std::vector<Detection> detections;
  std::vector<std::int64_t> ids;
};

Scripted FrameWith(double t_s, std::vector<std::tuple<std::string, double, std::int64_t>> objects) {
  Scripted s{testing::FlatFrame(8, 4, 5.0f, Vec3d(0, 0, 10), t_s), {}, {}};
  int u = 0;
  for (auto& [category, score, id] : objects) {
    s.detections.push_back(testing::MakeDetection(s.frame, category, testing::Block(s.frame, u, 0, u + 2, 2), score));
    s.ids.push_back(id);
    u += 2;
  }
  return s;
}

TaskOffer Offer(TaskKeyframeSet& dut, std::uint64_t id, const Scripted& s) {
  return dut.Offer(id, s.frame, s.detections, s.ids);
}

TaskKeyframeOptions SmallTask() {
  TaskKeyframeOptions o;
  o.capacity = 2;
  o.timeout_s = 5.0;
  o.min_score = 0.3;
  return o;
}

TEST(TaskKeyframeSetTest, NothingJoinsBeforeTask0Answers) {
  TaskKeyframeSet dut(SmallTask());
  EXPECT_FALSE(Offer(dut, 1, FrameWith(0, {{"tent", 0.9, 1}})).joined);
  EXPECT_EQ(dut.size(), 0u);
}

TEST(TaskKeyframeSetTest, JoinsOnATopKDetectionAndFiresAtCapacity) {
  TaskKeyframeSet dut(SmallTask());
  dut.SetTargetCategories({"tent", "beach_umbrella"});
  EXPECT_FALSE(Offer(dut, 1, FrameWith(0.0, {{"car", 0.9, 1}})).joined);
  EXPECT_FALSE(Offer(dut, 2, FrameWith(0.1, {{"tent", 0.2, 2}})).joined);  // below min_score
  EXPECT_FALSE(Offer(dut, 3, FrameWith(0.2, {{"tent", 0.9, 0}})).joined);  // not in the object map
  const TaskOffer o4 = Offer(dut, 4, FrameWith(0.3, {{"car", 0.9, 1}, {"tent", 0.7, 3}}));
  EXPECT_TRUE(o4.joined);
  ASSERT_EQ(dut.size(), 1u);
  // Only the relevant detection is kept with the keyframe.
  ASSERT_EQ(dut.keyframes()[0].detections.size(), 1u);
  EXPECT_EQ(dut.keyframes()[0].detections[0].category, "tent");
  EXPECT_THAT(dut.keyframes()[0].object_ids, ElementsAre(3));
  const TaskOffer o5 = Offer(dut, 5, FrameWith(0.4, {{"beach_umbrella", 0.6, 4}}));
  EXPECT_TRUE(o5.joined);
  EXPECT_EQ(o5.fired, FireReason::kCapacity);
  ASSERT_EQ(o5.batch.size(), 2u);
  EXPECT_EQ(o5.batch[0].id, 4u);
  EXPECT_EQ(o5.batch[1].id, 5u);
  EXPECT_EQ(dut.size(), 0u);
}

TEST(TaskKeyframeSetTest, ABetterViewOfTheSameObjectsReplacesTheKeyframe) {
  TaskKeyframeSet dut(SmallTask());
  dut.SetTargetCategories({"tent"});
  ASSERT_TRUE(Offer(dut, 1, FrameWith(0.0, {{"tent", 0.5, 7}})).joined);
  const TaskOffer worse = Offer(dut, 2, FrameWith(0.2, {{"tent", 0.4, 7}}));
  EXPECT_FALSE(worse.joined);
  const TaskOffer better = Offer(dut, 3, FrameWith(0.4, {{"tent", 0.8, 7}}));
  EXPECT_TRUE(better.joined);
  EXPECT_TRUE(better.replaced);
  ASSERT_EQ(dut.size(), 1u);
  EXPECT_EQ(dut.keyframes()[0].id, 3u);
  EXPECT_EQ(dut.keyframes()[0].frame.t_s, 0.4);
}

TEST(TaskKeyframeSetTest, WithoutReplacementDuplicatesTakeSlots) {
  TaskKeyframeOptions o = SmallTask();
  o.replace_same_objects = false;
  TaskKeyframeSet dut(o);
  dut.SetTargetCategories({"tent"});
  ASSERT_TRUE(Offer(dut, 1, FrameWith(0.0, {{"tent", 0.5, 7}})).joined);
  const TaskOffer second = Offer(dut, 2, FrameWith(0.2, {{"tent", 0.4, 7}}));
  EXPECT_EQ(second.fired, FireReason::kCapacity);
  EXPECT_EQ(second.batch.size(), 2u);
}

TEST(TaskKeyframeSetTest, ALoneSightingIsVerifiedAfterTheTimeout) {
  TaskKeyframeSet dut(SmallTask());
  dut.SetTargetCategories({"tent"});
  ASSERT_TRUE(Offer(dut, 1, FrameWith(2.0, {{"tent", 0.9, 7}})).joined);
  EXPECT_TRUE(Offer(dut, 2, FrameWith(6.9, {{"car", 0.9, 1}})).batch.empty());
  const TaskOffer o = Offer(dut, 3, FrameWith(7.0, {{"car", 0.9, 1}}));
  EXPECT_EQ(o.fired, FireReason::kTimeout);
  ASSERT_EQ(o.batch.size(), 1u);
  EXPECT_EQ(o.batch[0].id, 1u);
  // The timeout counts from the first keyframe of the new cycle.
  ASSERT_TRUE(Offer(dut, 4, FrameWith(8.0, {{"tent", 0.9, 9}})).joined);
  EXPECT_TRUE(dut.CheckTimeout(12.9).empty());
  EXPECT_EQ(dut.CheckTimeout(13.0).size(), 1u);
}

TEST(TaskKeyframeSetTest, MismatchedSpansThrow) {
  TaskKeyframeSet dut(SmallTask());
  Scripted s = FrameWith(0.0, {{"tent", 0.9, 7}});
  s.ids.push_back(8);
  EXPECT_THROW((void)Offer(dut, 1, s), std::invalid_argument);
}

TEST(TaskKeyframeSetTest, FlushAndResetEmptyTheSet) {
  TaskKeyframeSet dut(SmallTask());
  dut.SetTargetCategories({"tent"});
  ASSERT_TRUE(Offer(dut, 1, FrameWith(0.0, {{"tent", 0.9, 7}})).joined);
  EXPECT_EQ(dut.Flush().size(), 1u);
  EXPECT_EQ(dut.size(), 0u);
  ASSERT_TRUE(Offer(dut, 2, FrameWith(0.0, {{"tent", 0.9, 8}})).joined);
  dut.Reset();
  EXPECT_EQ(dut.size(), 0u);
  EXPECT_THAT(dut.target_categories(), ElementsAre("tent"));
}

}  // namespace
}  // namespace airhunt::perception
