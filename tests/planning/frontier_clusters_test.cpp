#include "airhunt/planning/frontier_clusters.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "exploration_scene.hpp"

namespace airhunt::planning {
namespace {

using testing::MakeSlab;
using testing::Scene;

std::size_t TotalCells(const std::vector<FrontierCluster>& cs) {
  std::size_t n = 0;
  for (const auto& c : cs) n += c.cells.size();
  return n;
}

const FrontierCluster* Near(const std::vector<FrontierCluster>& cs, const Vec3d& p, double within_m) {
  for (const auto& c : cs) {
    if ((c.centroid_W - p).norm() < within_m) return &c;
  }
  return nullptr;
}

TEST(ClusterOptions, ValidateQuotesBadValues) {
  EXPECT_EQ(ClusterOptions{}.Validate(), "");
  ClusterOptions o;
  o.tau_s = 0.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("tau_s = 0"));
  o = ClusterOptions{};
  o.neighbourhood = 18;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("neighbourhood = 18"));
  EXPECT_THROW(FrontierClusterer{o}, std::invalid_argument);
}

TEST(SplitByPrincipalAxis, LongLineSplitsIntoPartsWithinTheExtent) {
  const map::VoxelGeometry g(0.5);
  std::vector<map::VoxelKey> line;
  for (int i = 0; i < 80; ++i) line.push_back({i, 0, 0});  // 40 m
  const auto parts = SplitByPrincipalAxis(line, g, 8.0);
  EXPECT_GE(parts.size(), 5u);
  std::size_t total = 0;
  for (const auto& part : parts) {
    total += part.size();
    const auto [lo, hi] = std::minmax_element(part.begin(), part.end(), [](auto& a, auto& b) { return a.x < b.x; });
    EXPECT_LE((hi->x - lo->x) * 0.5, 8.0);
  }
  EXPECT_EQ(total, line.size());
  EXPECT_EQ(SplitByPrincipalAxis(line, g, 100.0).size(), 1u);
}

TEST(FrontierClusterer, OnePocketIsOneClusterWithItsWholeShell) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 8));
  s.AddPocket(Vec3d(0, 0, 4), 2.0);
  s.UpdateFrontiers();
  FrontierClusterer dut(ClusterOptions{});
  const ClusterUpdateResult r = dut.Update(*s.frontiers, *s.values);
  EXPECT_TRUE(r.full_rebuild);
  ASSERT_EQ(dut.clusters().size(), 1u);
  const FrontierCluster& c = dut.clusters().front();
  EXPECT_EQ(c.cells.size(), s.frontiers->NumFrontiers());
  EXPECT_NEAR((c.centroid_W - Vec3d(0, 0, 4)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(c.box_W.Contains(Vec3d(1.2, 1.2, 5.2)));
  EXPECT_DOUBLE_EQ(c.mean_value, 0.0);
  EXPECT_EQ(dut.ClusterOf(c.cells.front()), c.id);
}

TEST(FrontierClusterer, MinimumSizeDropsSmallGroups) {
  auto s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 8));
  s.AddPocket(Vec3d(0.25, 0.25, 4.25), 0.5);  // one unknown voxel: a 6-voxel shell
  s.UpdateFrontiers();
  ClusterOptions o;
  o.min_cluster_size = 7;
  FrontierClusterer dut(o);
  (void)dut.Update(*s.frontiers, *s.values);
  EXPECT_TRUE(dut.clusters().empty());
  o.min_cluster_size = 6;
  FrontierClusterer six(o);
  (void)six.Update(*s.frontiers, *s.values);
  EXPECT_EQ(six.clusters().size(), 1u);
}

TEST(FrontierClusterer, SemanticThresholdSeparatesValues) {
  // An unknown tunnel 12 m long; a value observation paints its west end 0.9, the rest stays 0.
  auto s = MakeSlab(Vec3d(-12, -10, 0), Vec3d(12, 10, 8));
  s.SetBox(Vec3d(-6, -0.9, 3.1), Vec3d(6, 0.9, 4.9), map::VoxelState::kUnknown);
  s.UpdateFrontiers();
  s.Paint(Vec3d(-5, 0, 4), 0.0, 4.0, 6.0, 0.9);
  ClusterOptions o;
  o.max_cluster_extent_m = 100.0;  // no splitting: only the value separates
  FrontierClusterer dut(o);
  (void)dut.Update(*s.frontiers, *s.values);
  ASSERT_GE(dut.clusters().size(), 2u);
  double lo = 1.0;
  double hi = 0.0;
  for (const FrontierCluster& c : dut.clusters()) {
    lo = std::min(lo, c.mean_value);
    hi = std::max(hi, c.mean_value);
    const double seed_value = s.values->At(c.seed).value;
    for (float v : c.cell_values) EXPECT_LT(std::abs(v - seed_value), o.tau_s);
  }
  EXPECT_GT(hi - lo, 0.5);

  // Without the semantic constraint (tau_s above the value range) the tunnel is one cluster.
  o.tau_s = 1.01;
  FrontierClusterer geometric(o);
  (void)geometric.Update(*s.frontiers, *s.values);
  EXPECT_EQ(geometric.clusters().size(), 1u);
  EXPECT_EQ(TotalCells(geometric.clusters()), s.frontiers->NumFrontiers());
}

TEST(FrontierClusterer, LargeFrontierIsSplit) {
  auto s = MakeSlab(Vec3d(-14, -10, 0), Vec3d(14, 10, 8));
  s.SetBox(Vec3d(-10, -0.9, 3.1), Vec3d(10, 0.9, 4.9), map::VoxelState::kUnknown);  // 20 m tunnel
  s.UpdateFrontiers();
  ClusterOptions o;
  o.max_cluster_extent_m = 8.0;
  FrontierClusterer dut(o);
  (void)dut.Update(*s.frontiers, *s.values);
  EXPECT_GE(dut.clusters().size(), 3u);
  for (const FrontierCluster& c : dut.clusters()) EXPECT_LE(c.box_W.Size().x(), 8.0 + 2 * 0.5 + 1e-9);
  EXPECT_EQ(TotalCells(dut.clusters()), s.frontiers->NumFrontiers());
}

TEST(FrontierClusterer, IncrementalUpdateRegrowsOnlyTouchedClusters) {
  auto s = MakeSlab(Vec3d(-15, -10, 0), Vec3d(15, 10, 8));
  s.AddPocket(Vec3d(-8, 0, 4), 2.0);
  s.AddPocket(Vec3d(0, 0, 4), 2.0);
  s.AddPocket(Vec3d(8, 0, 4), 2.0);
  s.UpdateFrontiers();
  FrontierClusterer dut(ClusterOptions{});
  (void)dut.Update(*s.frontiers, *s.values);
  ASSERT_EQ(dut.clusters().size(), 3u);
  const std::uint64_t west = Near(dut.clusters(), Vec3d(-8, 0, 4), 1.0)->id;
  const std::uint64_t mid = Near(dut.clusters(), Vec3d(0, 0, 4), 1.0)->id;
  const std::uint64_t east = Near(dut.clusters(), Vec3d(8, 0, 4), 1.0)->id;

  // The middle pocket's top half is observed free: only the middle cluster changes.
  s.SetBox(Vec3d(-0.99, -0.99, 4.01), Vec3d(0.99, 0.99, 4.99), map::VoxelState::kFree);
  s.UpdateFrontiers();
  const ClusterUpdateResult r = dut.Update(*s.frontiers, *s.values);
  EXPECT_FALSE(r.full_rebuild);
  EXPECT_THAT(r.removed_ids, ::testing::ElementsAre(mid));
  EXPECT_EQ(r.clusters_added, 1);
  ASSERT_EQ(dut.clusters().size(), 3u);
  EXPECT_EQ(Near(dut.clusters(), Vec3d(-8, 0, 4), 1.0)->id, west);
  EXPECT_EQ(Near(dut.clusters(), Vec3d(8, 0, 4), 1.0)->id, east);
  const FrontierCluster* regrown = Near(dut.clusters(), Vec3d(0, 0, 3.5), 1.0);
  ASSERT_NE(regrown, nullptr);
  EXPECT_NE(regrown->id, mid);
  EXPECT_EQ(TotalCells(dut.clusters()), s.frontiers->NumFrontiers());

  // The whole east pocket is observed: its cluster disappears, the others stay.
  s.SetBox(Vec3d(7.01, -0.99, 3.01), Vec3d(8.99, 0.99, 4.99), map::VoxelState::kFree);
  s.UpdateFrontiers();
  const ClusterUpdateResult r2 = dut.Update(*s.frontiers, *s.values);
  EXPECT_THAT(r2.removed_ids, ::testing::ElementsAre(east));
  EXPECT_EQ(r2.clusters_added, 0);
  EXPECT_EQ(dut.clusters().size(), 2u);

  // Nothing changed: nothing happens.
  const ClusterUpdateResult r3 = dut.Update(*s.frontiers, *s.values);
  EXPECT_EQ(r3.clusters_removed + r3.clusters_added + r3.clusters_value_refreshed, 0);
}

TEST(FrontierClusterer, ValueChangesRefreshMeansAndLargeDriftsRegrow) {
  auto s = MakeSlab(Vec3d(-15, -10, 0), Vec3d(15, 10, 8));
  s.AddPocket(Vec3d(-8, 0, 4), 2.0);
  s.AddPocket(Vec3d(8, 0, 4), 2.0);
  s.UpdateFrontiers();
  FrontierClusterer dut(ClusterOptions{});
  (void)dut.Update(*s.frontiers, *s.values);
  ASSERT_EQ(dut.clusters().size(), 2u);
  const std::uint64_t west = Near(dut.clusters(), Vec3d(-8, 0, 4), 1.0)->id;
  const std::uint64_t east = Near(dut.clusters(), Vec3d(8, 0, 4), 1.0)->id;

  // A small value change (below tau_s) on the west pocket: same cluster, refreshed mean and a
  // request to refresh its gains.
  s.Paint(Vec3d(-8, 0, 4), 0.0, 5.0, 9.0, 0.1);
  ClusterUpdateResult r = dut.Update(*s.frontiers, *s.values);
  EXPECT_EQ(r.clusters_removed, 0);
  EXPECT_EQ(r.clusters_value_refreshed, 1);
  const FrontierCluster* w = Near(dut.clusters(), Vec3d(-8, 0, 4), 1.0);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->id, west);
  EXPECT_GT(w->mean_value, 0.0);
  EXPECT_TRUE(w->gains_stale);

  // A large change (a VLM answer of 0.9) on the east pocket: regrown with the new value.
  s.Paint(Vec3d(8, 0, 4), kPi, 5.0, 9.0, 0.9);
  r = dut.Update(*s.frontiers, *s.values);
  EXPECT_THAT(r.removed_ids, ::testing::Contains(east));
  const FrontierCluster* e = Near(dut.clusters(), Vec3d(8, 0, 4), 1.5);
  ASSERT_NE(e, nullptr);
  EXPECT_NE(e->id, east);
  EXPECT_GT(e->mean_value, 0.5);
  EXPECT_EQ(Near(dut.clusters(), Vec3d(-8, 0, 4), 1.0)->id, west);
}

}  // namespace
}  // namespace airhunt::planning
