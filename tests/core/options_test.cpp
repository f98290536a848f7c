#include "airhunt/core/options.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace airhunt {
namespace {

using ::testing::HasSubstr;

enum class Mode { kFast, kCareful };

struct InnerOptions {
  double hit_probability = 0.7;
  std::vector<double> radii_m = {2.0, 4.0};
};

struct DemoOptions {
  double voxel_size_m = 0.25;
  int max_iterations = 100;
  std::uint64_t seed = 1;
  bool verbose = false;
  std::string name = "demo";
  std::vector<std::string> categories = {"car"};
  Mode mode = Mode::kFast;
  InnerOptions inner;
};

void VisitFields(FieldVisitor& v, InnerOptions& o) {
  v.Field("hit_probability", &o.hit_probability, "probability of a hit");
  v.Field("radii_m", &o.radii_m, "ring radii [m]");
}

void VisitFields(FieldVisitor& v, DemoOptions& o) {
  v.Field("voxel_size_m", &o.voxel_size_m, "edge of a voxel [m]");
  v.Field("max_iterations", &o.max_iterations);
  v.Field("seed", &o.seed);
  v.Field("verbose", &o.verbose);
  v.Field("name", &o.name);
  v.Field("categories", &o.categories);
  v.Enum("mode", &o.mode, {{"fast", Mode::kFast}, {"careful", Mode::kCareful}});
  v.Section("inner", &o.inner, "nested options");
}

TEST(LoadOptionsFromYaml, OverwritesOnlyGivenFields) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml(
      "voxel_size_m: 0.5\nmode: careful\ninner:\n  radii_m: [1, 2, 3]\ncategories: [boat, tent]\n", "t.yaml",
      &dut);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(dut.voxel_size_m, 0.5);
  EXPECT_EQ(dut.mode, Mode::kCareful);
  EXPECT_EQ(dut.inner.radii_m, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(dut.categories, (std::vector<std::string>{"boat", "tent"}));
  EXPECT_EQ(dut.max_iterations, 100);
  EXPECT_EQ(dut.inner.hit_probability, 0.7);
}

TEST(LoadOptionsFromYaml, EmptyDocumentKeepsDefaults) {
  DemoOptions dut;
  ASSERT_TRUE(LoadOptionsFromYaml("", "empty.yaml", &dut).ok());
  EXPECT_EQ(dut.voxel_size_m, 0.25);
}

TEST(LoadOptionsFromYaml, UnknownKeyNamesPathAndLine) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("voxel_size_m: 0.5\ninner:\n  hit_prob: 0.9\n", "cfg.yaml", &dut);
  ASSERT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("cfg.yaml: key 'inner.hit_prob' (line 3): unknown key"));
  EXPECT_THAT(s.message(), HasSubstr("hit_probability"));
}

TEST(LoadOptionsFromYaml, WrongTypeNamesPathLineAndValue) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("max_iterations: 3.5\n", "cfg.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("key 'max_iterations' (line 1): expected an integer, got '3.5'"));
  EXPECT_EQ(dut.max_iterations, 100);
}

TEST(LoadOptionsFromYaml, RejectsNegativeUnsignedAndBadBool) {
  DemoOptions dut;
  EXPECT_THAT(LoadOptionsFromYaml("seed: -4\n", "", &dut).message(),
              HasSubstr("expected a non-negative integer, got '-4'"));
  EXPECT_THAT(LoadOptionsFromYaml("verbose: maybe\n", "", &dut).message(), HasSubstr("expected a boolean"));
}

// Regression (issue 23): a repeated key was accepted and the first value silently won.
TEST(LoadOptionsFromYaml, DuplicateKeyNamesKeyAndBothLines) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("voxel_size_m: 0.5\ninner:\n  hit_probability: 0.1\n  hit_probability: 0.9\n"
                                       "voxel_size_m: 0.75\n",
                                       "dup.yaml", &dut);
  ASSERT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("dup.yaml: key 'inner.hit_probability' (line 4): duplicate key (first at line 3)"));
  EXPECT_THAT(s.message(), HasSubstr("dup.yaml: key 'voxel_size_m' (line 5): duplicate key (first at line 1)"));
  EXPECT_EQ(dut.voxel_size_m, 0.25);  // nothing was read
}

TEST(LoadOptionsFromYaml, DuplicateKeyInAnotherSectionIsAnErrorToo) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("other:\n  a: 1\n  a: 2\ninner:\n  hit_probability: 0.1\n", "d.yaml", &dut,
                                       "inner");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("key 'other.a' (line 3): duplicate key"));
}

// Regression (issue 23): 500 000 unknown keys printed 194 MB of errors.
TEST(LoadOptionsFromYaml, ManyErrorsAreSummarised) {
  std::string yaml;
  for (int i = 0; i < 5000; ++i) yaml += "unknown_" + std::to_string(i) + ": 1\n";
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml(yaml, "many.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("... and 4980 more errors"));
  EXPECT_LT(s.message().size(), 20000u);
}

TEST(LoadOptionsFromYaml, RejectsSeedsOutsideUnsigned64) {
  DemoOptions dut;
  EXPECT_THAT(LoadOptionsFromYaml("seed: 18446744073709551616\n", "", &dut).message(),
              HasSubstr("expected a non-negative integer, got '18446744073709551616'"));
  EXPECT_THAT(LoadOptionsFromYaml("seed: 1.5\n", "", &dut).message(), HasSubstr("expected a non-negative integer"));
  EXPECT_THAT(LoadOptionsFromYaml("seed: 1e3\n", "", &dut).message(), HasSubstr("expected a non-negative integer"));
  ASSERT_TRUE(LoadOptionsFromYaml("seed: 18446744073709551615\n", "", &dut).ok());
  EXPECT_EQ(dut.seed, 18446744073709551615ULL);
}

TEST(LoadOptionsFromYaml, RejectsBadEnumListingChoices) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("mode: reckless\n", "c.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("key 'mode' (line 1): 'reckless' is not one of: fast, careful"));
}

TEST(LoadOptionsFromYaml, RejectsBadListElementWithIndex) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("inner:\n  radii_m: [1, x, 3]\n", "c.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("key 'inner.radii_m[1]' (line 2): expected a list of numbers, got 'x'"));
}

TEST(LoadOptionsFromYaml, SectionThatIsNotAMappingIsAnError) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("inner: 3\n", "c.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("key 'inner' (line 1): expected a mapping of options"));
}

TEST(LoadOptionsFromYaml, SyntaxErrorGivesLine) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("a: 1\nb: [1, 2\n", "bad.yaml", &dut);
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_THAT(s.message(), HasSubstr("bad.yaml: YAML syntax error at line"));
}

TEST(LoadOptionsFromYaml, ReadsOneTopLevelSection) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml("other: {x: 1}\ndemo:\n  max_iterations: 7\n", "all.yaml", &dut, "demo");
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(dut.max_iterations, 7);
  const Status bad = LoadOptionsFromYaml("demo:\n  nope: 1\n", "all.yaml", &dut, "demo");
  EXPECT_THAT(bad.message(), HasSubstr("key 'demo.nope' (line 2): unknown key"));
}

TEST(DumpOptionsToYaml, RoundTripsEveryField) {
  DemoOptions original;
  original.voxel_size_m = 0.1 + 0.2;  // not exactly representable in short decimal
  original.max_iterations = -5;
  original.seed = 18446744073709551615ULL;
  original.verbose = true;
  original.name = "with: colon";
  original.categories = {"a b", "c"};
  original.mode = Mode::kCareful;
  original.inner.radii_m = {};
  const std::string yaml = DumpOptionsToYaml(original);
  EXPECT_THAT(yaml, HasSubstr("# edge of a voxel [m]"));
  DemoOptions dut;
  const Status s = LoadOptionsFromYaml(yaml, "dump", &dut);
  ASSERT_TRUE(s.ok()) << s.ToString() << "\n" << yaml;
  EXPECT_EQ(dut.voxel_size_m, original.voxel_size_m);
  EXPECT_EQ(dut.max_iterations, -5);
  EXPECT_EQ(dut.seed, original.seed);
  EXPECT_TRUE(dut.verbose);
  EXPECT_EQ(dut.name, "with: colon");
  EXPECT_EQ(dut.categories, original.categories);
  EXPECT_EQ(dut.mode, Mode::kCareful);
  EXPECT_TRUE(dut.inner.radii_m.empty());
}

// What a person reads in `airhunt run --print-config`: "0.7", not "0.69999999999999996", and a
// section's doc on its key's line (not appended to the previous field's line).
TEST(DumpOptionsToYaml, WritesShortDecimalsAndSectionDocsOnTheirKeysLine) {
  DemoOptions defaults;
  const std::string yaml = DumpOptionsToYaml(defaults);
  EXPECT_THAT(yaml, HasSubstr("voxel_size_m: 0.25  # edge of a voxel [m]\n"));
  EXPECT_THAT(yaml, HasSubstr("\ninner:  # nested options\n"));
  EXPECT_THAT(yaml, HasSubstr("hit_probability: 0.7  # probability of a hit\n"));
}

TEST(HashOptions, ChangesWithAnyField) {
  const DemoOptions a;
  DemoOptions b;
  EXPECT_EQ(HashOptions(a), HashOptions(b));
  b.inner.hit_probability = 0.71;
  EXPECT_NE(HashOptions(a), HashOptions(b));
  DemoOptions c;
  c.mode = Mode::kCareful;
  EXPECT_NE(HashOptions(a), HashOptions(c));
}

// A config that sets a nested struct's field itself, and once spelled a key differently
// (STYLE.md habit 15: no knob without effect; issue 22).
struct RetiringOptions {
  DemoOptions demo;
  double speed_m_s = 2.0;
};
void VisitFields(FieldVisitor& v, RetiringOptions& o) {
  v.Retire("demo.inner.hit_probability", "removed: the sensor model sets it (sensor.p_hit)");
  v.Retire("speed_mps", "renamed: use speed_m_s");
  v.Section("demo", &o.demo);
  v.Field("speed_m_s", &o.speed_m_s);
}

TEST(Retire, AValueAtARetiredKeyIsRefusedWithItsMessageNamingTheReplacement) {
  RetiringOptions dut;
  const Status s = LoadOptionsFromYaml("demo:\n  inner:\n    hit_probability: 0.9\n", "r.yaml", &dut);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "r.yaml: key 'demo.inner.hit_probability' (line 3): removed: the sensor model sets it (sensor.p_hit)");
  EXPECT_EQ(dut.demo.inner.hit_probability, 0.7) << "not read";
  const Status renamed = LoadOptionsFromYaml("speed_mps: 3\n", "r.yaml", &dut);
  EXPECT_EQ(renamed.message(), "r.yaml: key 'speed_mps' (line 1): renamed: use speed_m_s");
  EXPECT_TRUE(LoadOptionsFromYaml("speed_m_s: 3\ndemo:\n  inner:\n    radii_m: [1]\n", "r.yaml", &dut).ok());
  EXPECT_EQ(dut.speed_m_s, 3.0);
}

TEST(Retire, OtherKeysStayUnknownAndTheRetiredOnesAreNotListedAsKnown) {
  RetiringOptions dut;
  const Status s = LoadOptionsFromYaml("demo:\n  inner:\n    hit_probabilty: 0.9\n", "r.yaml", &dut);
  EXPECT_THAT(s.message(), HasSubstr("key 'demo.inner.hit_probabilty' (line 3): unknown key; known keys here: radii_m"));
}

TEST(Retire, ARetiredFieldIsNeitherWrittenNorHashed) {
  RetiringOptions dut;
  const std::string yaml = DumpOptionsToYaml(dut);
  EXPECT_EQ(yaml.find("hit_probability"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("radii_m"), std::string::npos) << yaml;
  RetiringOptions other;
  other.demo.inner.hit_probability = 0.1;  // what the enclosing config would set itself
  EXPECT_EQ(HashOptions(dut), HashOptions(other));
  other.demo.inner.radii_m = {1.0};
  EXPECT_NE(HashOptions(dut), HashOptions(other));
  // The same struct visited on its own keeps the field.
  EXPECT_NE(DumpOptionsToYaml(dut.demo).find("hit_probability"), std::string::npos);
}

TEST(FieldError, IsNameEqualsValueColonWhy) {
  EXPECT_EQ(FieldError("rate_hz", 1e9, "must be in (0, 100]"), "rate_hz = 1e+09: must be in (0, 100]");
  EXPECT_EQ(FieldError("radius_m", -0.25, "must be > 0"), "radius_m = -0.25: must be > 0");
  EXPECT_EQ(ProbabilityError("p", 0.5), "");
  EXPECT_EQ(ProbabilityError("p", 2.0), "p = 2: must be in [0, 1]");
}

TEST(LoadOptionsFromYamlFile, MissingFileIsNotFound) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYamlFile("/nonexistent/airhunt.yaml", &dut);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_THAT(s.message(), HasSubstr("/nonexistent/airhunt.yaml"));
}

// Regression (issue 23): a directory opened as an empty stream and read as an empty config.
TEST(LoadOptionsFromYamlFile, DirectoryIsNamedAsADirectory) {
  DemoOptions dut;
  const Status s = LoadOptionsFromYamlFile(::testing::TempDir(), &dut);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("is a directory, not a file"));
}

TEST(LoadOptionsFromYamlFile, ReadsFile) {
  const std::string path = ::testing::TempDir() + "/airhunt_options_test.yaml";
  {
    std::ofstream out(path);
    out << "name: from-file\n";
  }
  DemoOptions dut;
  ASSERT_TRUE(LoadOptionsFromYamlFile(path, &dut).ok());
  EXPECT_EQ(dut.name, "from-file");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace airhunt
