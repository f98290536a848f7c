#include "airhunt/reasoning/answer_parser.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MakeTask0;
using testing::MakeTask1;
using testing::MakeTask2;

// --- extraction -------------------------------------------------------------------------------

TEST(ExtractJsonObjectTest, PlainObject) {
  Result<nlohmann::json> j = ExtractJsonObject(R"({"a": 1})");
  ASSERT_TRUE(j.ok());
  EXPECT_EQ((*j)["a"], 1);
}

TEST(ExtractJsonObjectTest, FencedBlockWithLanguageTag) {
  Result<nlohmann::json> j = ExtractJsonObject("Sure! {not json}\n```json\n{\"a\": {\"b\": 2}}\n```\nDone.");
  ASSERT_TRUE(j.ok()) << j.status().ToString();
  EXPECT_EQ((*j)["a"]["b"], 2);
}

TEST(ExtractJsonObjectTest, FenceWithoutLanguageTag) {
  Result<nlohmann::json> j = ExtractJsonObject("```\n{\"x\": true}\n```");
  ASSERT_TRUE(j.ok());
  EXPECT_EQ((*j)["x"], true);
}

TEST(ExtractJsonObjectTest, ProseAroundAndBracesInStrings) {
  Result<nlohmann::json> j =
      ExtractJsonObject("Here is my answer {as requested}: {\"reason\": \"a } brace\", \"v\": 0.5} hope it helps");
  ASSERT_TRUE(j.ok()) << j.status().ToString();
  EXPECT_EQ((*j)["reason"], "a } brace");
  EXPECT_DOUBLE_EQ((*j)["v"].get<double>(), 0.5);
}

TEST(ExtractJsonObjectTest, NoObjectQuotesTheText) {
  Result<nlohmann::json> j = ExtractJsonObject("I cannot see any tent in these images.");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), StatusCode::kParseError);
  EXPECT_THAT(j.status().message(), HasSubstr("no JSON object found in the reply 'I cannot see"));
}

TEST(ExtractJsonObjectTest, EmptyAndTruncatedReplies) {
  EXPECT_THAT(ExtractJsonObject("  \n").status().message(), HasSubstr("empty"));
  EXPECT_FALSE(ExtractJsonObject("{\"values\": [0.1, 0.2").ok());
}

// --- task 0 -----------------------------------------------------------------------------------

TEST(ParseTask0Test, GoodAnswerIsNormalised) {
  Result<Task0Answer> a = ParseTask0Answer(R"({"categories": [" Tent", "canopy", "tent", "umbrella"]})", MakeTask0(4));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_THAT(a->categories, ElementsAre("tent", "canopy", "umbrella"));
}

TEST(ParseTask0Test, TooManyOrNoCategories) {
  EXPECT_THAT(ParseTask0Answer(R"({"categories": ["a", "b", "c", "d"]})", MakeTask0(3)).status().message(),
              HasSubstr("field 'categories': expected 1 to 3 entries, got 4"));
  EXPECT_THAT(ParseTask0Answer(R"({"categories": []})", MakeTask0(3)).status().message(),
              HasSubstr("expected 1 to 3 entries, got 0"));
}

TEST(ParseTask0Test, WrongTypesNameTheField) {
  EXPECT_THAT(ParseTask0Answer(R"({"cats": ["a"]})", MakeTask0()).status().message(),
              HasSubstr("task0 answer: field 'categories': is missing"));
  EXPECT_THAT(ParseTask0Answer(R"({"categories": "tent"})", MakeTask0()).status().message(),
              HasSubstr("field 'categories': expected a list of strings"));
  EXPECT_THAT(ParseTask0Answer(R"({"categories": ["tent", 3]})", MakeTask0()).status().message(),
              HasSubstr("field 'categories[1]': expected a string, got 3"));
  EXPECT_THAT(ParseTask0Answer(R"({"categories": ["tent", " "]})", MakeTask0()).status().message(),
              HasSubstr("field 'categories[1]': is empty"));
}

// --- task 1 -----------------------------------------------------------------------------------

TEST(ParseTask1Test, ObjectsByImageNumberInAnyOrder) {
  const std::string reply = R"({"values": [{"image": 2, "value": 0.1, "reason": "road"},
                                          {"image": 1, "value": 0.9, "reason": "sand"},
                                          {"image": 3, "value": 0, "reason": "water"}]})";
  Result<Task1Answer> a = ParseTask1Answer(reply, MakeTask1(3));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_THAT(a->values, ElementsAre(0.9, 0.1, 0.0));
}

TEST(ParseTask1Test, PlainNumbersInImageOrder) {
  Result<Task1Answer> a = ParseTask1Answer(R"({"values": [0.25, 1]})", MakeTask1(2));
  ASSERT_TRUE(a.ok());
  EXPECT_THAT(a->values, ElementsAre(0.25, 1.0));
}

TEST(ParseTask1Test, FencedAndProseWrapped) {
  const std::string reply =
      "Looking at the images, the first shows a beach.\n```json\n{\"values\": [{\"image\": 1, \"value\": 0.8}]}\n```";
  Result<Task1Answer> a = ParseTask1Answer(reply, MakeTask1(1));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_THAT(a->values, ElementsAre(0.8));
}

TEST(ParseTask1Test, WrongCountNamesValues) {
  const Status s = ParseTask1Answer(R"({"values": [0.2, 0.3]})", MakeTask1(3)).status();
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_THAT(s.message(), HasSubstr("task1 answer: field 'values': expected 3 entries (one per image), got 2"));
}

TEST(ParseTask1Test, OutOfRangeValuesAreRejected) {
  EXPECT_THAT(ParseTask1Answer(R"({"values": [0.2, 1.4]})", MakeTask1(2)).status().message(),
              HasSubstr("field 'values[1]': 1.4 is outside [0, 1]"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"image": 1, "value": -0.1}]})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values[0].value': -0.1 is outside [0, 1]"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [80]})", MakeTask1(1)).status().message(),
              HasSubstr("80 is outside [0, 1]"));
}

TEST(ParseTask1Test, BadEntriesNameTheField) {
  EXPECT_THAT(ParseTask1Answer(R"({"values": ["0.5"]})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values[0]': expected a number or"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"value": 0.5}]})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values[0].image': is missing"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"image": 3, "value": 0.5}, 0.1]})", MakeTask1(2)).status().message(),
              HasSubstr("field 'values[0].image': expected an image number from 1 to 2, got 3"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"image": 1, "value": 0.5}, {"image": 1, "value": 0.2}]})", MakeTask1(2))
                  .status()
                  .message(),
              HasSubstr("field 'values[1].image': image 1 appears twice"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"image": 1}]})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values[0].value': is missing"));
  EXPECT_THAT(ParseTask1Answer(R"({"values": [{"image": 1, "value": "high"}]})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values[0].value': expected a number in [0, 1], got \"high\""));
  EXPECT_THAT(ParseTask1Answer(R"({"value": 0.5})", MakeTask1(1)).status().message(),
              HasSubstr("field 'values': is missing"));
}

TEST(ParseTask1Test, MalformedJsonIsAParseError) {
  const Status s = ParseTask1Answer("{values: [0.5]}", MakeTask1(1)).status();
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_THAT(s.message(), HasSubstr("task1 answer: no JSON object found"));
}

// --- task 2 -----------------------------------------------------------------------------------

TEST(ParseTask2Test, FoundCandidate) {
  Result<Task2Answer> a =
      ParseTask2Answer(R"({"found": true, "image": 1, "object_id": 5, "reason": "red tent on sand"})", MakeTask2());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_TRUE(a->found);
  EXPECT_EQ(a->keyframe_index, 0);
  EXPECT_EQ(a->object_id, 5);
  EXPECT_EQ(a->reason, "red tent on sand");
}

TEST(ParseTask2Test, QuotedNumbersAreAccepted) {
  Result<Task2Answer> a = ParseTask2Answer(R"({"found": true, "image": "2", "object_id": "9"})", MakeTask2());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->keyframe_index, 1);
  EXPECT_EQ(a->object_id, 9);
}

TEST(ParseTask2Test, NoneFound) {
  Result<Task2Answer> a = ParseTask2Answer("```json\n{\"found\": false, \"reason\": \"all tents are blue\"}\n```",
                                           MakeTask2());
  ASSERT_TRUE(a.ok());
  EXPECT_FALSE(a->found);
  EXPECT_EQ(a->keyframe_index, -1);
  EXPECT_EQ(a->reason, "all tents are blue");
}

TEST(ParseTask2Test, UnknownObjectIdListsTheCandidates) {
  const Status s = ParseTask2Answer(R"({"found": true, "image": 1, "object_id": 9})", MakeTask2()).status();
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_THAT(s.message(), HasSubstr("task2 answer: field 'object_id': 9 is not a candidate of image 1 (candidates: 3, 5)"));
}

TEST(ParseTask2Test, MissingOrBadFieldsAreNamed) {
  EXPECT_THAT(ParseTask2Answer(R"({"image": 1, "object_id": 5})", MakeTask2()).status().message(),
              HasSubstr("field 'found': is missing"));
  EXPECT_THAT(ParseTask2Answer(R"({"found": "yes"})", MakeTask2()).status().message(),
              HasSubstr("field 'found': expected true or false"));
  EXPECT_THAT(ParseTask2Answer(R"({"found": true, "object_id": 5})", MakeTask2()).status().message(),
              HasSubstr("field 'image': is missing"));
  EXPECT_THAT(ParseTask2Answer(R"({"found": true, "image": 3, "object_id": 5})", MakeTask2()).status().message(),
              HasSubstr("field 'image': expected an image number from 1 to 2, got 3"));
  EXPECT_THAT(ParseTask2Answer(R"({"found": true, "image": 1})", MakeTask2()).status().message(),
              HasSubstr("field 'object_id': is missing"));
  EXPECT_THAT(ParseTask2Answer(R"({"found": true, "image": 1, "object_id": "tent"})", MakeTask2()).status().message(),
              HasSubstr("field 'object_id': expected an integer id, got \"tent\""));
  EXPECT_THAT(ParseTask2Answer(R"({"found": false, "reason": 3})", MakeTask2()).status().message(),
              HasSubstr("field 'reason': expected a string"));
}

TEST(ParseAnswerTest, DispatchesOnTheRequestTask) {
  Result<VlmAnswerValue> v = ParseAnswer(R"({"values": [0.3]})", VlmRequest(MakeTask1(1)));
  ASSERT_TRUE(v.ok());
  ASSERT_TRUE(std::holds_alternative<Task1Answer>(*v));
  EXPECT_THAT(std::get<Task1Answer>(*v).values, ElementsAre(0.3));
  Result<VlmAnswerValue> w = ParseAnswer(R"({"values": [0.3]})", VlmRequest(MakeTask0()));
  EXPECT_THAT(w.status().message(), HasSubstr("task0 answer: field 'categories'"));
}

}  // namespace
}  // namespace airhunt::reasoning
