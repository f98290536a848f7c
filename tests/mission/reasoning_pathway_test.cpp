#include "airhunt/mission/reasoning_pathway.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "airhunt/reasoning/answer_parser.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/semantic.hpp"

namespace airhunt::mission {
namespace {

using world::SurfaceClass;

reasoning::Image LabelledImage(world::Label fill, int w = 20, int h = 10) {
  reasoning::Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(static_cast<std::size_t>(w * h * 3), 128);
  reasoning::PixelLabels labels;
  labels.class_ids.assign(static_cast<std::size_t>(w * h), fill);
  labels.instance_ids.assign(static_cast<std::size_t>(w * h), 0);
  img.labels = labels;
  return img;
}

SimulatedVlmOptions Exact() {
  SimulatedVlmOptions o;
  o.value_noise = 0.0;
  o.task2_accuracy = 1.0;
  o.tail_probability = 0.0;
  return o;
}

TEST(MatchInstruction, FindsCategoryColourAndSurfaces) {
  const InstructionKeywords kw = MatchInstruction("Fly to the orange tent on the beach");
  EXPECT_EQ(kw.category, *world::CategoryFromName("tent"));
  EXPECT_EQ(kw.colour, "orange");
  ASSERT_EQ(kw.surfaces.size(), 1u);
  EXPECT_EQ(kw.surfaces[0], world::LabelOf(SurfaceClass::kBeach));
}

TEST(MatchInstruction, PrefersTheLongestCategoryName) {
  EXPECT_EQ(MatchInstruction("a blue beach umbrella").category, *world::CategoryFromName("beach_umbrella"));
}

TEST(LabelVlm, Task0NamesTheInstructionsCategoryFirst) {
  LabelVlm dut(Exact(), 1, {});
  const reasoning::VlmRequest req = reasoning::Task0Request{"find the red car on the road", 3};
  const reasoning::BackendReply r = dut.Answer(req, 10.0, {});
  Result<reasoning::VlmAnswerValue> parsed = reasoning::ParseAnswer(r.raw_text, req);
  ASSERT_TRUE(parsed.ok()) << r.raw_text;
  const auto& t0 = std::get<reasoning::Task0Answer>(*parsed);
  ASSERT_FALSE(t0.categories.empty());
  EXPECT_EQ(t0.categories[0], "car");
  ASSERT_TRUE(r.receive_time_s);
  EXPECT_GT(*r.receive_time_s, 10.0);
}

TEST(LabelVlm, Task1ValuesTheNamedSurfaceAboveOthers) {
  LabelVlm dut(Exact(), 1, {});
  reasoning::Task1Request t1;
  t1.instruction = "the tent on the beach";
  t1.keyframes.push_back({1, 0.0, LabelledImage(world::LabelOf(SurfaceClass::kBeach))});
  t1.keyframes.push_back({2, 0.0, LabelledImage(world::LabelOf(SurfaceClass::kRoad))});
  const reasoning::VlmRequest req = t1;
  Result<reasoning::VlmAnswerValue> parsed = reasoning::ParseAnswer(dut.Answer(req, 0.0, {}).raw_text, req);
  ASSERT_TRUE(parsed.ok());
  const auto& values = std::get<reasoning::Task1Answer>(*parsed).values;
  ASSERT_EQ(values.size(), 2u);
  EXPECT_GT(values[0], values[1] + 0.3);
}

TEST(LabelVlm, Task2PicksTheCandidateShowingTheNamedObject) {
  const int tent = *world::CategoryFromName("tent");
  const int car = *world::CategoryFromName("car");
  std::map<std::uint32_t, Appearance> table = {{7, {tent, "orange", ""}}, {9, {car, "red", ""}}};
  LabelVlm dut(Exact(), 1, table);
  reasoning::Image img = LabelledImage(world::LabelOf(SurfaceClass::kBeach));
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) img.labels->instance_ids[static_cast<std::size_t>(y * 20 + x)] = 9;
  for (int y = 0; y < 5; ++y)
    for (int x = 10; x < 15; ++x) img.labels->instance_ids[static_cast<std::size_t>(y * 20 + x)] = 7;
  reasoning::Task2Request t2;
  t2.instruction = "the orange tent";
  t2.keyframes.push_back({{1, 0.0, img},
                          {{100, "car", {0, 0, 5, 5}, 0.9}, {200, "tent", {10, 0, 15, 5}, 0.9}}});
  const reasoning::VlmRequest req = t2;
  Result<reasoning::VlmAnswerValue> parsed = reasoning::ParseAnswer(dut.Answer(req, 0.0, {}).raw_text, req);
  ASSERT_TRUE(parsed.ok());
  const auto& a = std::get<reasoning::Task2Answer>(*parsed);
  EXPECT_TRUE(a.found);
  EXPECT_EQ(a.object_id, 200);
  EXPECT_EQ(a.keyframe_index, 0);
}

TEST(LabelVlm, SameSeedSameAnswers) {
  SimulatedVlmOptions o;  // with noise
  LabelVlm a(o, 42, {});
  LabelVlm b(o, 42, {});
  reasoning::Task1Request t1;
  t1.instruction = "the tent on the beach";
  t1.keyframes.push_back({1, 0.0, LabelledImage(world::LabelOf(SurfaceClass::kBeach))});
  const reasoning::VlmRequest req = t1;
  for (int i = 0; i < 5; ++i) {
    const auto ra = a.Answer(req, i, {});
    const auto rb = b.Answer(req, i, {});
    EXPECT_EQ(ra.raw_text, rb.raw_text);
    EXPECT_EQ(*ra.receive_time_s, *rb.receive_time_s);
  }
}

TEST(ReasoningOptions, ValidateNamesTheBadField) {
  ReasoningOptions o;
  o.coverage_overlap_max = 1.5;
  EXPECT_NE(o.Validate().find("coverage_overlap_max = 1.5"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::mission
