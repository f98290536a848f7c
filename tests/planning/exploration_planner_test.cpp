#include "airhunt/planning/exploration_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "exploration_scene.hpp"

namespace airhunt::planning {
namespace {

using testing::MakeSlab;
using testing::Scene;

ExplorationOptions OptionsFor(const Scene& s, TourStrategy strategy) {
  ExplorationOptions o;
  o.strategy = strategy;
  o.viewpoints.flight_volume_min_m = {s.slab_W.min.x(), s.slab_W.min.y(), s.slab_W.min.z() + 0.5};
  o.viewpoints.flight_volume_max_m = {s.slab_W.max.x(), s.slab_W.max.y(), s.slab_W.max.z() - 0.5};
  return o;
}

PoseYaw Pose(double x, double y, double z, double yaw = 0.0) {
  PoseYaw p;
  p.p_W = Vec3d(x, y, z);
  p.yaw_rad = yaw;
  return p;
}

std::uint64_t IdNear(const ExplorationPlanner& planner, const Vec3d& p) {
  for (const FrontierCluster& c : planner.clusters()) {
    if ((c.centroid_W - p).norm() < 1.0) return c.id;
  }
  return 0;
}

// Two low-value pockets east of the start and one high-value pocket far west.
Scene FarHighValueScene() {
  Scene s = MakeSlab(Vec3d(-32, -8, 0), Vec3d(24, 8, 7));
  s.AddPocket(Vec3d(8, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(16, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-24, 0, 3.5), 2.0);
  s.UpdateFrontiers();
  s.Paint(Vec3d(-24, 0, 3.5), kPi, 5.0, 9.0, 0.9);
  return s;
}

// FarHighValueScene's three clusters, by where they are, as a planner made them.
struct FarHighValueIds {
  std::uint64_t west = 0, near_east = 0, far_east = 0;
};
FarHighValueIds IdsOf(const ExplorationPlanner& planner) {
  return {IdNear(planner, Vec3d(-24, 0, 3.5)), IdNear(planner, Vec3d(8, 0, 3.5)), IdNear(planner, Vec3d(16, 0, 3.5))};
}

TEST(ExplorationOptions, ValidateNamesTheSection) {
  EXPECT_EQ(ExplorationOptions{}.Validate(), "");
  ExplorationOptions o;
  o.tour.rho = -1.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("tour.rho = -1"));
  EXPECT_THROW(ExplorationPlanner{o}, std::invalid_argument);
  o = ExplorationOptions{};
  o.viewpoints.max_viewpoints = 0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("viewpoints.max_viewpoints = 0"));
  o = ExplorationOptions{};
  o.max_tour_clusters = -1;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("max_tour_clusters = -1"));
}

TEST(ExplorationOptions, LoadsFromYaml) {
  ExplorationOptions o;
  const Status st = LoadOptionsFromYaml(
      "strategy: two-stage\n"
      "two_stage_value_threshold: 0.7\n"
      "tour:\n  rho: 0.3\n"
      "costs:\n  v_max_m_s: 3.0\n  path_search:\n    max_expansions: 100\n",
      "test.yaml", &o);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(o.strategy, TourStrategy::kTwoStage);
  EXPECT_DOUBLE_EQ(o.two_stage_value_threshold, 0.7);
  EXPECT_DOUBLE_EQ(o.tour.rho, 0.3);
  EXPECT_DOUBLE_EQ(o.costs.v_max_m_s, 3.0);
  EXPECT_EQ(o.costs.path_search.max_expansions, 100);
  const Status bad = LoadOptionsFromYaml("strategy: greedy\n", "test.yaml", &o);
  EXPECT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), ::testing::HasSubstr("value-greedy"));
  const Status unknown = LoadOptionsFromYaml("tour:\n  roh: 0.1\n", "test.yaml", &o);
  EXPECT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.message(), ::testing::HasSubstr("roh"));
}

TEST(ExplorationStatusName, Names) {
  EXPECT_STREQ(ExplorationStatusName(ExplorationStatus::kOk), "ok");
  EXPECT_STREQ(ExplorationStatusName(ExplorationStatus::kNoFrontiers), "no_frontiers");
  EXPECT_STREQ(ExplorationStatusName(ExplorationStatus::kNoReachableViewpoint), "no_reachable_viewpoint");
}

TEST(ExplorationPlanner, NoFrontiersIsAStatus) {
  Scene s = MakeSlab(Vec3d(-5, -5, 0), Vec3d(5, 5, 5));
  s.UpdateFrontiers();
  ExplorationPlanner dut(OptionsFor(s, TourStrategy::kSgcp));
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan plan = dut.Plan(Pose(0, 0, 2), *s.occupancy);
  EXPECT_EQ(plan.status, ExplorationStatus::kNoFrontiers);
  EXPECT_TRUE(plan.route.empty());
}

TEST(ExplorationPlanner, AllDormantIsNoReachableViewpoint) {
  Scene s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 8));
  s.AddPocket(Vec3d(0, 0, 4), 2.0);
  s.UpdateFrontiers();
  ExplorationOptions o = OptionsFor(s, TourStrategy::kSgcp);
  o.viewpoints.ring_radii_m = {30.0};  // every ring position outside the slab
  ExplorationPlanner dut(o);
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(dut.clusters().size(), 1u);
  EXPECT_TRUE(dut.clusters().front().dormant);
  const ExplorationPlan plan = dut.Plan(Pose(0, 5, 4), *s.occupancy);
  EXPECT_EQ(plan.status, ExplorationStatus::kNoReachableViewpoint);
  EXPECT_EQ(plan.clusters_dormant, 1);
}

TEST(ExplorationPlanner, DormantClusterIsRetriedAfterTheMapChanges) {
  Scene s = MakeSlab(Vec3d(-10, -10, 0), Vec3d(10, 10, 8));
  // Obstacles on every ring position (r = 3 m) around the pocket: the cluster starts dormant.
  s.SetBox(Vec3d(-4.5, -4.5, 0.01), Vec3d(4.5, 4.5, 7.99), map::VoxelState::kOccupied);
  s.SetBox(Vec3d(-2.4, -2.4, 0.01), Vec3d(2.4, 2.4, 7.99), map::VoxelState::kFree);
  s.AddPocket(Vec3d(0, 0, 4), 2.0);
  s.UpdateFrontiers();
  ExplorationOptions o = OptionsFor(s, TourStrategy::kSgcp);
  o.viewpoints.ring_radii_m = {3.0};
  ExplorationPlanner dut(o);
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(dut.clusters().size(), 1u);
  const std::uint64_t id = dut.clusters().front().id;
  EXPECT_TRUE(dut.clusters().front().dormant);

  // The obstacles turn out to be free space (the pocket stays unknown): same cluster, now awake.
  s.SetBox(Vec3d(-4.5, -4.5, 0.01), Vec3d(4.5, 4.5, 7.99), map::VoxelState::kFree);
  s.AddPocket(Vec3d(0, 0, 4), 2.0);
  s.UpdateFrontiers();
  const ExplorationUpdateResult r = dut.Update(*s.occupancy, *s.frontiers, *s.values);
  EXPECT_EQ(r.clusters.clusters_removed, 0);
  EXPECT_EQ(r.viewpoints_generated, 1);
  ASSERT_EQ(dut.clusters().size(), 1u);
  EXPECT_EQ(dut.clusters().front().id, id);
  EXPECT_FALSE(dut.clusters().front().dormant);
  EXPECT_EQ(dut.Plan(Pose(0, 5, 4), *s.occupancy).status, ExplorationStatus::kOk);
}

TEST(ExplorationPlanner, FarHighValueClusterFirstUnderSgcpNotGeometric) {
  Scene s = FarHighValueScene();
  const PoseYaw start = Pose(0, 0, 3.5);
  ExplorationPlanner sgcp(OptionsFor(s, TourStrategy::kSgcp));
  (void)sgcp.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(sgcp.clusters().size(), 3u);
  const std::uint64_t west = IdNear(sgcp, Vec3d(-24, 0, 3.5));
  ASSERT_NE(west, 0u);
  SimClock clock;
  const ExplorationPlan plan = sgcp.Plan(start, *s.occupancy, &clock);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk) << plan.message;
  ASSERT_EQ(plan.cluster_order.size(), 3u);
  EXPECT_EQ(plan.cluster_order.front(), west);
  EXPECT_EQ(plan.route.size(), 3u);
  EXPECT_LT(plan.route.front().pose_W.p_W.x(), -15.0);  // route[0] is the next goal: out west
  // The precedences say west before both others, and the order honours them.
  EXPECT_EQ(plan.precedences.size(), 2u);
  for (const auto& [before, after] : plan.precedences) {
    EXPECT_EQ(before, west);
    const auto pos = [&](std::uint64_t id) {
      return std::find(plan.cluster_order.begin(), plan.cluster_order.end(), id) - plan.cluster_order.begin();
    };
    EXPECT_LT(pos(before), pos(after));
  }

  ExplorationPlanner geometric(OptionsFor(s, TourStrategy::kGeometric));
  (void)geometric.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan geo = geometric.Plan(start, *s.occupancy, &clock);
  ASSERT_EQ(geo.status, ExplorationStatus::kOk);
  ASSERT_EQ(geo.cluster_order.size(), 3u);
  EXPECT_EQ(geo.cluster_order.back(), IdNear(geometric, Vec3d(-24, 0, 3.5)));
  EXPECT_TRUE(geo.precedences.empty());
  EXPECT_LT(geo.tour_cost_s, plan.tour_cost_s);
}

TEST(SelectTourHorizon, PriorityClustersFirstThenTheNearestInIndexOrder) {
  // 0: far priority, 1: near, 2: farthest, 3: nearest, 4: near priority.
  const std::vector<bool> priority = {true, false, false, false, true};
  const std::vector<double> travel_s = {50.0, 3.0, 90.0, 1.0, 20.0};
  EXPECT_THAT(SelectTourHorizon(priority, travel_s, 3), ::testing::ElementsAre(0, 3, 4));
  EXPECT_THAT(SelectTourHorizon(priority, travel_s, 4), ::testing::ElementsAre(0, 1, 3, 4));
  EXPECT_THAT(SelectTourHorizon(priority, travel_s, 1), ::testing::ElementsAre(4));  // the nearer priority one
  // More priority clusters than room: the nearest of them.
  EXPECT_THAT(SelectTourHorizon({true, true, true}, {5.0, 1.0, 3.0}, 2), ::testing::ElementsAre(1, 2));
  // No limit, or no more clusters than the limit: all of them.
  EXPECT_THAT(SelectTourHorizon(priority, travel_s, 0), ::testing::ElementsAre(0, 1, 2, 3, 4));
  EXPECT_THAT(SelectTourHorizon(priority, travel_s, 5), ::testing::ElementsAre(0, 1, 2, 3, 4));
  // Equal travel times break by index.
  EXPECT_THAT(SelectTourHorizon({false, false, false}, {2.0, 2.0, 2.0}, 2), ::testing::ElementsAre(0, 1));
}

TEST(ExplorationPlanner, TheHorizonKeepsTheValuableFarClusterAndTheNearestOthers) {
  Scene s = FarHighValueScene();
  const PoseYaw start = Pose(0, 0, 3.5);
  ExplorationOptions options = OptionsFor(s, TourStrategy::kSgcp);
  options.max_tour_clusters = 2;
  ExplorationPlanner sgcp(options);
  (void)sgcp.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(sgcp.clusters().size(), 3u);
  const std::uint64_t west = IdNear(sgcp, Vec3d(-24, 0, 3.5));
  const std::uint64_t near_east = IdNear(sgcp, Vec3d(8, 0, 3.5));
  ASSERT_NE(west, 0u);
  ASSERT_NE(near_east, 0u);
  const ExplorationPlan plan = sgcp.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk) << plan.message;
  EXPECT_EQ(plan.clusters_total, 3);
  EXPECT_EQ(plan.clusters_beyond_horizon, 1);
  // The high-value west cluster is the farthest, yet it stays in the tour and goes first.
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(west, near_east));

  // Geometric has no priority clusters: the two nearest.
  options.strategy = TourStrategy::kGeometric;
  ExplorationPlanner geometric(options);
  (void)geometric.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan geo = geometric.Plan(start, *s.occupancy);
  ASSERT_EQ(geo.status, ExplorationStatus::kOk) << geo.message;
  EXPECT_EQ(geo.clusters_beyond_horizon, 1);
  EXPECT_THAT(geo.cluster_order,
              ::testing::ElementsAre(IdNear(geometric, Vec3d(8, 0, 3.5)), IdNear(geometric, Vec3d(16, 0, 3.5))));

  options.max_tour_clusters = 0;
  ExplorationPlanner all(options);
  (void)all.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan full = all.Plan(start, *s.occupancy);
  EXPECT_EQ(full.clusters_beyond_horizon, 0);
  EXPECT_EQ(full.cluster_order.size(), 3u);
}

TEST(ExplorationPlanner, TheSearchRingKeepsTheTourNearItsCentreUntilNothingIsLeftThere) {
  Scene s = FarHighValueScene();  // pockets at x = 8, 16 (low value) and x = -24 (high value)
  const PoseYaw start = Pose(0, 0, 3.5);
  ExplorationPlanner sgcp(OptionsFor(s, TourStrategy::kSgcp));
  (void)sgcp.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(sgcp.clusters().size(), 3u);
  const auto [west, near_east, far_east] = IdsOf(sgcp);
  ASSERT_TRUE(west != 0 && near_east != 0 && far_east != 0);

  // A 12 m ring around the start holds only the near east pocket: the valuable west one waits.
  sgcp.set_search_ring(SearchRing{Vec2d(0, 0), 12.0});
  ExplorationPlan plan = sgcp.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk) << plan.message;
  EXPECT_EQ(plan.clusters_beyond_ring, 2);
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(near_east));

  // Grown to 20 m, both east pockets are inside (the west one, 24 m away, is not).
  sgcp.set_search_ring(SearchRing{Vec2d(0, 0), 20.0});
  plan = sgcp.Plan(start, *s.occupancy);
  EXPECT_EQ(plan.clusters_beyond_ring, 1);
  EXPECT_THAT(plan.cluster_order, ::testing::UnorderedElementsAre(near_east, far_east));

  // The ring is measured from its centre in x/y, not from the drone: centred out west it holds
  // the west pocket only.
  sgcp.set_search_ring(SearchRing{Vec2d(-20, 0), 6.0});
  plan = sgcp.Plan(start, *s.occupancy);
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(west));

  // No cluster inside: the ring does not stall the search. It grows to the nearest cluster's
  // distance plus its step (8 m + 10 m: both east pockets) and keeps that radius.
  sgcp.set_search_ring(SearchRing{Vec2d(0, 0), 2.0, 10.0});
  plan = sgcp.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk) << plan.message;
  EXPECT_EQ(plan.clusters_beyond_ring, 1);
  EXPECT_THAT(plan.cluster_order, ::testing::UnorderedElementsAre(near_east, far_east));
  ASSERT_TRUE(sgcp.search_ring().has_value());
  EXPECT_NEAR(sgcp.search_ring()->radius_m, 18.0, 0.5);
  // With a 1 m step only the nearest.
  sgcp.set_search_ring(SearchRing{Vec2d(0, 0), 2.0, 1.0});
  EXPECT_THAT(sgcp.Plan(start, *s.occupancy).cluster_order, ::testing::ElementsAre(near_east));

  // Removed: all three again.
  sgcp.set_search_ring(std::nullopt);
  EXPECT_EQ(sgcp.Plan(start, *s.occupancy).cluster_order.size(), 3u);

  EXPECT_THROW(sgcp.set_search_ring(SearchRing{Vec2d(0, 0), -1.0}), std::invalid_argument);
  EXPECT_THROW(sgcp.set_search_ring(SearchRing{Vec2d(std::nan(""), 0), 5.0}), std::invalid_argument);
  EXPECT_THROW(sgcp.set_search_ring(SearchRing{Vec2d(0, 0), 5.0, 0.0}), std::invalid_argument);
}

TEST(ExplorationPlanner, TheSearchRingAdmitsWhatTheValuesSetDistinctlyAboveEverythingInside) {
  Scene s = FarHighValueScene();  // pockets at x = 8, 16 (low value) and x = -24 (high value)
  const PoseYaw start = Pose(0, 0, 3.5);
  ExplorationPlanner sgcp(OptionsFor(s, TourStrategy::kSgcp));
  (void)sgcp.Update(*s.occupancy, *s.frontiers, *s.values);
  ASSERT_EQ(sgcp.clusters().size(), 3u);
  const auto [west, near_east, far_east] = IdsOf(sgcp);
  ASSERT_TRUE(west != 0 && near_east != 0 && far_east != 0);
  double west_value = 0.0;
  double east_value = 0.0;
  for (const FrontierCluster& c : sgcp.clusters()) (c.id == west ? west_value : east_value) = c.mean_value;
  ASSERT_GT(west_value - east_value, ExplorationOptions{}.tour.rho);  // the scene's premise

  // The 12 m ring holds the near east pocket; the west pocket is valued more than rho above it,
  // so it is toured (first, by its precedence) while the low far east pocket stays out.
  SearchRing ring{Vec2d(0, 0), 12.0};
  ring.admit_distinct_values = true;
  sgcp.set_search_ring(ring);
  ExplorationPlan plan = sgcp.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk) << plan.message;
  EXPECT_EQ(plan.clusters_admitted_by_value, 1);
  EXPECT_EQ(plan.clusters_beyond_ring, 1);
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(west, near_east));

  // A rho above the gap: the values no longer tell the regions apart and the ring holds.
  ExplorationOptions wide = OptionsFor(s, TourStrategy::kSgcp);
  wide.tour.rho = west_value - east_value + 0.05;
  ExplorationPlanner blunt(wide);
  (void)blunt.Update(*s.occupancy, *s.frontiers, *s.values);
  blunt.set_search_ring(ring);
  plan = blunt.Plan(start, *s.occupancy);
  EXPECT_EQ(plan.clusters_admitted_by_value, 0);
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(IdNear(blunt, Vec3d(8, 0, 3.5))));

  // Geometric reads no values: the ring holds for it.
  ExplorationPlanner geometric(OptionsFor(s, TourStrategy::kGeometric));
  (void)geometric.Update(*s.occupancy, *s.frontiers, *s.values);
  geometric.set_search_ring(ring);
  plan = geometric.Plan(start, *s.occupancy);
  EXPECT_EQ(plan.clusters_admitted_by_value, 0);
  EXPECT_THAT(plan.cluster_order, ::testing::ElementsAre(IdNear(geometric, Vec3d(8, 0, 3.5))));

  // Off (the default of SearchRing): the ring alone.
  ring.admit_distinct_values = false;
  sgcp.set_search_ring(ring);
  EXPECT_THAT(sgcp.Plan(start, *s.occupancy).cluster_order, ::testing::ElementsAre(near_east));
}

TEST(ExplorationPlanner, EqualValuesGiveTheDistanceTour) {
  Scene s = MakeSlab(Vec3d(-32, -8, 0), Vec3d(24, 8, 7));
  s.AddPocket(Vec3d(8, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(16, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-24, 0, 3.5), 2.0);
  s.UpdateFrontiers();
  ExplorationPlanner sgcp(OptionsFor(s, TourStrategy::kSgcp));
  ExplorationPlanner geometric(OptionsFor(s, TourStrategy::kGeometric));
  (void)sgcp.Update(*s.occupancy, *s.frontiers, *s.values);
  (void)geometric.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan a = sgcp.Plan(Pose(0, 0, 3.5), *s.occupancy);
  const ExplorationPlan b = geometric.Plan(Pose(0, 0, 3.5), *s.occupancy);
  ASSERT_EQ(a.status, ExplorationStatus::kOk);
  EXPECT_TRUE(a.precedences.empty());
  EXPECT_EQ(a.cluster_order, b.cluster_order);
  EXPECT_DOUBLE_EQ(a.tour_cost_s, b.tour_cost_s);
}

TEST(ExplorationPlanner, IncrementalUpdateKeepsUntouchedClustersAndTheirViewpoints) {
  Scene s = FarHighValueScene();
  ExplorationPlanner dut(OptionsFor(s, TourStrategy::kSgcp));
  ExplorationUpdateResult r = dut.Update(*s.occupancy, *s.frontiers, *s.values);
  EXPECT_EQ(r.viewpoints_generated, 3);
  const std::uint64_t west = IdNear(dut, Vec3d(-24, 0, 3.5));
  const std::uint64_t near = IdNear(dut, Vec3d(8, 0, 3.5));
  (void)dut.Plan(Pose(0, 0, 3.5), *s.occupancy);

  // The pocket at x = 16 is fully observed: only its cluster goes; no viewpoint is regenerated.
  s.SetBox(Vec3d(15.01, -0.99, 2.51), Vec3d(16.99, 0.99, 4.49), map::VoxelState::kFree);
  s.UpdateFrontiers();
  r = dut.Update(*s.occupancy, *s.frontiers, *s.values);
  EXPECT_EQ(r.clusters.clusters_removed, 1);
  EXPECT_EQ(r.viewpoints_generated, 0);
  EXPECT_EQ(dut.clusters().size(), 2u);
  EXPECT_EQ(IdNear(dut, Vec3d(-24, 0, 3.5)), west);
  EXPECT_EQ(IdNear(dut, Vec3d(8, 0, 3.5)), near);
  // The one cluster pair left was cached by the first plan: only the current-pose row is new.
  const ExplorationPlan plan = dut.Plan(Pose(1, 0, 3.5), *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk);
  EXPECT_EQ(plan.costs_computed, 2);
  EXPECT_EQ(plan.cluster_order.front(), west);
}

TEST(ExplorationPlanner, ValueUpdateReordersTheTour) {
  // All values 0 at first: the distance tour visits the east pockets first. Then a VLM answer
  // makes the far west pocket valuable: it must now come first.
  Scene s = MakeSlab(Vec3d(-32, -8, 0), Vec3d(24, 8, 7));
  s.AddPocket(Vec3d(8, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(16, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-24, 0, 3.5), 2.0);
  s.UpdateFrontiers();
  ExplorationPlanner dut(OptionsFor(s, TourStrategy::kSgcp));
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  const PoseYaw start = Pose(0, 0, 3.5);
  ExplorationPlan plan = dut.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk);
  EXPECT_NE(plan.cluster_order.front(), IdNear(dut, Vec3d(-24, 0, 3.5)));
  EXPECT_EQ(plan.cluster_order.back(), IdNear(dut, Vec3d(-24, 0, 3.5)));

  s.Paint(Vec3d(-24, 0, 3.5), kPi, 5.0, 9.0, 0.8);
  const ExplorationUpdateResult r = dut.Update(*s.occupancy, *s.frontiers, *s.values);
  EXPECT_EQ(r.clusters.clusters_removed, 1);  // drifted by 0.8 >= tau_s: regrown
  plan = dut.Plan(start, *s.occupancy);
  ASSERT_EQ(plan.status, ExplorationStatus::kOk);
  EXPECT_EQ(plan.cluster_order.front(), IdNear(dut, Vec3d(-24, 0, 3.5)));
}

// The plan carries the problem its strategy ordered: solving that problem again gives the plan's
// order and cost (what `airhunt sop tours` relies on), also for a warm-started second plan.
TEST(ExplorationPlanner, ThePlansTourProblemReproducesItsTour) {
  Scene s = MakeSlab(Vec3d(-32, -8, 0), Vec3d(24, 8, 7));
  s.AddPocket(Vec3d(8, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(16, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-24, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-10, 4, 3.5), 2.0);
  s.UpdateFrontiers();
  s.Paint(Vec3d(-24, 0, 3.5), kPi, 5.0, 9.0, 0.8);
  const ExplorationOptions options = OptionsFor(s, TourStrategy::kSgcp);
  ExplorationPlanner dut(options);
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  for (const PoseYaw& start : {Pose(0, 0, 3.5), Pose(2, 0, 3.5)}) {
    const ExplorationPlan plan = dut.Plan(start, *s.occupancy);
    ASSERT_EQ(plan.status, ExplorationStatus::kOk);
    const TourProblem& p = plan.tour_problem;
    ASSERT_EQ(p.values.size(), plan.cluster_order.size());
    ASSERT_GE(p.values.size(), 2u);
    EXPECT_EQ(p.costs_s.size(), (p.values.size() + 1) * (p.values.size() + 1));
    SimClock still;
    const TourResult again = PlanTour(TourStrategy::kSgcp, p, options.tour, options.two_stage_value_threshold, still);
    ASSERT_TRUE(again.status.ok()) << again.status.ToString();
    EXPECT_DOUBLE_EQ(again.cost_s, plan.tour_cost_s);
    // The problem's values are the clusters' mean values: the re-solved order visits clusters of
    // the same values, in the same order, as the plan.
    std::vector<double> plan_values;
    for (std::uint64_t id : plan.cluster_order) {
      for (const FrontierCluster& c : dut.clusters()) {
        if (c.id == id) plan_values.push_back(c.mean_value);
      }
    }
    std::vector<double> again_values;
    for (int k : again.order) again_values.push_back(p.values[static_cast<std::size_t>(k)]);
    EXPECT_EQ(again_values, plan_values);
  }
}

TEST(ExplorationPlanner, AMovingDroneKeepsItsDirectionBetweenEqualClusters) {
  // Two equal-value pockets on either side of the drone: hovering, either may come first; flying
  // at v_max, the tour starts with the one ahead (a U-turn costs direction_change_s_per_rad x pi).
  Scene s = MakeSlab(Vec3d(-20, -8, 0), Vec3d(20, 8, 7));
  s.AddPocket(Vec3d(9, 0, 3.5), 2.0);
  s.AddPocket(Vec3d(-9, 0, 3.5), 2.0);
  s.UpdateFrontiers();
  ExplorationPlanner dut(OptionsFor(s, TourStrategy::kSgcp));
  (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
  const std::uint64_t east = IdNear(dut, Vec3d(9, 0, 3.5));
  const std::uint64_t west = IdNear(dut, Vec3d(-9, 0, 3.5));
  ASSERT_NE(east, 0u);
  ASSERT_NE(west, 0u);
  for (const double vx : {2.0, -2.0}) {
    const ExplorationPlan plan = dut.Plan(Pose(0, 0, 3.5, vx > 0 ? 0.0 : kPi), *s.occupancy, nullptr, Vec3d(vx, 0, 0));
    ASSERT_EQ(plan.status, ExplorationStatus::kOk);
    ASSERT_EQ(plan.cluster_order.size(), 2u);
    EXPECT_EQ(plan.cluster_order.front(), vx > 0 ? east : west) << "velocity x = " << vx;
  }
}

TEST(ExplorationPlanner, RouteHeadIsRefinedAndEveryStrategyCoversItsClusters) {
  Scene s = FarHighValueScene();
  for (TourStrategy strategy : {TourStrategy::kSgcp, TourStrategy::kValueGreedy, TourStrategy::kScalarization,
                                TourStrategy::kTwoStage, TourStrategy::kGeometric}) {
    ExplorationPlanner dut(OptionsFor(s, strategy));
    (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
    const ExplorationPlan plan = dut.Plan(Pose(0, 0, 3.5), *s.occupancy);
    ASSERT_EQ(plan.status, ExplorationStatus::kOk) << TourStrategyName(strategy);
    EXPECT_EQ(plan.strategy, strategy);
    // two-stage keeps only the 0.9 cluster (threshold 0.5); the others visit all three.
    EXPECT_EQ(plan.cluster_order.size(), strategy == TourStrategy::kTwoStage ? 1u : 3u) << TourStrategyName(strategy);
    EXPECT_EQ(plan.route.size(), plan.cluster_order.size());
    // Every route entry is one of its cluster's kept viewpoints.
    for (std::size_t k = 0; k < plan.route.size(); ++k) {
      const auto it = std::find_if(dut.clusters().begin(), dut.clusters().end(),
                                   [&](const FrontierCluster& c) { return c.id == plan.cluster_order[k]; });
      ASSERT_NE(it, dut.clusters().end());
      const bool found = std::any_of(it->viewpoints.begin(), it->viewpoints.end(), [&](const Viewpoint& vp) {
        return (vp.pose_W.p_W - plan.route[k].pose_W.p_W).norm() < 1e-9;
      });
      EXPECT_TRUE(found);
    }
    EXPECT_LE(plan.refined_cost_s, plan.tour_cost_s + 1e-9) << TourStrategyName(strategy);
  }
}

// A clock that moves 1 ms every time it is read: any budget on it would run out at once.
class TickingClock final : public Clock {
 public:
  [[nodiscard]] double NowSeconds() const override { return t_s_ += 1e-3; }

 private:
  mutable double t_s_ = 0.0;
};

TEST(ExplorationPlanner, ATimingClockTimesWithoutBoundingTheTour) {
  Scene s = FarHighValueScene();
  ExplorationPlanner untimed(OptionsFor(s, TourStrategy::kSgcp));
  ExplorationPlanner timed(OptionsFor(s, TourStrategy::kSgcp));
  (void)untimed.Update(*s.occupancy, *s.frontiers, *s.values);
  (void)timed.Update(*s.occupancy, *s.frontiers, *s.values);
  const ExplorationPlan a = untimed.Plan(Pose(0, 0, 3.5), *s.occupancy);
  TickingClock ticking;
  const ExplorationPlan b = timed.Plan(Pose(0, 0, 3.5), *s.occupancy, nullptr, Vec3d::Zero(), &ticking);
  ASSERT_EQ(a.status, ExplorationStatus::kOk);
  ASSERT_EQ(b.status, ExplorationStatus::kOk);
  EXPECT_EQ(a.timings.global_tour_ms, 0.0);  // no clock at all: nothing timed
  EXPECT_GT(b.timings.global_tour_ms, 0.0);
  EXPECT_GT(b.timings.local_refinement_ms, 0.0);
  EXPECT_EQ(a.cluster_order, b.cluster_order);  // the timing clock bounds nothing
}

TEST(ExplorationPlanner, EachTourStartsFromThePreviousOne) {
  Scene s = FarHighValueScene();
  for (bool warm : {true, false}) {
    ExplorationOptions o = OptionsFor(s, TourStrategy::kSgcp);
    o.tour.sop_warm_start = warm;
    ExplorationPlanner dut(o);
    (void)dut.Update(*s.occupancy, *s.frontiers, *s.values);
    const ExplorationPlan first = dut.Plan(Pose(0, 0, 3.5), *s.occupancy);
    const ExplorationPlan second = dut.Plan(Pose(1, 0, 3.5), *s.occupancy);
    ASSERT_EQ(second.status, ExplorationStatus::kOk);
    EXPECT_EQ(first.warm_start_clusters, 0);
    EXPECT_EQ(second.warm_start_clusters, warm ? static_cast<int>(first.cluster_order.size()) : 0);
    EXPECT_EQ(second.cluster_order.size(), first.cluster_order.size());
  }
}

}  // namespace
}  // namespace airhunt::planning
