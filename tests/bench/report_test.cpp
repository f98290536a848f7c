#include "airhunt/bench/report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench_test_util.hpp"

namespace airhunt::bench {
namespace {

using sim::FailureReason;
using testing::FreshDir;

const StoreIdentity kId{"tiny", 3, "abcd", "cfg"};

RunRecord Row(const std::string& method, const std::string& family, int run, FailureReason failure, double dtg,
              double ft) {
  RunRecord r;
  r.key = {family + "-00", method, run};
  r.family = family;
  r.target_category = "car";
  r.metrics.failure = failure;
  r.metrics.success = failure == FailureReason::kSuccess;
  r.metrics.oracle_success = r.metrics.success || dtg < 10;
  r.metrics.spl = r.metrics.success ? 0.5 : 0.0;
  r.metrics.dtg_m = dtg;
  r.metrics.ft_s = ft;
  r.timings_ms = {{"global", 20.0 + run}};
  r.value_signal = {{"precedence_share", 0.5 + 0.25 * run}};
  if (r.metrics.success) r.value_signal["auroc_end"] = 0.9;  // undefined in the others
  r.value_signal["bearing_auroc_init"] = 0.25 + 0.5 * run;
  return r;
}

// airhunt: 3 successes and 1 collision; geometric: 2 max_steps.
std::vector<RunRecord> TinyRows() {
  return {Row("airhunt", "downtown", 0, FailureReason::kSuccess, 2, 100),
          Row("airhunt", "downtown", 1, FailureReason::kSuccess, 4, 120),
          Row("airhunt", "venice", 0, FailureReason::kSuccess, 3, 110),
          Row("airhunt", "venice", 1, FailureReason::kCollision, 50, 30),
          Row("geometric", "downtown", 0, FailureReason::kMaxSteps, 80, 400),
          Row("geometric", "downtown", 1, FailureReason::kMaxSteps, 60, 500)};
}

TEST(ReportTest, MeanWithCiUsesStudentT) {
  const MeanCi dut = MeanWithCi({0, 1, 1, 0});
  EXPECT_DOUBLE_EQ(dut.mean, 0.5);
  // s = sqrt(1/3), t(0.975, 3) = 3.182: 3.182 * 0.57735 / 2.
  EXPECT_NEAR(dut.ci95, 3.182 * std::sqrt(1.0 / 3.0) / 2.0, 1e-9);
  EXPECT_NEAR(dut.lo, 0.5 - dut.ci95, 1e-12);
  EXPECT_NEAR(dut.hi, 0.5 + dut.ci95, 1e-12);
  EXPECT_DOUBLE_EQ(MeanWithCi({7}).ci95, 0.0);
  EXPECT_DOUBLE_EQ(MeanWithCi({}).mean, 0.0);
}

TEST(ReportTest, MeanWithCiStaysInsideTheMetricRange) {
  // SPL-like values near 0: the t interval 0.1 ± 0.318·... would go below 0.
  const MeanCi dut = MeanWithCi({0.0, 0.0, 0.0, 0.4}, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(dut.mean, 0.1);
  EXPECT_DOUBLE_EQ(dut.lo, 0.0);
  // s = 0.2, half = 3.182 · 0.2 / 2 = 0.3182 → hi = 0.4182, reported half width (hi - lo) / 2.
  EXPECT_NEAR(dut.hi, 0.1 + 3.182 * 0.2 / 2.0, 1e-9);
  EXPECT_NEAR(dut.ci95, dut.hi / 2.0, 1e-12);
}

TEST(ReportTest, ProportionUsesTheWilsonInterval) {
  // Published Wilson 95 % intervals: 1 of 8 → [0.0224, 0.4709]; 0 of 10 → [0, 0.2775];
  // 10 of 10 → [0.7225, 1].
  const MeanCi one_of_eight = ProportionWithCi(1, 8);
  EXPECT_DOUBLE_EQ(one_of_eight.mean, 0.125);
  EXPECT_NEAR(one_of_eight.lo, 0.0224, 5e-4);
  EXPECT_NEAR(one_of_eight.hi, 0.4709, 5e-4);
  EXPECT_NEAR(one_of_eight.ci95, (0.4709 - 0.0224) / 2.0, 5e-4);
  const MeanCi none = ProportionWithCi(0, 10);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 5e-4);
  const MeanCi all = ProportionWithCi(10, 10);
  EXPECT_NEAR(all.lo, 0.7225, 5e-4);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_DOUBLE_EQ(ProportionWithCi(0, 0).mean, 0.0);
}

TEST(ReportTest, SummaryGroupsByMethodAndFamily) {
  const BenchSummary dut = Summarize(kId, TinyRows());
  ASSERT_EQ(dut.methods.size(), 2u);
  const GroupSummary& a = dut.methods[0];
  EXPECT_EQ(a.method, "airhunt");
  EXPECT_EQ(a.n_runs, 4);
  EXPECT_DOUBLE_EQ(a.sr.mean, 0.75);
  EXPECT_DOUBLE_EQ(a.dtg_m.mean, (2 + 4 + 3 + 50) / 4.0);
  EXPECT_DOUBLE_EQ(a.ft_s.mean, 90.0);
  EXPECT_EQ(a.failures[static_cast<std::size_t>(FailureReason::kSuccess)], 3);
  EXPECT_EQ(a.failures[static_cast<std::size_t>(FailureReason::kCollision)], 1);
  EXPECT_DOUBLE_EQ(a.timings_ms.at("global").mean, 20.5);
  ASSERT_EQ(dut.per_family.size(), 3u);  // airhunt×{downtown, venice}, geometric×downtown
  EXPECT_EQ(dut.per_family[1].family, "venice");
  EXPECT_DOUBLE_EQ(dut.per_family[1].sr.mean, 0.5);
}

TEST(ReportTest, SummaryJsonHoldsTheContractKeys) {
  const nlohmann::json j = SummaryToJson(Summarize(kId, TinyRows()));
  const auto& a = j.at("methods").at("airhunt");
  for (const char* key : {"sr", "osr", "spl", "dtg_m", "ft_s", "sr_ci95", "osr_ci95", "spl_ci95", "dtg_m_ci95",
                          "ft_s_ci95", "sr_ci95_lo", "sr_ci95_hi", "n_runs", "failures"}) {
    EXPECT_TRUE(a.contains(key)) << key;
  }
  EXPECT_EQ(a.at("n_runs").get<int>(), 4);
  EXPECT_DOUBLE_EQ(a.at("sr").get<double>(), 0.75);
  EXPECT_EQ(j.at("methods").at("geometric").at("failures").at("max_steps").get<int>(), 2);
  EXPECT_EQ(j.at("suite").get<std::string>(), "tiny");
}

TEST(ReportTest, MarkdownHasEveryTableAndThePaperNumbers) {
  const std::string md = ReportMarkdown(Summarize(kId, TinyRows()));
  for (const char* heading : {"## Overall", "## Ablation", "## Computation time", "## Per family", "## Failure breakdown"}) {
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  }
  // 3 of 4 successes: Wilson [30.06 %, 95.44 %] (hand computed).
  EXPECT_NE(md.find("| airhunt | 4 | 75.0 [30.1, 95.4] | "), std::string::npos) << md;
  EXPECT_NE(md.find("| airhunt (paper) | — | 73.1 | 80.5 | 42.0 | 11.6 | 120.8 |"), std::string::npos);
  EXPECT_NE(md.find("| venice | airhunt | 2 | 50.0 [9.5, 90.5] | "), std::string::npos) << md;
  EXPECT_NE(md.find("| geometric | 0 | 0 | 2 | 0 | 0 |"), std::string::npos);
}

// Runs flown with diagnostics.oracle_value carry oracle_value_answers > 0; the report says so
// before any table, naming the method, and says nothing of the kind for real runs.
TEST(ReportTest, OracleValueRunsAreFlaggedAsGroundTruth) {
  EXPECT_EQ(ReportMarkdown(Summarize(kId, TinyRows())).find("GROUND TRUTH"), std::string::npos);
  std::vector<RunRecord> rows = TinyRows();
  for (RunRecord& r : rows) r.value_signal["oracle_value_answers"] = r.key.method == "airhunt" ? 7.0 : 0.0;
  const std::string md = ReportMarkdown(Summarize(kId, rows));
  const std::size_t flag = md.find("**GROUND TRUTH: `airhunt` ran with `diagnostics.oracle_value`**");
  ASSERT_NE(flag, std::string::npos) << md;
  EXPECT_LT(flag, md.find("## Overall"));
  EXPECT_EQ(md.find("GROUND TRUTH: `geometric`"), std::string::npos);
}

TEST(ReportTest, McNemarExactPMatchesTheBinomialTail) {
  EXPECT_DOUBLE_EQ(McNemarExactP(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(McNemarExactP(4, 4), 1.0);
  EXPECT_NEAR(McNemarExactP(3, 0), 0.25, 1e-12);          // 2 / 2^3
  EXPECT_NEAR(McNemarExactP(0, 10), 2.0 / 1024.0, 1e-12);
  EXPECT_NEAR(McNemarExactP(8, 2), 2.0 * 56.0 / 1024.0, 1e-12);  // 2 (1 + 10 + 45) / 2^10
  EXPECT_LT(McNemarExactP(300, 200), 1e-5);                 // large n stays finite
}

// Success paired by (episode, run): downtown-00 run 0 and run 1 both succeed for airhunt and fail
// for geometric; the venice runs have no geometric partner.
TEST(ReportTest, PairedSuccessAndValueSignalAreSummarised) {
  const BenchSummary dut = Summarize(kId, TinyRows());
  ASSERT_EQ(dut.paired.size(), 1u);
  EXPECT_EQ(dut.paired[0].first, "airhunt");
  EXPECT_EQ(dut.paired[0].second, "geometric");
  EXPECT_EQ(dut.paired[0].pairs, 2);
  EXPECT_EQ(dut.paired[0].only_first, 2);
  EXPECT_EQ(dut.paired[0].only_second, 0);
  EXPECT_DOUBLE_EQ(dut.paired[0].p_value, 0.5);
  const GroupSummary& a = dut.methods[0];
  EXPECT_EQ(a.value_signal.at("auroc_end").n, 3);  // the collision run has none
  EXPECT_DOUBLE_EQ(a.value_signal.at("auroc_end").mean, 0.9);
  EXPECT_DOUBLE_EQ(a.value_signal.at("precedence_share").mean, 0.625);
  const nlohmann::json j = SummaryToJson(dut);
  EXPECT_EQ(j.at("paired_success").at(0).at("only_first").get<int>(), 2);
  EXPECT_EQ(j.at("methods").at("airhunt").at("value_signal").at("auroc_end").at("n").get<int>(), 3);
  const std::string md = ReportMarkdown(dut);
  EXPECT_NE(md.find("| airhunt | geometric | 2 | 2 | 0 | 0.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| airhunt | — | 0.900 (3) | 0.500 (4) | — | 0.625 (4) |"), std::string::npos) << md;
}

TEST(ReportTest, FailureChartBarsAreSplitByReasonInProportion) {
  const Image dut = FailureChart(Summarize(kId, TinyRows()));
  EXPECT_EQ(dut.width, kChartWidth);
  EXPECT_EQ(dut.height, kChartMargin + 2 * (kChartBarHeight + kChartMargin));
  const int bar = kChartWidth - 2 * kChartMargin;
  const int y0 = kChartMargin + kChartBarHeight / 2;
  // airhunt: first three quarters success, last quarter collision.
  EXPECT_EQ(dut.At(kChartMargin + 1, y0), FailureColour(FailureReason::kSuccess));
  EXPECT_EQ(dut.At(kChartMargin + bar * 3 / 4 - 2, y0), FailureColour(FailureReason::kSuccess));
  EXPECT_EQ(dut.At(kChartMargin + bar * 3 / 4 + 2, y0), FailureColour(FailureReason::kCollision));
  EXPECT_EQ(dut.At(kChartMargin + bar - 1, y0), FailureColour(FailureReason::kCollision));
  // geometric: all max_steps; margins and gaps stay white.
  const int y1 = y0 + kChartBarHeight + kChartMargin;
  EXPECT_EQ(dut.At(kChartMargin + 1, y1), FailureColour(FailureReason::kMaxSteps));
  EXPECT_EQ(dut.At(kChartMargin + bar - 1, y1), FailureColour(FailureReason::kMaxSteps));
  const std::array<std::uint8_t, 3> white = {255, 255, 255};
  EXPECT_EQ(dut.At(kChartMargin / 2, y0), white);
  EXPECT_EQ(dut.At(kChartWidth / 2, kChartMargin + kChartBarHeight + kChartMargin / 2), white);
}

TEST(ReportTest, WriteReportWritesTheThreeFilesFromAStore) {
  const std::string dir = FreshDir("a");
  {
    auto store = std::move(Store::Open(dir, kId)).value();
    for (const RunRecord& r : TinyRows()) ASSERT_TRUE(store->Insert(r).ok());
  }
  const auto dut = WriteReport(dir);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  namespace fs = std::filesystem;
  for (const char* f : {"report.md", "summary.json", "failure_breakdown.png"}) {
    EXPECT_GT(fs::file_size(fs::path(dir) / f), 100u) << f;
  }
  std::ifstream json(fs::path(dir) / "summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(text.str()).at("methods").at("airhunt").at("sr").get<double>(), 0.75);
  std::ifstream png(fs::path(dir) / "failure_breakdown.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(ReportTest, EmptyOrMissingStoreIsAnError) {
  const std::string dir = FreshDir("empty");
  ASSERT_TRUE(Store::Open(dir, kId).ok());
  const auto empty = WriteReport(dir);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("no runs"), std::string::npos);
  EXPECT_EQ(WriteReport(FreshDir("none")).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace airhunt::bench
