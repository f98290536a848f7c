#include "airhunt/sim/simulated_vlm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/reasoning/answer_parser.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using world::SurfaceClass;

constexpr int kW = 20;
constexpr int kH = 10;

AffinityTable LoadTable() {
  Result<AffinityTable> table = LoadAffinityTableFile(std::string(AIRHUNT_SOURCE_DIR) + "/data/affinity/affinity.yaml");
  if (!table.ok()) ADD_FAILURE() << table.status().ToString();
  return table.ok() ? *table : AffinityTable{};
}

reasoning::Image Blank(SurfaceClass fill) {
  reasoning::Image image;
  image.width = kW;
  image.height = kH;
  image.rgb.assign(3 * kW * kH, 120);
  image.labels = reasoning::PixelLabels{std::vector<std::uint32_t>(kW * kH, world::LabelOf(fill)),
                                        std::vector<std::uint32_t>(kW * kH, 0)};
  return image;
}

void Paint(reasoning::Image& image, int u0, int v0, int u1, int v1, std::uint32_t label, std::uint32_t instance = 0) {
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      image.labels->class_ids[static_cast<std::size_t>(v * kW + u)] = label;
      image.labels->instance_ids[static_cast<std::size_t>(v * kW + u)] = instance;
    }
  }
}

reasoning::Task1Request Task1(const std::string& instruction, const std::vector<reasoning::Image>& images) {
  reasoning::Task1Request r;
  r.instruction = instruction;
  for (std::size_t i = 0; i < images.size(); ++i) r.keyframes.push_back(reasoning::Keyframe{i + 1, 0.0, images[i]});
  return r;
}

std::vector<double> AskTask1(SimulatedVlm& dut, const reasoning::Task1Request& r) {
  const reasoning::BackendReply reply = dut.Answer(r, 0.0, {});
  EXPECT_TRUE(reply.status.ok()) << reply.status.ToString();
  Result<reasoning::Task1Answer> answer = reasoning::ParseTask1Answer(reply.raw_text, r);
  EXPECT_TRUE(answer.ok()) << answer.status().ToString() << "\n" << reply.raw_text;
  return answer.ok() ? answer->values : std::vector<double>{};
}

double Mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
double Stddev(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Affinity file ------------------------------------------------------------------------------

TEST(AffinityTableTest, ProjectFileCoversTheCatalogue) {
  const AffinityTable dut = LoadTable();
  ASSERT_EQ(dut.surface.size(), static_cast<std::size_t>(world::CategoryCount()));
  const int tent = *world::CategoryFromName("tent");
  EXPECT_EQ(dut.SurfaceAffinity(tent, SurfaceClass::kBeach), 0.9);
  EXPECT_EQ(dut.SurfaceAffinity(tent, SurfaceClass::kRoad), 0.05);  // the default
  ASSERT_FALSE(dut.related[static_cast<std::size_t>(tent)].empty());
  EXPECT_EQ(dut.related[static_cast<std::size_t>(tent)][0].first, "beach_umbrella");
}

std::string AllCategoriesYaml(const std::string& first_entry) {
  std::string text = "categories:\n" + first_entry;
  for (int c = 1; c < world::CategoryCount(); ++c) {
    text += "  " + std::string(world::CategoryInfoOf(c).name) + ": {}\n";
  }
  return text;
}

TEST(AffinityTableTest, ErrorsNameTheLineAndTheBadValue) {
  const std::string first(world::CategoryInfoOf(0).name);
  Result<AffinityTable> bad_value = ParseAffinityTable(AllCategoriesYaml("  " + first + ":\n    surfaces: {road: 1.5}\n"), "a.yaml");
  ASSERT_FALSE(bad_value.ok());
  EXPECT_THAT(bad_value.status().message(), HasSubstr("a.yaml:3"));
  EXPECT_THAT(bad_value.status().message(), HasSubstr("1.5 is outside [0, 1]"));
  Result<AffinityTable> bad_surface = ParseAffinityTable(AllCategoriesYaml("  " + first + ":\n    surfaces: {raod: 0.5}\n"), "a.yaml");
  EXPECT_THAT(bad_surface.status().message(), HasSubstr("unknown surface class 'raod'"));
  Result<AffinityTable> bad_category = ParseAffinityTable("categories:\n  tnet: {}\n", "a.yaml");
  EXPECT_THAT(bad_category.status().message(), HasSubstr("a.yaml:2: unknown category 'tnet'"));
  Result<AffinityTable> missing = ParseAffinityTable("categories:\n  tent: {}\n", "a.yaml");
  EXPECT_THAT(missing.status().message(), HasSubstr("has no entry"));
  Result<AffinityTable> bad_key = ParseAffinityTable("categorys: {}\n", "a.yaml");
  EXPECT_THAT(bad_key.status().message(), HasSubstr("unknown key 'categorys'"));
  Result<AffinityTable> not_yaml = ParseAffinityTable("categories: [\n", "a.yaml");
  EXPECT_EQ(not_yaml.status().code(), StatusCode::kParseError);
  EXPECT_EQ(LoadAffinityTableFile("/nonexistent/affinity.yaml").status().code(), StatusCode::kNotFound);
}

// Task 1 calibration -------------------------------------------------------------------------

// Keyframes a drone would take over a beach (sand, some sea and palm trees, sky on top) and over
// a road (asphalt, sidewalk and houses). Their mixtures are drawn at random.
std::vector<reasoning::Image> Scenery(SurfaceClass main, SurfaceClass second, SurfaceClass third, int count, Rng& rng) {
  std::vector<reasoning::Image> images;
  for (int i = 0; i < count; ++i) {
    reasoning::Image image = Blank(main);
    const int sky_rows = static_cast<int>(rng.UniformInt(0, 3));
    Paint(image, 0, 0, kW, sky_rows, 0);
    const int second_cols = static_cast<int>(rng.UniformInt(0, 6));
    Paint(image, 0, sky_rows, second_cols, kH, world::LabelOf(second));
    const int third_cols = static_cast<int>(rng.UniformInt(0, 4));
    Paint(image, kW - third_cols, sky_rows, kW, kH, world::LabelOf(third));
    images.push_back(std::move(image));
  }
  return images;
}

// The calibration of one image's own value: answers not spread by rank (comparative_weight 0).
SimulatedVlmOptions Absolute() {
  SimulatedVlmOptions o;
  o.comparative_weight = 0.0;
  return o;
}

// Comparative answers as data/prompts/task1.txt asks for them.
SimulatedVlmOptions Comparative() {
  SimulatedVlmOptions o;
  o.comparative_weight = 0.5;
  return o;
}

TEST(SimulatedVlmCalibrationTest, TentOnTheBeachScoresBeachAboveRoad) {
  SimulatedVlm dut(Absolute(), 2024, {}, LoadTable());
  Rng rng(3);
  const std::vector<reasoning::Image> beach = Scenery(SurfaceClass::kBeach, SurfaceClass::kWater, SurfaceClass::kTree, 60, rng);
  const std::vector<reasoning::Image> road = Scenery(SurfaceClass::kRoad, SurfaceClass::kSidewalk, SurfaceClass::kBuilding, 60, rng);
  std::vector<double> beach_values, road_values;
  for (int batch = 0; batch < 12; ++batch) {
    const std::vector<reasoning::Image> b(beach.begin() + batch * 5, beach.begin() + batch * 5 + 5);
    const std::vector<reasoning::Image> r(road.begin() + batch * 5, road.begin() + batch * 5 + 5);
    for (double v : AskTask1(dut, Task1("the tent on the beach", b))) beach_values.push_back(v);
    for (double v : AskTask1(dut, Task1("the tent on the beach", r))) road_values.push_back(v);
  }
  ASSERT_EQ(beach_values.size(), 60u);
  ASSERT_EQ(road_values.size(), 60u);
  const double beach_mean = Mean(beach_values), road_mean = Mean(road_values);
  std::printf("calibration 'the tent on the beach': beach keyframes mean %.3f sd %.3f; road keyframes mean %.3f sd %.3f\n",
              beach_mean, Stddev(beach_values), road_mean, Stddev(road_values));
  RecordProperty("beach_mean", std::to_string(beach_mean));
  RecordProperty("road_mean", std::to_string(road_mean));
  EXPECT_GT(beach_mean, road_mean + 0.5);
  // Sand is named (0.95), sea and trees are scaled (0.6 x 0.05, 0.6 x 0.2): beach views are 0.7-0.95.
  EXPECT_GT(beach_mean, 0.7);
  // Road, sidewalk and houses: 0.6 x 0.05 each = 0.03, plus noise clamped at 0.
  EXPECT_LT(road_mean, 0.15);
}

// Figures per surrounding for the report: pure views of one surface, 200 noisy answers each.
TEST(SimulatedVlmCalibrationTest, PerSurroundingFigures) {
  SimulatedVlm dut(Absolute(), 11, {}, LoadTable());
  std::map<SurfaceClass, double> means;
  for (SurfaceClass s : {SurfaceClass::kBeach, SurfaceClass::kGrass, SurfaceClass::kForestFloor, SurfaceClass::kWater,
                         SurfaceClass::kRoad, SurfaceClass::kBuilding}) {
    const reasoning::Task1Request request = Task1("the tent on the beach", {Blank(s), Blank(s), Blank(s), Blank(s)});
    std::vector<double> values;
    for (int i = 0; i < 50; ++i) {
      for (double v : AskTask1(dut, request)) values.push_back(v);
    }
    means[s] = Mean(values);
    std::printf("calibration 'the tent on the beach' over %-12s: mean %.3f sd %.3f (n = %zu)\n",
                std::string(world::NameOf(s)).c_str(), Mean(values), Stddev(values), values.size());
  }
  // Named surface 0.95; grass and forest 0.6 x 0.85; water and road 0.6 x 0.05 (plus clamped noise).
  // Beach: clamping at 1 takes ~0.013 off the 0.95 mean.
  EXPECT_NEAR(means[SurfaceClass::kBeach], 0.94, 0.02);
  EXPECT_NEAR(means[SurfaceClass::kGrass], 0.51, 0.02);
  EXPECT_NEAR(means[SurfaceClass::kForestFloor], 0.51, 0.02);
  EXPECT_GT(means[SurfaceClass::kGrass], means[SurfaceClass::kRoad] + 0.3);
  EXPECT_LT(means[SurfaceClass::kRoad], 0.1);
  EXPECT_LT(means[SurfaceClass::kWater], 0.1);
}

TEST(SimulatedVlmCalibrationTest, NoiseHasTheConfiguredSpread) {
  SimulatedVlmOptions options;
  options.value_noise_stddev = 0.08;
  SimulatedVlm dut(options, 7, {}, LoadTable());
  reasoning::Image half = Blank(SurfaceClass::kBeach);
  Paint(half, 0, 0, kW / 2, kH, world::LabelOf(SurfaceClass::kRoad));
  const reasoning::Task1Request request = Task1("the tent on the beach", {half});
  std::vector<double> values;
  for (int i = 0; i < 600; ++i) values.push_back(AskTask1(dut, request).at(0));
  // Half sand (0.95) and half road (0.6 x 0.05): 0.49.
  const double mean = Mean(values), sd = Stddev(values);
  std::printf("calibration noise: half beach / half road: mean %.4f sd %.4f (configured 0.08, noise-free 0.49)\n", mean, sd);
  EXPECT_NEAR(mean, 0.49, 0.015);
  EXPECT_NEAR(sd, 0.08, 0.01);
  EXPECT_NEAR(*dut.ExpectedValue("the tent on the beach", half), 0.49, 1e-9);
}

TEST(SimulatedVlmCalibrationTest, ASmallShareOfANamedSurfaceIsNoticedWhenPresenceIsOn) {
  SimulatedVlmOptions options;
  options.value_noise_stddev = 0.0;
  // A road view with a strip of sand: 2 of the kW = 20 columns, a tenth of the ground.
  reasoning::Image strip = Blank(SurfaceClass::kRoad);
  Paint(strip, 0, 0, 2, kH, world::LabelOf(SurfaceClass::kBeach));
  const double share = 2.0 / kW;
  const double road = 0.6 * 0.05;
  {
    SimulatedVlm off(options, 7, {}, LoadTable());  // the default: the pixel-share average
    EXPECT_NEAR(*off.ExpectedValue("the tent on the beach", strip), share * 0.95 + (1.0 - share) * road, 1e-9);
  }
  options.named_surface_presence_share = 0.25;  // 2.5 times the strip's share: 40 % present
  {
    SimulatedVlm half(options, 7, {}, LoadTable());
    EXPECT_NEAR(*half.ExpectedValue("the tent on the beach", strip), 0.95 * share / 0.25, 1e-9);
    // Only a surface the instruction names counts: without "on the beach" the average decides.
    // (the affinity table: tent on beach 0.9, on road the default 0.05).
    EXPECT_NEAR(*half.ExpectedValue("a tent", strip), share * 0.9 + (1.0 - share) * 0.05, 1e-9);
    // No sand at all: unchanged.
    EXPECT_NEAR(*half.ExpectedValue("the tent on the beach", Blank(SurfaceClass::kRoad)), road, 1e-9);
  }
  options.named_surface_presence_share = 0.05;  // below the strip's share: fully present
  SimulatedVlm full(options, 7, {}, LoadTable());
  EXPECT_NEAR(*full.ExpectedValue("the tent on the beach", strip), 0.95, 1e-9);
  options.named_surface_presence_share = 1.5;
  EXPECT_THAT(options.Validate(), ::testing::HasSubstr("named_surface_presence_share = 1.5"));
}

TEST(SimulatedVlmCalibrationTest, WithoutNamedSurroundingsTheAffinityTableDecides) {
  SimulatedVlmOptions options;
  options.value_noise_stddev = 0.0;
  SimulatedVlm dut(options, 7, {}, LoadTable());
  EXPECT_NEAR(*dut.ExpectedValue("a tent", Blank(SurfaceClass::kForestFloor)), 0.85, 1e-9);
  EXPECT_NEAR(*dut.ExpectedValue("a tent", Blank(SurfaceClass::kRoad)), 0.05, 1e-9);
  reasoning::Image sky = Blank(SurfaceClass::kRoad);
  Paint(sky, 0, 0, kW, kH, 0);
  EXPECT_NEAR(*dut.ExpectedValue("a tent", sky), options.no_evidence_value, 1e-9);
  reasoning::Image unlabelled = Blank(SurfaceClass::kRoad);
  unlabelled.labels.reset();
  EXPECT_NEAR(*dut.ExpectedValue("a tent", unlabelled), options.no_evidence_value, 1e-9);
}

TEST(SimulatedVlmCalibrationTest, ObjectsInViewRaiseTheValue) {
  SimulatedVlmOptions options;
  options.value_noise_stddev = 0.0;
  AppearanceTable appearance{{3, {"tent", "orange", "dome"}}, {4, {"beach_umbrella", "red", ""}}};
  SimulatedVlm dut(options, 7, appearance, LoadTable());
  reasoning::Image road = Blank(SurfaceClass::kRoad);
  reasoning::Image with_umbrella = road;
  Paint(with_umbrella, 2, 2, 5, 5, world::LabelOfCategory(*world::CategoryFromName("beach_umbrella")), 4);
  reasoning::Image with_tent = road;
  Paint(with_tent, 2, 2, 5, 5, world::LabelOfCategory(*world::CategoryFromName("tent")), 3);
  // 9 of 200 pixels are the umbrella: road term 0.05 over the other 191 + 0.15 x 0.5 bonus.
  EXPECT_NEAR(*dut.ExpectedValue("a tent", with_umbrella), 0.05 + 0.075, 1e-9);
  EXPECT_NEAR(*dut.ExpectedValue("a tent", with_tent), options.target_in_view_value, 1e-9);
}

// Comparative Task 1 (the images of one query scored together, data/prompts/task1.txt) ------

TEST(SimulatedVlmComparativeTest, ScoresKeepTheOrderAreDistinctAndSpread) {
  SimulatedVlmOptions o = Comparative();  // weight 0.5, rank scores 0.1 .. 0.9
  const std::vector<double> own = {0.50, 0.52, 0.48, 0.51, 0.49};  // five equally promising views
  const std::vector<double> s = ComparativeScores(own, o);
  ASSERT_EQ(s.size(), own.size());
  for (std::size_t i = 0; i < own.size(); ++i) {
    for (std::size_t j = 0; j < own.size(); ++j) {
      if (own[i] < own[j]) {
        EXPECT_LT(s[i], s[j]) << i << " " << j;
      }
    }
  }
  // 0.5 x own + 0.5 x (0.1, 0.3, 0.5, 0.7, 0.9): the least promising 0.29, the most 0.71.
  EXPECT_NEAR(s[2], 0.5 * 0.48 + 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(s[1], 0.5 * 0.52 + 0.5 * 0.9, 1e-12);
  EXPECT_NEAR(*std::max_element(s.begin(), s.end()) - *std::min_element(s.begin(), s.end()), 0.42, 1e-12);
  // Equal own values still get distinct answers, in image order.
  const std::vector<double> ties = ComparativeScores({0.3, 0.3, 0.3}, o);
  EXPECT_LT(ties[0], ties[1]);
  EXPECT_LT(ties[1], ties[2]);
  // Weight 0: every image on its own; a single image is never spread.
  o.comparative_weight = 0.0;
  EXPECT_EQ(ComparativeScores(own, o), own);
  EXPECT_EQ(ComparativeScores({0.37}, Comparative()), std::vector<double>{0.37});
}

// What a model shown a beach view beside road views answers: the beach far above the roads,
// further apart than their own values (0.95 against 0.03) scored on their own would be.
TEST(SimulatedVlmComparativeTest, AMixedQueryRanksTheBeachFirst) {
  SimulatedVlm dut(Comparative(), 5, {}, LoadTable());
  const reasoning::Task1Request request =
      Task1("the tent on the beach", {Blank(SurfaceClass::kRoad), Blank(SurfaceClass::kBeach), Blank(SurfaceClass::kRoad),
                                      Blank(SurfaceClass::kBuilding)});
  int beach_first = 0;
  for (int i = 0; i < 200; ++i) {
    const std::vector<double> v = AskTask1(dut, request);
    ASSERT_EQ(v.size(), 4u);
    beach_first += v[1] == *std::max_element(v.begin(), v.end()) ? 1 : 0;
    EXPECT_GT(v[1], 0.7);
  }
  EXPECT_EQ(beach_first, 200);
}

// An image that shows the target itself ranks above an image of its surroundings alone, though a
// named surface filling the view is worth more on its own (0.95 against target_in_view_value 0.9).
TEST(SimulatedVlmComparativeTest, TheTargetInViewRanksAboveItsSurroundings) {
  AppearanceTable appearance{{3, {"tent", "orange", "dome"}}};
  SimulatedVlm dut(Comparative(), 5, appearance, LoadTable());
  reasoning::Image with_tent = Blank(SurfaceClass::kRoad);
  Paint(with_tent, 2, 2, 6, 6, world::LabelOfCategory(*world::CategoryFromName("tent")), 3);
  EXPECT_TRUE(dut.ShowsTargetCategory("the tent on the beach", with_tent));
  EXPECT_FALSE(dut.ShowsTargetCategory("the tent on the beach", Blank(SurfaceClass::kBeach)));
  const reasoning::Task1Request request =
      Task1("the tent on the beach", {Blank(SurfaceClass::kBeach), with_tent, Blank(SurfaceClass::kBeach)});
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> v = AskTask1(dut, request);
    EXPECT_GT(v[1], v[0]);
    EXPECT_GT(v[1], v[2]);
  }
}

TEST(SimulatedVlmComparativeTest, BadComparativeOptionsAreRejected) {
  SimulatedVlmOptions o;
  o.comparative_weight = 1.5;
  EXPECT_THAT(o.Validate(), HasSubstr("comparative_weight"));
  o = SimulatedVlmOptions{};
  o.comparative_low = 0.8;
  o.comparative_high = 0.2;
  EXPECT_THAT(o.Validate(), HasSubstr("comparative_low = 0.8"));
}

// Latency -------------------------------------------------------------------------------------

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(SimulatedVlmLatencyTest, DefaultsFollowThePapersMeasurementsWithTails) {
  SimulatedVlm dut(SimulatedVlmOptions{}, 5, {}, LoadTable());
  const reasoning::Task0Request r0{"the tent on the beach", 3};
  const reasoning::Task1Request r1 = Task1("the tent on the beach", {Blank(SurfaceClass::kBeach)});
  reasoning::Task2Request r2;
  r2.instruction = "the tent on the beach";
  r2.keyframes.push_back(reasoning::TaskKeyframe{reasoning::Keyframe{1, 0.0, Blank(SurfaceClass::kBeach)},
                                                 {reasoning::CandidateObject{1, "tent", {0, 0, 4, 4}, 0.9}}});
  std::vector<double> l0, l1, l2;
  for (int i = 0; i < 2000; ++i) {
    const double send = 100.0 + i;
    l0.push_back(*dut.Answer(r0, send, {}).receive_time_s - send);
    l1.push_back(*dut.Answer(r1, send, {}).receive_time_s - send);
    l2.push_back(*dut.Answer(r2, send, {}).receive_time_s - send);
  }
  const auto slow = [](const std::vector<double>& v) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return x > 6.0; })) / static_cast<double>(v.size());
  };
  std::printf("latency medians: task0 %.2f s, task1 %.2f s, task2 %.2f s; share > 6 s: task1 %.3f, task2 %.3f; max %.2f s\n",
              Median(l0), Median(l1), Median(l2), slow(l1), slow(l2), *std::max_element(l1.begin(), l1.end()));
  EXPECT_NEAR(Median(l0), 1.5, 0.3);
  EXPECT_GT(Median(l1), 3.0);
  EXPECT_LT(Median(l1), 4.0);
  EXPECT_GT(Median(l2), 4.0);
  EXPECT_LT(Median(l2), 5.0);
  EXPECT_NEAR(slow(l1), 0.05, 0.02);
  EXPECT_NEAR(slow(l2), 0.05, 0.02);
  for (const auto* l : {&l0, &l1, &l2}) {
    EXPECT_LE(*std::max_element(l->begin(), l->end()), 10.0);
    EXPECT_GT(*std::min_element(l->begin(), l->end()), 0.0);
  }
}

// Task 0 ---------------------------------------------------------------------------------------

TEST(SimulatedVlmTask0Test, TargetThenLookAlikesThenRelated) {
  SimulatedVlm dut(SimulatedVlmOptions{}, 5, {}, LoadTable());
  const reasoning::Task0Request request{"the orange tent on the beach", 3};
  const reasoning::BackendReply reply = dut.Answer(request, 0.0, {});
  Result<reasoning::Task0Answer> answer = reasoning::ParseTask0Answer(reply.raw_text, request);
  ASSERT_TRUE(answer.ok()) << reply.raw_text;
  // Catalogue: tent's look-alike is beach_umbrella; affinity file: then picnic_table (0.4).
  EXPECT_THAT(answer->categories, ElementsAre("tent", "beach_umbrella", "picnic_table"));
  const reasoning::Task0Request one{"the orange tent on the beach", 1};
  EXPECT_THAT(reasoning::ParseTask0Answer(dut.Answer(one, 0.0, {}).raw_text, one)->categories, ElementsAre("tent"));
}

// Task 2 ---------------------------------------------------------------------------------------

constexpr std::uint32_t kOrangeTent = 3, kUmbrella = 4, kGreenTent = 5, kCar = 6;

AppearanceTable Appearances() {
  return {{kOrangeTent, {"tent", "orange", "dome"}},
          {kUmbrella, {"beach_umbrella", "orange", ""}},
          {kGreenTent, {"tent", "green", "dome"}},
          {kCar, {"car", "red", "sedan"}}};
}

// One keyframe over sand with the orange tent, the umbrella, the green tent and a car side by side
// (4 columns each), a fence at the right; candidates are given by the test.
reasoning::Image Beach() {
  reasoning::Image image = Blank(SurfaceClass::kBeach);
  Paint(image, 0, 4, 4, 8, world::LabelOfCategory(*world::CategoryFromName("tent")), kOrangeTent);
  Paint(image, 4, 4, 8, 8, world::LabelOfCategory(*world::CategoryFromName("beach_umbrella")), kUmbrella);
  Paint(image, 8, 4, 12, 8, world::LabelOfCategory(*world::CategoryFromName("tent")), kGreenTent);
  Paint(image, 12, 4, 16, 8, world::LabelOfCategory(*world::CategoryFromName("car")), kCar);
  Paint(image, 16, 0, 20, 10, world::LabelOf(SurfaceClass::kFence));
  return image;
}

reasoning::CandidateObject Candidate(std::int64_t id, int column) {
  return reasoning::CandidateObject{id, "tent", {static_cast<double>(column), 4.0, column + 4.0, 8.0}, 0.7};
}

reasoning::Task2Request Task2(const std::string& instruction, std::vector<reasoning::CandidateObject> candidates) {
  reasoning::Task2Request r;
  r.instruction = instruction;
  r.keyframes.push_back(reasoning::TaskKeyframe{reasoning::Keyframe{1, 0.0, Beach()}, std::move(candidates)});
  return r;
}

// Share of answers that pick each candidate id (0 = none), over n requests.
std::map<std::int64_t, double> PickRates(SimulatedVlm& dut, const reasoning::Task2Request& request, int n) {
  std::map<std::int64_t, double> rates;
  for (int i = 0; i < n; ++i) {
    const reasoning::BackendReply reply = dut.Answer(request, 0.0, {});
    Result<reasoning::Task2Answer> answer = reasoning::ParseTask2Answer(reply.raw_text, request);
    EXPECT_TRUE(answer.ok()) << reply.raw_text;
    if (!answer.ok()) break;
    rates[answer->found ? answer->object_id : 0] += 1.0 / n;
  }
  return rates;
}

// The test images are 20 px wide: every painted box is "seen large" (q = 1) at the 640 px reference.
TEST(SimulatedVlmTask2Test, TrueMatchSeenLargeIsPickedWithTheConfiguredProbability) {
  SimulatedVlm dut(SimulatedVlmOptions{}, 9, Appearances(), LoadTable());
  auto rates = PickRates(dut, Task2("the orange tent on the beach", {Candidate(11, 0)}), 2000);
  EXPECT_NEAR(rates[11], 0.95, 0.015);
  EXPECT_NEAR(rates[0], 0.05, 0.015);
}

// Which of the test's instances are confusable for this seed, found through the public query.
TEST(SimulatedVlmTask2Test, ConfusabilityIsDrawnOncePerInstanceAtTheConfiguredShare) {
  SimulatedVlm a(SimulatedVlmOptions{}, 21, Appearances(), LoadTable());
  int near_miss = 0, lookalike = 0;
  constexpr int kInstances = 4000;
  for (std::uint64_t id = 1; id <= kInstances; ++id) {
    near_miss += a.IsConfusable(id, true) ? 1 : 0;
    lookalike += a.IsConfusable(id, false) ? 1 : 0;
  }
  EXPECT_NEAR(near_miss / double(kInstances), 0.3, 0.025);
  EXPECT_NEAR(lookalike / double(kInstances), 0.35, 0.025);
  // Fixed by the seed and the instance, not by how many requests came before.
  SimulatedVlm b(SimulatedVlmOptions{}, 21, Appearances(), LoadTable());
  (void)b.Answer(Task2("the orange tent", {Candidate(11, 0)}), 0.0, {});
  SimulatedVlm c(SimulatedVlmOptions{}, 22, Appearances(), LoadTable());
  int same = 0, differ = 0;
  for (std::uint64_t id = 1; id <= 200; ++id) {
    same += a.IsConfusable(id, true) == b.IsConfusable(id, true) ? 1 : 0;
    differ += a.IsConfusable(id, true) != c.IsConfusable(id, true) ? 1 : 0;
  }
  EXPECT_EQ(same, 200);
  EXPECT_GT(differ, 20);
}

// A near-miss or look-alike fools the model only when that instance is confusable, and then at
// the seen-large rate; a non-confusable one never does, however often it is asked about.
TEST(SimulatedVlmTask2Test, OnlyConfusableInstancesFoolItAtTheirRate) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SimulatedVlm dut(SimulatedVlmOptions{}, seed, Appearances(), LoadTable());
    const bool umbrella = dut.IsConfusable(kUmbrella, false);
    const bool green = dut.IsConfusable(kGreenTent, true);
    auto lookalike = PickRates(dut, Task2("the orange tent on the beach", {Candidate(12, 4)}), 200);
    auto near_miss = PickRates(dut, Task2("the orange tent on the beach", {Candidate(13, 8)}), 200);
    if (!umbrella) {
      EXPECT_EQ(lookalike[12], 0.0) << "seed " << seed;
    }
    if (!green) {
      EXPECT_EQ(near_miss[13], 0.0) << "seed " << seed;
    }
    // A fence read as a bridge (surface look-alike, no object in the box): keyed by the candidate.
    reasoning::CandidateObject fence{15, "bridge", {16, 0, 20, 10}, 0.5};
    auto bridge = PickRates(dut, Task2("the brown bridge over the canal", {fence}), 100);
    if (!dut.IsConfusable((std::uint64_t{1} << 63) | 15u, false)) {
      EXPECT_EQ(bridge[15], 0.0) << "seed " << seed;
    }
  }
  // A seed where both are confusable: the seen-large rate p_fooled_large.
  std::uint64_t seed = 1;
  while (!(SimulatedVlm(SimulatedVlmOptions{}, seed, Appearances(), LoadTable()).IsConfusable(kUmbrella, false) &&
           SimulatedVlm(SimulatedVlmOptions{}, seed, Appearances(), LoadTable()).IsConfusable(kGreenTent, true))) {
    ++seed;
    ASSERT_LT(seed, 1000u);
  }
  SimulatedVlm dut(SimulatedVlmOptions{}, seed, Appearances(), LoadTable());
  auto lookalike = PickRates(dut, Task2("the orange tent on the beach", {Candidate(12, 4)}), 4000);
  EXPECT_NEAR(lookalike[12], 0.03, 0.01);
  auto near_miss = PickRates(dut, Task2("the orange tent on the beach", {Candidate(13, 8)}), 4000);
  EXPECT_NEAR(near_miss[13], 0.03, 0.01);
  auto other = PickRates(dut, Task2("the orange tent on the beach", {Candidate(14, 12)}), 2000);
  EXPECT_NEAR(other[14], 0.02, 0.01);
}

// Apparent size: a 64 x 64 image over sand with one square instance; the tests set the reference
// width to 64 px, so pixel counts are apparent sizes as they are (a 640 px image is slow to copy).
constexpr int kWide = 64;
SimulatedVlmOptions WideOptions() {
  SimulatedVlmOptions o;
  o.reference_width_px = kWide;
  return o;
}
reasoning::Image WideBeachWith(std::uint32_t instance, const char* category, int side_px) {
  reasoning::Image image;
  image.width = kWide;
  image.height = kWide;
  image.rgb.assign(3 * kWide * kWide, 120);
  image.labels = reasoning::PixelLabels{std::vector<std::uint32_t>(kWide * kWide, world::LabelOf(SurfaceClass::kBeach)),
                                        std::vector<std::uint32_t>(kWide * kWide, 0)};
  const std::uint32_t label = world::LabelOfCategory(*world::CategoryFromName(category));
  for (int v = 4; v < 4 + side_px; ++v) {
    for (int u = 4; u < 4 + side_px; ++u) {
      image.labels->class_ids[static_cast<std::size_t>(v * kWide + u)] = label;
      image.labels->instance_ids[static_cast<std::size_t>(v * kWide + u)] = instance;
    }
  }
  return image;
}

reasoning::Task2Request WideTask2(std::uint32_t instance, const char* category, int side_px) {
  reasoning::Task2Request r;
  r.instruction = "the orange tent on the beach";
  const double lo = 3.0, hi = 5.0 + side_px;
  r.keyframes.push_back(reasoning::TaskKeyframe{reasoning::Keyframe{1, 0.0, WideBeachWith(instance, category, side_px)},
                                                {reasoning::CandidateObject{31, "tent", {lo, lo, hi, hi}, 0.6}}});
  return r;
}

TEST(SimulatedVlmCalibrationTest, ViewQualityFollowsTheApparentSize) {
  const SimulatedVlmOptions o;
  EXPECT_DOUBLE_EQ(o.ViewQuality(30.0, 640), 0.0);
  EXPECT_DOUBLE_EQ(o.ViewQuality(2000.0, 640), 1.0);
  EXPECT_NEAR(o.ViewQuality(std::sqrt(30.0 * 2000.0), 640), 0.5, 1e-9);
  // The same angular size in a 96 px image covers (96/640)^2 of the pixels.
  EXPECT_NEAR(o.ViewQuality(2000.0 * (96.0 / 640.0) * (96.0 / 640.0), 96), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(o.ViewQuality(0.0, 96), 0.0);
}

TEST(SimulatedVlmCalibrationTest, SmallTargetsAreMissedMoreOftenThanLargeOnes) {
  SimulatedVlm dut(WideOptions(), 5, Appearances(), LoadTable());
  auto small = PickRates(dut, WideTask2(kOrangeTent, "tent", 5), 2000);   // 25 px: q = 0
  auto large = PickRates(dut, WideTask2(kOrangeTent, "tent", 50), 2000);  // 2500 px: q = 1
  EXPECT_NEAR(small[31], 0.6, 0.03);
  EXPECT_NEAR(large[31], 0.95, 0.015);
}

TEST(SimulatedVlmCalibrationTest, ConfusableNearMissFoolsItFarAndNotClose) {
  std::uint64_t seed = 1;
  while (!SimulatedVlm(WideOptions(), seed, Appearances(), LoadTable()).IsConfusable(kGreenTent, true)) {
    ++seed;
    ASSERT_LT(seed, 1000u);
  }
  SimulatedVlm dut(WideOptions(), seed, Appearances(), LoadTable());
  auto far = PickRates(dut, WideTask2(kGreenTent, "tent", 5), 2000);
  auto close = PickRates(dut, WideTask2(kGreenTent, "tent", 50), 2000);
  EXPECT_NEAR(far[31], 0.5, 0.03);
  EXPECT_NEAR(close[31], 0.03, 0.01);
}

TEST(SimulatedVlmTask2Test, WithAllCandidatesTheMatchWinsMostOften) {
  SimulatedVlm dut(SimulatedVlmOptions{}, 9, Appearances(), LoadTable());
  auto rates = PickRates(dut, Task2("the orange tent on the beach",
                                    {Candidate(11, 0), Candidate(12, 4), Candidate(13, 8), Candidate(14, 12)}),
                         2000);
  EXPECT_GT(rates[11], 0.9);
  EXPECT_LT(rates[12] + rates[13], 0.06);
}

TEST(SimulatedVlmTask2Test, ColourDecidesWhichTentMatches) {
  SimulatedVlmOptions options;
  options.p_correct = 1.0;
  options.p_confusable_near_miss = 0.0;
  options.p_confusable_lookalike = 0.0;
  SimulatedVlm dut(options, 9, Appearances(), LoadTable());
  auto green = PickRates(dut, Task2("the green tent on the beach", {Candidate(11, 0), Candidate(13, 8)}), 50);
  EXPECT_DOUBLE_EQ(green[13], 1.0);
  auto orange = PickRates(dut, Task2("the orange tent on the beach", {Candidate(11, 0), Candidate(13, 8)}), 50);
  EXPECT_DOUBLE_EQ(orange[11], 1.0);
}

TEST(SimulatedVlmTask2Test, NamedSurroundingsDecideWhichTentMatches) {
  SimulatedVlmOptions options;
  options.p_correct = 1.0;
  options.p_confusable_near_miss = 0.0;
  options.p_confusable_lookalike = 0.0;
  AppearanceTable appearances = Appearances();
  appearances[kOrangeTent].surface = SurfaceClass::kGrass;
  SimulatedVlm dut(options, 9, appearances, LoadTable());
  auto on_beach = PickRates(dut, Task2("the orange tent on the beach", {Candidate(11, 0)}), 50);
  EXPECT_DOUBLE_EQ(on_beach[0], 1.0);  // an orange tent, but on the grass
  auto on_grass = PickRates(dut, Task2("the orange tent on the grass", {Candidate(11, 0)}), 50);
  EXPECT_DOUBLE_EQ(on_grass[11], 1.0);
  auto anywhere = PickRates(dut, Task2("the orange tent", {Candidate(11, 0)}), 50);
  EXPECT_DOUBLE_EQ(anywhere[11], 1.0);
}

TEST(SimulatedVlmTask2Test, ADistanceLimitIsJudgedFromTheApparentSize) {
  SimulatedVlmOptions options;
  options.p_correct = 1.0;
  options.p_confusable_near_miss = 0.0;
  options.p_confusable_lookalike = 0.0;
  options.distance_log_sigma = 0.0;
  SimulatedVlm dut(options, 9, Appearances(), LoadTable());
  // The orange tent's box is 4 px high in a 20 px wide 90-degree image (focal length 10 px); a
  // tent is 1.6 m high: about 4 m away.
  reasoning::Task2Request request = Task2("the orange tent on the beach", {Candidate(11, 0)});
  request.within_m = 5.0;
  EXPECT_DOUBLE_EQ(PickRates(dut, request, 20)[11], 1.0);
  request.within_m = 3.0;
  EXPECT_DOUBLE_EQ(PickRates(dut, request, 20)[0], 1.0);
  const reasoning::BackendReply reply = dut.Answer(request, 0.0, {});
  EXPECT_THAT(reply.raw_text, HasSubstr("about 4 m away, farther than 3 m")) << reply.raw_text;
  request.within_m = 0.0;  // any distance
  EXPECT_DOUBLE_EQ(PickRates(dut, request, 20)[11], 1.0);

  // With the default error the judgement spreads around the apparent size's 4 m: within 4 m
  // about half the time.
  options.distance_log_sigma = SimulatedVlmOptions{}.distance_log_sigma;
  SimulatedVlm noisy(options, 9, Appearances(), LoadTable());
  request.within_m = 4.0;
  EXPECT_NEAR(PickRates(noisy, request, 2000)[11], 0.5, 0.05);

  options.distance_log_sigma = -1.0;
  EXPECT_THAT(options.Validate(), HasSubstr("distance_log_sigma = -1"));
  options = SimulatedVlmOptions{};
  options.assumed_hfov_deg = 180.0;
  EXPECT_THAT(options.Validate(), HasSubstr("assumed_hfov_deg = 180"));
}

// Determinism, errors, dispatcher ---------------------------------------------------------------

TEST(SimulatedVlmTest, SameSeedSameAnswers) {
  SimulatedVlm a(SimulatedVlmOptions{}, 42, Appearances(), LoadTable());
  SimulatedVlm b(SimulatedVlmOptions{}, 42, Appearances(), LoadTable());
  SimulatedVlm c(SimulatedVlmOptions{}, 43, Appearances(), LoadTable());
  const reasoning::Task1Request r1 = Task1("the tent on the beach", {Beach(), Blank(SurfaceClass::kRoad)});
  const reasoning::Task2Request r2 = Task2("the orange tent", {Candidate(11, 0), Candidate(12, 4)});
  bool differs = false;
  for (int i = 0; i < 20; ++i) {
    const reasoning::VlmRequest request = i % 2 == 0 ? reasoning::VlmRequest(r1) : reasoning::VlmRequest(r2);
    const reasoning::BackendReply ra = a.Answer(request, i, {}), rb = b.Answer(request, i, {}), rc = c.Answer(request, i, {});
    EXPECT_EQ(ra.raw_text, rb.raw_text);
    EXPECT_EQ(*ra.receive_time_s, *rb.receive_time_s);
    differs = differs || ra.raw_text != rc.raw_text || *ra.receive_time_s != *rc.receive_time_s;
  }
  EXPECT_TRUE(differs);
}

TEST(SimulatedVlmTest, UnreadableInstructionIsRejectedLikeABadRequest) {
  SimulatedVlm dut(SimulatedVlmOptions{}, 1, {}, LoadTable());
  const reasoning::BackendReply reply = dut.Answer(reasoning::Task0Request{"fly around a bit", 3}, 2.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(reply.status.message(), HasSubstr("no object category recognised"));
  ASSERT_TRUE(reply.receive_time_s.has_value());
  EXPECT_GT(*reply.receive_time_s, 2.0);
}

TEST(SimulatedVlmTest, BadOptionsThrow) {
  SimulatedVlmOptions o;
  o.p_correct = 1.2;
  EXPECT_THAT(o.Validate(), HasSubstr("p_correct = 1.2"));
  EXPECT_THROW(SimulatedVlm(o, 1, {}, LoadTable()), std::invalid_argument);
  o = SimulatedVlmOptions{};
  o.task1_latency.median_s = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("task1_latency.median_s = -1"));
  EXPECT_THROW(SimulatedVlm(SimulatedVlmOptions{}, 1, {}, AffinityTable{}), std::invalid_argument);
  SimulatedVlmOptions loaded;
  ASSERT_TRUE(LoadOptionsFromYaml("p_correct: 0.7\ntask2_latency:\n  median_s: 6\n", "v.yaml", &loaded).ok());
  EXPECT_EQ(loaded.p_correct, 0.7);
  EXPECT_EQ(loaded.task2_latency.median_s, 6.0);
}

TEST(SimulatedVlmTest, DispatcherDeliversItsAnswersAtTheSimulatedTime) {
  SimClock clock;
  reasoning::VlmDispatcher dispatcher(std::make_unique<SimulatedVlm>(SimulatedVlmOptions{}, 3, Appearances(), LoadTable()),
                                      clock, reasoning::DispatcherOptions{});
  const reasoning::Ticket t0 = dispatcher.Submit(reasoning::Task0Request{"the orange tent on the beach", 3}, 10.0);
  const reasoning::Ticket t1 = dispatcher.Submit(Task1("the orange tent on the beach", {Beach()}), 10.0);
  EXPECT_TRUE(dispatcher.Poll(10.5).empty());
  std::vector<reasoning::VlmAnswer> answers = dispatcher.Poll(30.0);
  ASSERT_EQ(answers.size(), 2u);
  for (const reasoning::VlmAnswer& a : answers) {
    EXPECT_TRUE(a.ok()) << a.error.ToString();
    EXPECT_GT(a.receive_time_s, 10.0);
  }
  EXPECT_TRUE(answers[0].ticket == t0 || answers[1].ticket == t0);
  EXPECT_TRUE(answers[0].ticket == t1 || answers[1].ticket == t1);
}

}  // namespace
}  // namespace airhunt::sim
