#include "airhunt/planning/path_search.hpp"

#include <gtest/gtest.h>

#include "airhunt/planning/analytic_field.hpp"

namespace airhunt::planning {
namespace {

constexpr double kRadius = 0.4;

// A wall across y at x = 5, from y = -4 to 4 and z up to 4, in a 14 x 14 x 5 m world.
AnalyticDistanceField WallField() {
  AnalyticDistanceField f;
  f.SetGround(0.0);
  f.AddBox(Aabb(Vec3d(4.8, -4, -1), Vec3d(5.2, 4, 4)));
  return f;
}

const Aabb kBounds(Vec3d(-2, -7, 0), Vec3d(12, 7, 5));

// Against the true geometry: every point of the path keeps the drone radius.
void ExpectPathIsFree(const DistanceField& field, const std::vector<Vec3d>& path) {
  ASSERT_GE(path.size(), 2u);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double length = (path[i] - path[i - 1]).norm();
    for (double s = 0; s <= length; s += 0.01) {
      const Vec3d p = path[i - 1] + (path[i] - path[i - 1]) * (s / length);
      ASSERT_GT(field.Distance(p, nullptr), kRadius) << "segment " << i << " at " << p.transpose();
    }
  }
}

TEST(PathSearchTest, FindsAPathAroundAWall) {
  const AnalyticDistanceField field = WallField();
  const VoxelGridOccupancy map(field, kBounds, 0.25, kRadius);
  SimClock clock;
  const Vec3d start(0, 0, 2);
  const Vec3d goal(10, 0, 2);
  const PathSearchResult dut = SearchPath(map, start, goal, PathSearchOptions(), clock);
  ASSERT_TRUE(dut.ok()) << dut.message;
  EXPECT_EQ(dut.path_W.front(), start);
  EXPECT_EQ(dut.path_W.back(), goal);
  EXPECT_FALSE(dut.straight_line);
  ExpectPathIsFree(field, dut.path_W);
  // Around the wall end (y = +-4 plus the radius) or over it (z = 4 plus the radius): longer than 10 m.
  EXPECT_GT(dut.length_m, 10.5);
  EXPECT_LT(dut.length_m, 16.0);
  EXPECT_LE(dut.length_m, PathLength(dut.raw_path_W) + 1e-9);
  EXPECT_LT(dut.path_W.size(), dut.raw_path_W.size());
  EXPECT_GT(dut.expansions, 0);
}

TEST(PathSearchTest, ReportsNoPathInAClosedBox) {
  AnalyticDistanceField field;
  // Hollow box: six 0.3 m thick walls around the start, inner size 4 x 4 x 3.
  field.AddBox(Aabb(Vec3d(-2.3, -2.3, -0.3), Vec3d(2.3, 2.3, 0.0)));
  field.AddBox(Aabb(Vec3d(-2.3, -2.3, 3.0), Vec3d(2.3, 2.3, 3.3)));
  field.AddBox(Aabb(Vec3d(-2.3, -2.3, 0.0), Vec3d(-2.0, 2.3, 3.0)));
  field.AddBox(Aabb(Vec3d(2.0, -2.3, 0.0), Vec3d(2.3, 2.3, 3.0)));
  field.AddBox(Aabb(Vec3d(-2.3, -2.3, 0.0), Vec3d(2.3, -2.0, 3.0)));
  field.AddBox(Aabb(Vec3d(-2.3, 2.0, 0.0), Vec3d(2.3, 2.3, 3.0)));
  const VoxelGridOccupancy map(field, Aabb(Vec3d(-6, -6, -1), Vec3d(6, 6, 5)), 0.25, kRadius);
  SimClock clock;
  const PathSearchResult dut = SearchPath(map, Vec3d(0, 0, 1.5), Vec3d(5, 5, 1.5), PathSearchOptions(), clock);
  EXPECT_EQ(dut.status, PathSearchStatus::kNoPath) << dut.message;
  EXPECT_TRUE(dut.path_W.empty());
  EXPECT_NE(dut.message.find("no path"), std::string::npos);
  EXPECT_LE(dut.expansions, 16 * 16 * 12);  // at most the voxels inside the box were expanded
}

TEST(PathSearchTest, StopsAtTheExpansionBudget) {
  const AnalyticDistanceField field = WallField();
  const VoxelGridOccupancy map(field, kBounds, 0.25, kRadius);
  SimClock clock;
  PathSearchOptions options;
  options.max_expansions = 10;
  const PathSearchResult dut = SearchPath(map, Vec3d(0, 0, 2), Vec3d(10, 0, 2), options, clock);
  EXPECT_EQ(dut.status, PathSearchStatus::kBudgetExhausted);
  EXPECT_EQ(dut.expansions, 10);
}

class SteppingClock final : public Clock {
 public:
  [[nodiscard]] double NowSeconds() const override { return t_s_ += 0.001; }

 private:
  mutable double t_s_ = 0.0;
};

TEST(PathSearchTest, StopsAtTheTimeBudget) {
  const AnalyticDistanceField field = WallField();
  const VoxelGridOccupancy map(field, kBounds, 0.25, kRadius);
  SteppingClock clock;  // the deadline is checked every 256 expansions
  PathSearchOptions options;
  options.resolution_m = 0.25;
  options.heuristic_weight = 1.0;
  options.time_budget_s = 0.0005;
  const PathSearchResult dut = SearchPath(map, Vec3d(0, 0, 2), Vec3d(10, 0, 2), options, clock);
  EXPECT_EQ(dut.status, PathSearchStatus::kBudgetExhausted);
  EXPECT_EQ(dut.expansions, 256);
}

TEST(PathSearchTest, RejectsBlockedGoalAndOutsideStart) {
  const AnalyticDistanceField field = WallField();
  const VoxelGridOccupancy map(field, kBounds, 0.25, kRadius);
  SimClock clock;
  EXPECT_EQ(SearchPath(map, Vec3d(0, 0, 2), Vec3d(5, 0, 2), PathSearchOptions(), clock).status,
            PathSearchStatus::kGoalBlocked);
  EXPECT_EQ(SearchPath(map, Vec3d(-50, 0, 2), Vec3d(10, 0, 2), PathSearchOptions(), clock).status,
            PathSearchStatus::kStartBlocked);
  PathSearchOptions bad;
  bad.resolution_m = -1.0;
  const PathSearchResult r = SearchPath(map, Vec3d(0, 0, 2), Vec3d(10, 0, 2), bad, clock);
  EXPECT_EQ(r.status, PathSearchStatus::kInvalidOptions);
  EXPECT_NE(r.message.find("resolution_m"), std::string::npos);
  EXPECT_NE(r.message.find("-1"), std::string::npos);
}

TEST(PathSearchTest, UnknownSpacePolicyDecidesWhetherUnknownIsFlown) {
  AnalyticDistanceField field;  // empty world; only x < 4 is known
  const VoxelGridOccupancy map(field, Aabb(Vec3d(-1, -3, 0), Vec3d(9, 3, 3)), 0.25, kRadius,
                               Aabb(Vec3d(-1, -3, 0), Vec3d(4, 3, 3)));
  SimClock clock;
  PathSearchOptions options;
  options.unknown_policy = UnknownSpacePolicy::kFree;
  EXPECT_TRUE(SearchPath(map, Vec3d(0, 0, 1.5), Vec3d(8, 0, 1.5), options, clock).ok());
  options.unknown_policy = UnknownSpacePolicy::kOccupied;
  EXPECT_EQ(SearchPath(map, Vec3d(0, 0, 1.5), Vec3d(8, 0, 1.5), options, clock).status,
            PathSearchStatus::kGoalBlocked);
  EXPECT_TRUE(SearchPath(map, Vec3d(0, 0, 1.5), Vec3d(3, 1, 1.5), options, clock).ok());
}

TEST(PathSearchTest, GoalDirectedFliesStraightWithLineOfSightOnly) {
  const AnalyticDistanceField field = WallField();
  const VoxelGridOccupancy map(field, kBounds, 0.25, kRadius);
  SimClock clock;
  const PathSearchResult straight =
      SearchPathGoalDirected(map, Vec3d(0, 0, 2), Vec3d(3, 2, 2.5), PathSearchOptions(), clock);
  ASSERT_TRUE(straight.ok());
  EXPECT_TRUE(straight.straight_line);
  EXPECT_EQ(straight.path_W.size(), 2u);
  EXPECT_EQ(straight.expansions, 0);
  const PathSearchResult around =
      SearchPathGoalDirected(map, Vec3d(0, 0, 2), Vec3d(10, 0, 2), PathSearchOptions(), clock);
  ASSERT_TRUE(around.ok());
  EXPECT_FALSE(around.straight_line);
  ExpectPathIsFree(field, around.path_W);
}

TEST(PathSearchTest, ShortenPathKeepsEndsAndDropsCollinearPoints) {
  AnalyticDistanceField field;
  const VoxelGridOccupancy map(field, Aabb(Vec3d(-1, -1, -1), Vec3d(10, 10, 10)), 0.5, 0.1);
  const std::vector<Vec3d> path{Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(2, 0, 0), Vec3d(3, 1, 0)};
  const std::vector<Vec3d> dut = ShortenPath(map, path, 0.1, UnknownSpacePolicy::kOccupied);
  ASSERT_EQ(dut.size(), 2u);
  EXPECT_EQ(dut.front(), path.front());
  EXPECT_EQ(dut.back(), path.back());
}

TEST(PathSearchOptionsTest, LoadsFromYamlAndValidates) {
  PathSearchOptions o;
  ASSERT_TRUE(LoadOptionsFromYaml("resolution_m: 0.25\nunknown_policy: occupied\n", "test.yaml", &o).ok());
  EXPECT_EQ(o.resolution_m, 0.25);
  EXPECT_EQ(o.unknown_policy, UnknownSpacePolicy::kOccupied);
  EXPECT_EQ(o.Validate(), "");
  EXPECT_FALSE(LoadOptionsFromYaml("unknown_policy: maybe\n", "test.yaml", &o).ok());
  o.heuristic_weight = 0.5;
  EXPECT_NE(o.Validate().find("heuristic_weight"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::planning
