#include "airhunt/reasoning/vlm_types.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::HasSubstr;
using testing::MakeImage;
using testing::MakeTask0;
using testing::MakeTask1;
using testing::MakeTask2;

TEST(ImageTest, ValidImageHasNoComplaint) { EXPECT_EQ(MakeImage(4, 3).Validate(), ""); }

TEST(ImageTest, ByteCountMismatchQuotesSizes) {
  Image img = MakeImage(4, 3);
  img.rgb.pop_back();
  EXPECT_THAT(img.Validate(), HasSubstr("35 bytes, expected 36"));
}

TEST(ImageTest, LabelsMustCoverEveryPixel) {
  Image img = MakeImage(4, 3);
  img.labels = PixelLabels{std::vector<std::uint32_t>(11, 1), {}};
  EXPECT_THAT(img.Validate(), HasSubstr("labels.class_ids holds 11 entries, expected 12"));
  img.labels = PixelLabels{std::vector<std::uint32_t>(12, 1), std::vector<std::uint32_t>(12, 0)};
  EXPECT_EQ(img.Validate(), "");
}

TEST(VlmTypesTest, TaskNamesAndInstruction) {
  const VlmRequest r = MakeTask1(2);
  EXPECT_EQ(TaskOf(r), VlmTask::kTask1);
  EXPECT_STREQ(VlmTaskName(TaskOf(r)), "task1");
  EXPECT_STREQ(VlmTaskName(TaskOf(VlmRequest(MakeTask0()))), "task0");
  EXPECT_STREQ(VlmTaskName(TaskOf(VlmRequest(MakeTask2()))), "task2");
  EXPECT_EQ(InstructionOf(r), "find the tent on the beach");
}

TEST(ValidateRequestTest, AcceptsWellFormedRequests) {
  EXPECT_TRUE(ValidateRequest(MakeTask0()).ok());
  EXPECT_TRUE(ValidateRequest(MakeTask1(3)).ok());
  EXPECT_TRUE(ValidateRequest(MakeTask2()).ok());
}

TEST(ValidateRequestTest, EmptyInstructionIsRejected) {
  Task0Request r = MakeTask0();
  r.instruction = "  ";
  const Status s = ValidateRequest(r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("task0 request: instruction"));
}

TEST(ValidateRequestTest, KMustBePositive) {
  EXPECT_THAT(ValidateRequest(MakeTask0(0)).message(), HasSubstr("k: 0 must be >= 1"));
}

TEST(ValidateRequestTest, Task1NeedsKeyframesWithConsistentImages) {
  Task1Request none = MakeTask1(0);
  EXPECT_THAT(ValidateRequest(none).message(), HasSubstr("keyframes: at least one"));
  Task1Request bad = MakeTask1(3);
  bad.keyframes[2].image.width = 9;
  EXPECT_THAT(ValidateRequest(bad).message(), HasSubstr("keyframes[2].image"));
}

TEST(ValidateRequestTest, Task2DistanceLimitMustBeFiniteAndNotNegative) {
  Task2Request r = MakeTask2();
  r.within_m = 5.0;
  EXPECT_TRUE(ValidateRequest(r).ok());
  r.within_m = -1.0;
  EXPECT_THAT(ValidateRequest(r).message(), HasSubstr("task2 request: within_m: -1"));
  r.within_m = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ValidateRequest(r).message(), HasSubstr("within_m: inf"));
}

TEST(ValidateRequestTest, Task2CandidateChecksNameTheField) {
  Task2Request dup = MakeTask2();
  dup.keyframes[0].candidates[1].id = 3;
  EXPECT_THAT(ValidateRequest(dup).message(), HasSubstr("keyframes[0].candidates[1].id: 3 appears twice"));

  Task2Request outside = MakeTask2();
  outside.keyframes[1].candidates[0].box.x_max = 17;
  EXPECT_THAT(ValidateRequest(outside).message(), HasSubstr("keyframes[1].candidates[0].box"));

  Task2Request empty_box = MakeTask2();
  empty_box.keyframes[0].candidates[0].box = PixelBox{4, 4, 4, 8};
  EXPECT_THAT(ValidateRequest(empty_box).message(), HasSubstr("candidates[0].box"));

  Task2Request score = MakeTask2();
  score.keyframes[0].candidates[0].score = 1.5;
  EXPECT_THAT(ValidateRequest(score).message(), HasSubstr("candidates[0].score: 1.5 is outside [0, 1]"));

  Task2Request no_label = MakeTask2();
  no_label.keyframes[0].candidates[0].category = "";
  EXPECT_THAT(ValidateRequest(no_label).message(), HasSubstr("candidates[0].category"));
}

TEST(ValidateRequestTest, Task2NeedsAtLeastOneCandidate) {
  Task2Request r = MakeTask2();
  for (TaskKeyframe& k : r.keyframes) k.candidates.clear();
  EXPECT_THAT(ValidateRequest(r).message(), HasSubstr("no candidate objects"));
}

}  // namespace
}  // namespace airhunt::reasoning
