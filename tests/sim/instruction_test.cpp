#include "airhunt/sim/instruction.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using world::SurfaceClass;

TEST(ParseInstructionTest, BoatOnTheCanal) {
  const Result<ParsedInstruction> dut = ParseInstruction("the white boat on the canal");
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_EQ(dut->category_name, "boat");
  EXPECT_EQ(dut->category, *world::CategoryFromName("boat"));
  EXPECT_EQ(dut->colour, "white");
  EXPECT_EQ(dut->type, "");
  EXPECT_THAT(dut->surroundings, ElementsAre(SurfaceClass::kWater));
}

TEST(ParseInstructionTest, TrashBinOnTheRoadside) {
  const Result<ParsedInstruction> dut = ParseInstruction("Find a BLACK trash bin on the roadside.");
  ASSERT_TRUE(dut.ok());
  EXPECT_EQ(dut->category_name, "trash_bin");
  EXPECT_EQ(dut->colour, "black");
  EXPECT_THAT(dut->surroundings, ElementsAre(SurfaceClass::kRoad));
}

TEST(ParseInstructionTest, TypeAloneNamesItsCategoryAndLandmarksAreNotTheTarget) {
  const Result<ParsedInstruction> dut = ParseInstruction("the red sedan in the car park near the white fountain");
  ASSERT_TRUE(dut.ok());
  EXPECT_EQ(dut->category_name, "car");
  EXPECT_EQ(dut->type, "sedan");
  EXPECT_EQ(dut->colour, "red");
  EXPECT_THAT(dut->surroundings, ElementsAre(SurfaceClass::kParking));
  EXPECT_THAT(dut->nearby_categories, ElementsAre("fountain"));
}

TEST(ParseInstructionTest, SnakeCaseAndAliasesAreUnderstood) {
  EXPECT_EQ(ParseInstruction("a beach_umbrella on the sand")->category_name, "beach_umbrella");
  EXPECT_EQ(ParseInstruction("the blue trash can by the bench")->category_name, "trash_bin");
  const Result<ParsedInstruction> grey = ParseInstruction("a grey statue in the park");
  EXPECT_EQ(grey->colour, "gray");
  EXPECT_THAT(grey->surroundings, ElementsAre(SurfaceClass::kGrass));
}

TEST(ParseInstructionTest, TextWithoutACategoryIsAClearError) {
  const Result<ParsedInstruction> dut = ParseInstruction("go over there quickly");
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(dut.status().message(), HasSubstr("'go over there quickly'"));
  EXPECT_THAT(dut.status().message(), HasSubstr("no object category recognised"));
  EXPECT_FALSE(ParseInstruction("").ok());
}

// Every category, with its first colour, type and allowed surface, survives a round trip.
TEST(GenerateInstructionTest, RoundTripsThroughTheParserForEveryCategory) {
  world::Scene scene;
  for (int c = 0; c < world::CategoryCount(); ++c) {
    const world::CategoryInfo& info = world::CategoryInfoOf(c);
    world::SceneObject o;
    o.instance_id = static_cast<std::uint32_t>(c + 1);
    o.category = c;
    o.colour = std::string(info.colours[0]);
    o.type = std::string(info.types[0]);
    o.surface = info.allowed[0];
    o.p_W = Vec3d(8.0 * c, 0, 0);
    scene.objects.push_back(o);
  }
  Rng rng(5);
  for (const world::SceneObject& target : scene.objects) {
    for (int trial = 0; trial < 8; ++trial) {
      const std::string text = GenerateInstruction(scene, target, rng);
      const Result<ParsedInstruction> parsed = ParseInstruction(text);
      ASSERT_TRUE(parsed.ok()) << text;
      EXPECT_EQ(parsed->category, target.category) << text;
      EXPECT_EQ(parsed->colour, target.colour) << text;
      EXPECT_EQ(parsed->type, target.type) << text;
      EXPECT_THAT(parsed->surroundings, ElementsAre(target.surface)) << text;
    }
  }
}

TEST(GenerateInstructionTest, UsesColourTypeAndSurroundings) {
  world::Scene scene;
  world::SceneObject boat;
  boat.instance_id = 1;
  boat.category = *world::CategoryFromName("boat");
  boat.colour = "white";
  boat.type = "gondola";
  boat.surface = SurfaceClass::kWater;
  scene.objects.push_back(boat);
  Rng rng(1);
  const std::string text = GenerateInstruction(scene, boat, rng);
  EXPECT_THAT(text, HasSubstr("white gondola boat"));
  EXPECT_THAT(text, testing::AnyOf(HasSubstr("canal"), HasSubstr("water"), HasSubstr("river")));
}

// "look for a orange tent" reads wrong: the indefinite article follows the noun's first sound.
TEST(GenerateInstructionTest, IndefiniteArticleAgreesWithTheNoun) {
  world::Scene scene;
  world::SceneObject tent;
  tent.instance_id = 1;
  tent.category = *world::CategoryFromName("tent");
  tent.colour = "orange";
  world::SceneObject boat = tent;
  boat.instance_id = 2;
  boat.category = *world::CategoryFromName("boat");
  boat.colour = "white";
  boat.p_W = Vec3d(100, 0, 0);
  scene.objects = {tent, boat};
  Rng rng(3);
  int indefinite = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::string t = GenerateInstruction(scene, scene.objects[0], rng);
    const std::string b = GenerateInstruction(scene, scene.objects[1], rng);
    EXPECT_THAT(t, Not(HasSubstr("a orange"))) << t;
    EXPECT_THAT(b, Not(HasSubstr("an white"))) << b;
    if (t.find("an orange") != std::string::npos) ++indefinite;
  }
  EXPECT_GT(indefinite, 0);  // the openings with an article were drawn
}

TEST(GenerateInstructionTest, SameRngStateSameText) {
  world::Scene scene;
  world::SceneObject bin;
  bin.instance_id = 1;
  bin.category = *world::CategoryFromName("trash_bin");
  bin.colour = "black";
  bin.surface = SurfaceClass::kSidewalk;
  world::SceneObject bench = bin;
  bench.instance_id = 2;
  bench.category = *world::CategoryFromName("bench");
  bench.p_W = Vec3d(3, 0, 0);
  scene.objects = {bin, bench};
  Rng a(77), b(77);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(GenerateInstruction(scene, bin, a), GenerateInstruction(scene, bin, b));
}

}  // namespace
}  // namespace airhunt::sim
