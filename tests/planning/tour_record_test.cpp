#include "airhunt/planning/tour_record.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "airhunt/core/rng.hpp"

namespace airhunt::planning {
namespace {

using ::testing::HasSubstr;

TourRecord RandomRecord(Rng* rng, int n) {
  TourRecord r;
  r.t_s = rng->Uniform(0.0, 900.0);
  r.strategy = TourStrategy::kTwoStage;
  r.two_stage_value_threshold = 0.1 + 0.2;  // not exactly representable in short decimal
  for (int i = 0; i < n; ++i) r.problem.values.push_back(rng->Uniform01());
  for (int i = 0; i < (n + 1) * (n + 1); ++i) {
    r.problem.costs_s.push_back(i % 7 == 0 ? std::numeric_limits<double>::denorm_min() * (i + 1) : rng->Uniform(0.0, 1e6));
  }
  for (int i = n - 1; i >= 0; i -= 2) r.problem.initial_order.push_back(i);
  return r;
}

TEST(TourRecord, FormatThenParseGivesTheSameBits) {
  Rng rng(5);
  for (int n : {0, 1, 7, 40}) {
    const TourRecord in = RandomRecord(&rng, n);
    const std::string line = FormatTourRecord(in);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    const Result<TourRecord> out = ParseTourRecord(line);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    EXPECT_EQ(out->t_s, in.t_s);
    EXPECT_EQ(out->strategy, in.strategy);
    EXPECT_EQ(out->two_stage_value_threshold, in.two_stage_value_threshold);
    EXPECT_EQ(out->problem.values, in.problem.values);
    EXPECT_EQ(out->problem.costs_s, in.problem.costs_s);
    EXPECT_EQ(out->problem.initial_order, in.problem.initial_order);
  }
}

TEST(TourRecord, MalformedLinesNameWhatIsWrong) {
  const std::string good =
      R"({"t_s":1,"strategy":"sgcp","two_stage_value_threshold":0.5,"values":[0.2,0.4],"costs_s":[0,1,2,1,0,3,2,3,0],"initial_order":[1]})";
  ASSERT_TRUE(ParseTourRecord(good).ok());
  const auto error = [](const std::string& line) { return ParseTourRecord(line).status(); };
  EXPECT_EQ(error("{not json").code(), StatusCode::kParseError);
  EXPECT_EQ(error("[1, 2]").code(), StatusCode::kParseError);
  // Each case edits one piece of the good line.
  struct Case {
    const char* find;
    const char* replace_with;
    const char* message;
  };
  const Case cases[] = {
      {"\"costs_s\"", "\"costz\"", "missing field 'costs_s'"},
      {"[0,1,2,1,0,3,2,3,0]", "[0,1,2]", "'costs_s' has 3 entries; 2 values need (n + 1)^2 = 9"},
      {"\"sgcp\"", "\"zigzag\"", "field 'strategy': unknown tour strategy 'zigzag'"},
      {"[1]", "[0,2]", "initial_order[1] = 2 must be a cluster index in [0, 2)"},
      {"[0.2,0.4]", "[0.2,\"x\"]", "values[1] must be a number"},
      {"\"t_s\":1", "\"t_s\":\"1\"", "field 't_s' must be a number"},
  };
  for (const Case& c : cases) {
    std::string line = good;
    const std::size_t at = line.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.find;
    line.replace(at, std::string(c.find).size(), c.replace_with);
    EXPECT_THAT(error(line).message(), HasSubstr(c.message)) << line;
  }
}

TEST(TourRecord, ReadingAFileSkipsBlankLinesAndNamesTheBadOne) {
  Rng rng(9);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "airhunt_tour_record_test.jsonl";
  {
    std::ofstream out(path);
    out << FormatTourRecord(RandomRecord(&rng, 3)) << "\n\n" << FormatTourRecord(RandomRecord(&rng, 5)) << "\n";
  }
  Result<std::vector<TourRecord>> ok = ReadTourRecords(path.string());
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_EQ((*ok)[1].problem.values.size(), 5u);
  {
    std::ofstream out(path, std::ios::app);
    out << "{\"t_s\": 3}\n";
  }
  const Status bad = ReadTourRecords(path.string()).status();
  EXPECT_THAT(bad.message(), HasSubstr(path.string() + ":4: missing field"));
  std::filesystem::remove(path);
  EXPECT_EQ(ReadTourRecords(path.string()).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace airhunt::planning
