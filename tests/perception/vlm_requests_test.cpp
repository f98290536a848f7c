#include "airhunt/perception/vlm_requests.hpp"

#include <gtest/gtest.h>

#include "test_frames.hpp"

namespace airhunt::perception {
namespace {

TEST(VlmRequestsTest, Task1RequestKeepsKeyframeIdsTimesAndLabels) {
  CoverageKeyframe k{42, testing::FlatFrame(4, 3, 5.0f, Vec3d(0, 0, 10), 3.5), {}};
  k.frame.labels = FrameLabels{std::vector<std::uint32_t>(12, 5), std::vector<std::uint32_t>(12, 0)};
  const std::vector<CoverageKeyframe> batch{k};
  const reasoning::Task1Request dut = MakeTask1Request("the tent on the beach", batch);
  EXPECT_TRUE(reasoning::ValidateRequest(dut).ok());
  ASSERT_EQ(dut.keyframes.size(), 1u);
  EXPECT_EQ(dut.keyframes[0].id, 42u);
  EXPECT_EQ(dut.keyframes[0].stamp_s, 3.5);
  ASSERT_TRUE(dut.keyframes[0].image.labels.has_value());
  EXPECT_EQ(dut.keyframes[0].image.labels->class_ids[0], 5u);
}

TEST(VlmRequestsTest, Task2RequestHasOneCandidatePerObjectWithItsBestView) {
  TaskKeyframe k;
  k.id = 7;
  k.frame = testing::FlatFrame(8, 4, 5.0f);
  k.detections = {testing::MakeDetection(k.frame, "tent", testing::Block(k.frame, 0, 0, 2, 2), 0.4),
                  testing::MakeDetection(k.frame, "tent", testing::Block(k.frame, 4, 0, 6, 2), 0.8),
                  testing::MakeDetection(k.frame, "beach_umbrella", testing::Block(k.frame, 6, 2, 8, 4), 0.5)};
  k.object_ids = {3, 3, 9};  // the two tents were fused into object 3
  const std::vector<TaskKeyframe> batch{k};
  const reasoning::Task2Request dut = MakeTask2Request("the tent on the beach", batch);
  EXPECT_TRUE(reasoning::ValidateRequest(dut).ok()) << reasoning::ValidateRequest(dut).ToString();
  ASSERT_EQ(dut.keyframes.size(), 1u);
  EXPECT_EQ(dut.keyframes[0].keyframe.id, 7u);
  const auto& candidates = dut.keyframes[0].candidates;
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_EQ(candidates[0].id, 3);
  EXPECT_EQ(candidates[0].score, 0.8);
  EXPECT_EQ(candidates[0].box.x_min, 4.0);
  EXPECT_EQ(candidates[1].id, 9);
  EXPECT_EQ(candidates[1].category, "beach_umbrella");
}

}  // namespace
}  // namespace airhunt::perception
