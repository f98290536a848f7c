#include "airhunt/bench/store.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "bench_test_util.hpp"

namespace airhunt::bench {
namespace {

using testing::FreshDir;

const StoreIdentity kId{"quick", 7, "00ab", "cfg1"};

RunRecord Row(const std::string& episode, const std::string& method, int run) {
  RunRecord r;
  r.key = {episode, method, run};
  r.family = "venice";
  r.target_category = "boat";
  r.run_seed = 0xFFFFFFFFFFFFFFF0ULL;  // above INT64_MAX: must survive the round trip
  r.version = "0.1.0 (abc)";
  r.metrics.success = true;
  r.metrics.oracle_success = true;
  r.metrics.spl = 0.75;
  r.metrics.dtg_m = 3.5;
  r.metrics.ft_s = 120.25;
  r.metrics.path_length_m = 200;
  r.metrics.shortest_path_m = 150;
  r.metrics.min_distance_m = 2;
  r.metrics.failure = sim::FailureReason::kSuccess;
  r.vlm_queries = 17;
  r.timings_ms = {{"task1", 3041.5}, {"global", 24.3}};
  r.value_signal = {{"auroc_end", 0.8125}, {"precedence_share", 0.25}};
  r.wall_s = 1.5;
  return r;
}

TEST(StoreTest, RowsRoundTripWithEveryField) {
  const std::string dir = FreshDir("a");
  auto dut = Store::Open(dir, kId);
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  RunRecord r = Row("venice-00", "airhunt", 2);
  r.metrics.failure = sim::FailureReason::kWrongObject;
  ASSERT_TRUE((*dut)->Insert(r).ok());
  const auto rows = (*dut)->ReadAll();
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 1u);
  const RunRecord& got = rows->front();
  EXPECT_EQ(got.key, r.key);
  EXPECT_EQ(got.run_seed, r.run_seed);
  EXPECT_EQ(got.version, r.version);
  EXPECT_EQ(got.family, "venice");
  EXPECT_EQ(got.target_category, "boat");
  EXPECT_DOUBLE_EQ(got.metrics.spl, 0.75);
  EXPECT_DOUBLE_EQ(got.metrics.ft_s, 120.25);
  EXPECT_EQ(got.metrics.failure, sim::FailureReason::kWrongObject);
  EXPECT_EQ(got.vlm_queries, 17);
  EXPECT_DOUBLE_EQ(got.timings_ms.at("task1"), 3041.5);
  EXPECT_EQ(got.value_signal, r.value_signal);
  EXPECT_DOUBLE_EQ(got.wall_s, 1.5);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / kStoreFileName));
}

TEST(StoreTest, SameKeyIsStoredOnceAndSurvivesReopening) {
  const std::string dir = FreshDir("a");
  {
    auto dut = std::move(Store::Open(dir, kId)).value();
    EXPECT_TRUE(*dut->Insert(Row("e1", "airhunt", 0)));
    EXPECT_FALSE(*dut->Insert(Row("e1", "airhunt", 0)));
    EXPECT_TRUE(*dut->Insert(Row("e1", "airhunt", 1)));
  }
  auto reopened = std::move(Store::Open(dir, kId)).value();
  const auto keys = reopened->Keys();
  ASSERT_TRUE(keys.ok());
  EXPECT_EQ(*keys, (std::set<RunKey>{{"e1", "airhunt", 0}, {"e1", "airhunt", 1}}));
}

TEST(StoreTest, AnotherSuiteOrConfigIsRefusedWithBothIdentities) {
  const std::string dir = FreshDir("a");
  ASSERT_TRUE(Store::Open(dir, kId).ok());
  StoreIdentity other = kId;
  other.config_hash = "cfg2";
  const auto dut = Store::Open(dir, other);
  ASSERT_FALSE(dut.ok());
  EXPECT_EQ(dut.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(dut.status().message().find("config hash cfg1"), std::string::npos) << dut.status().message();
  EXPECT_NE(dut.status().message().find("config hash cfg2"), std::string::npos);
  other = kId;
  other.suite = "paper";
  EXPECT_FALSE(Store::Open(dir, other).ok());
}

TEST(StoreTest, OpenExistingReadsTheIdentityAndMissingStoreIsNotFound) {
  const std::string dir = FreshDir("a");
  ASSERT_TRUE(Store::Open(dir, kId).ok());
  const auto dut = Store::OpenExisting(dir);
  ASSERT_TRUE(dut.ok());
  EXPECT_EQ((*dut)->identity(), kId);
  const auto missing = Store::OpenExisting(FreshDir("nothing"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST(StoreTest, MergeUnitesRowsOnceAndRefusesMixedSweeps) {
  const std::string a = FreshDir("a");
  const std::string b = FreshDir("b");
  const std::string out = FreshDir("out");
  {
    auto sa = std::move(Store::Open(a, kId)).value();
    auto sb = std::move(Store::Open(b, kId)).value();
    ASSERT_TRUE(sa->Insert(Row("e1", "airhunt", 0)).ok());
    ASSERT_TRUE(sb->Insert(Row("e2", "airhunt", 0)).ok());
    ASSERT_TRUE(sb->Insert(Row("e1", "airhunt", 0)).ok());  // overlap
  }
  const auto added = MergeStores(out, {a, b});
  ASSERT_TRUE(added.ok()) << added.status().ToString();
  EXPECT_EQ(*added, 2);
  EXPECT_EQ(std::move(Store::OpenExisting(out)).value()->Keys()->size(), 2u);
  const std::string c = FreshDir("c");
  ASSERT_TRUE(Store::Open(c, StoreIdentity{"paper", 1, "ff", "cfg1"}).ok());
  const auto mixed = MergeStores(FreshDir("out2"), {a, c});
  ASSERT_FALSE(mixed.ok());
  EXPECT_NE(mixed.status().message().find("suite 'paper'"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::bench
