#include "airhunt/planning/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>

#include <fmt/format.h>

namespace airhunt::planning {

std::string PathSearchOptions::Validate() const {
  if (!(resolution_m > 0.0)) return FieldError("resolution_m", resolution_m, "must be > 0");
  if (!(heuristic_weight >= 1.0)) return FieldError("heuristic_weight", heuristic_weight, "must be >= 1");
  if (max_expansions < 1) return FieldError("max_expansions", max_expansions, "must be >= 1");
  if (!(time_budget_s >= 0.0)) return FieldError("time_budget_s", time_budget_s, "must be >= 0");
  if (!(line_of_sight_step_m > 0.0)) return FieldError("line_of_sight_step_m", line_of_sight_step_m, "must be > 0");
  if (!(search_margin_m >= 0.0)) return FieldError("search_margin_m", search_margin_m, "must be >= 0");
  return "";
}

void VisitFields(FieldVisitor& v, PathSearchOptions& o) {
  v.Field("resolution_m", &o.resolution_m, "A* grid resolution [m]");
  v.Enum("unknown_policy", &o.unknown_policy,
         {{"free", UnknownSpacePolicy::kFree}, {"occupied", UnknownSpacePolicy::kOccupied}},
         "how unobserved voxels are treated");
  v.Field("heuristic_weight", &o.heuristic_weight, "A* heuristic inflation (1 = optimal)");
  v.Field("max_expansions", &o.max_expansions, "node expansion budget");
  v.Field("time_budget_s", &o.time_budget_s, "search time budget [s] (0 = none)");
  v.Field("line_of_sight_step_m", &o.line_of_sight_step_m, "segment check step [m], finer than the map voxels");
  v.Field("shorten_path", &o.shorten_path, "prune the voxel path by line of sight");
  v.Field("search_margin_m", &o.search_margin_m, "search box margin around start and goal [m]");
  v.Field("allow_occupied_start", &o.allow_occupied_start, "accept a start inside the inflated margin");
}

const char* PathSearchStatusName(PathSearchStatus s) {
  switch (s) {
    case PathSearchStatus::kNotRun: return "not_run";
    case PathSearchStatus::kOk: return "ok";
    case PathSearchStatus::kNoPath: return "no_path";
    case PathSearchStatus::kBudgetExhausted: return "budget_exhausted";
    case PathSearchStatus::kStartBlocked: return "start_blocked";
    case PathSearchStatus::kGoalBlocked: return "goal_blocked";
    case PathSearchStatus::kInvalidOptions: return "invalid_options";
  }
  return "unknown";
}

bool IsTraversable(const OccupancyQuery& map, const Vec3d& p_W, UnknownSpacePolicy policy) {
  if (map.IsFree(p_W)) return true;
  return policy == UnknownSpacePolicy::kFree && !map.IsKnown(p_W) && map.Bounds().Contains(p_W);
}

namespace {

// The samples of SegmentIsTraversable strictly between the ends.
bool InteriorIsTraversable(const OccupancyQuery& map, const Vec3d& a_W, const Vec3d& b_W, double step_m,
                           UnknownSpacePolicy policy) {
  const double length = (b_W - a_W).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step_m)));
  for (int i = 1; i < n; ++i) {
    if (!IsTraversable(map, a_W + (b_W - a_W) * (static_cast<double>(i) / n), policy)) return false;
  }
  return true;
}

}  // namespace

bool SegmentIsTraversable(const OccupancyQuery& map, const Vec3d& a_W, const Vec3d& b_W, double step_m,
                          UnknownSpacePolicy policy) {
  return IsTraversable(map, a_W, policy) && IsTraversable(map, b_W, policy) &&
         InteriorIsTraversable(map, a_W, b_W, step_m, policy);
}

double PathLength(const std::vector<Vec3d>& path_W) {
  double l = 0.0;
  for (std::size_t i = 1; i < path_W.size(); ++i) l += (path_W[i] - path_W[i - 1]).norm();
  return l;
}

std::vector<Vec3d> ShortenPath(const OccupancyQuery& map, const std::vector<Vec3d>& path_W, double step_m,
                               UnknownSpacePolicy policy) {
  if (path_W.size() <= 2) return path_W;
  std::vector<Vec3d> out{path_W.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < path_W.size()) {
    std::size_t next = anchor + 1;
    while (next + 1 < path_W.size() && SegmentIsTraversable(map, path_W[anchor], path_W[next + 1], step_m, policy)) {
      ++next;
    }
    out.push_back(path_W[next]);
    anchor = next;
  }
  return out;
}

namespace {

struct OpenEntry {
  double f;
  double g;
  std::int64_t key;
  bool operator>(const OpenEntry& o) const { return f > o.f; }
};

struct NodeRecord {
  double g;
  std::int64_t parent;
  bool closed;
};

PathSearchResult Fail(PathSearchResult r, PathSearchStatus s, std::string message) {
  r.status = s;
  r.message = std::move(message);
  r.path_W.clear();
  return r;
}

}  // namespace

PathSearchResult SearchPath(const OccupancyQuery& map, const Vec3d& start_W, const Vec3d& goal_W,
                            const PathSearchOptions& options, const Clock& clock) {
  const Stopwatch total(clock);
  PathSearchResult result;
  if (const std::string why = options.Validate(); !why.empty()) {
    return Fail(result, PathSearchStatus::kInvalidOptions, "path search options: " + why);
  }
  const Aabb bounds = map.Bounds();
  const UnknownSpacePolicy policy = options.unknown_policy;
  const double res = options.resolution_m;
  if (!bounds.Contains(start_W)) {
    return Fail(result, PathSearchStatus::kStartBlocked,
                fmt::format("start ({:.2f}, {:.2f}, {:.2f}) is outside the map", start_W.x(), start_W.y(), start_W.z()));
  }
  if (!bounds.Contains(goal_W) || !IsTraversable(map, goal_W, policy)) {
    return Fail(result, PathSearchStatus::kGoalBlocked,
                fmt::format("goal ({:.2f}, {:.2f}, {:.2f}) is outside the map or not free", goal_W.x(), goal_W.y(),
                            goal_W.z()));
  }
  if (!options.allow_occupied_start && !IsTraversable(map, start_W, policy)) {
    return Fail(result, PathSearchStatus::kStartBlocked, "start is inside the inflated obstacle margin");
  }

  // Grid anchored at the map's minimum corner, clipped to a box around start and goal.
  Vec3i grid_size;
  for (int i = 0; i < 3; ++i) grid_size[i] = std::max(1, static_cast<int>(std::ceil(bounds.Size()[i] / res - 1e-9)));
  auto to_cell = [&](const Vec3d& p) {
    Vec3i c;
    for (int i = 0; i < 3; ++i) c[i] = std::clamp(static_cast<int>(std::floor((p[i] - bounds.min[i]) / res)), 0, grid_size[i] - 1);
    return c;
  };
  const Vec3i start_c = to_cell(start_W);
  const Vec3i goal_c = to_cell(goal_W);
  const int margin_cells = static_cast<int>(std::ceil(options.search_margin_m / res));
  const Vec3i lo = (start_c.cwiseMin(goal_c) - Vec3i::Constant(margin_cells)).cwiseMax(Vec3i::Zero());
  const Vec3i hi = (start_c.cwiseMax(goal_c) + Vec3i::Constant(margin_cells)).cwiseMin(grid_size - Vec3i::Ones());
  const std::int64_t sx = grid_size.x();
  const std::int64_t sy = grid_size.y();
  auto key_of = [&](const Vec3i& c) { return (static_cast<std::int64_t>(c.z()) * sy + c.y()) * sx + c.x(); };
  auto cell_of = [&](std::int64_t k) {
    return Vec3i(static_cast<int>(k % sx), static_cast<int>((k / sx) % sy), static_cast<int>(k / (sx * sy)));
  };
  auto center = [&](const Vec3i& c) { return Vec3d(bounds.min + res * (c.cast<double>() + Vec3d::Constant(0.5))); };
  auto heuristic = [&](const Vec3i& c) {
    Vec3d d = (c - goal_c).cast<double>().cwiseAbs();
    std::sort(d.data(), d.data() + 3);  // d[0] <= d[1] <= d[2]
    return res * (std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]));
  };

  const bool start_free = IsTraversable(map, start_W, policy);
  const Deadline deadline = options.time_budget_s > 0.0 ? Deadline(clock, options.time_budget_s) : Deadline();
  const std::int64_t start_key = key_of(start_c);
  const std::int64_t goal_key = key_of(goal_c);
  std::unordered_map<std::int64_t, NodeRecord> nodes;
  nodes.reserve(4096);
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<>> open;
  nodes[start_key] = {0.0, -1, false};
  open.push({options.heuristic_weight * heuristic(start_c), 0.0, start_key});
  bool found = start_key == goal_key;
  PathSearchStatus fail_status = PathSearchStatus::kNoPath;
  while (!found && !open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    NodeRecord& rec = nodes[top.key];
    if (rec.closed || top.g > rec.g) continue;
    rec.closed = true;
    if (top.key == goal_key) {
      found = true;
      break;
    }
    if (++result.expansions >= options.max_expansions || ((result.expansions & 255) == 0 && deadline.Expired())) {
      fail_status = PathSearchStatus::kBudgetExhausted;
      break;
    }
    const Vec3i c = cell_of(top.key);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Vec3i n = c + Vec3i(dx, dy, dz);
          if ((n.array() < lo.array()).any() || (n.array() > hi.array()).any()) continue;
          const std::int64_t nk = key_of(n);
          const double g = top.g + res * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          auto it = nodes.find(nk);
          if (it != nodes.end() && (it->second.closed || it->second.g <= g)) continue;
          // The map may be finer than the search grid: check the whole edge, not only its end.
          // Edges out of the start node begin at the exact start (its voxel centre may lie in
          // the inflated margin even when the start does not); a start inside the margin only
          // needs free neighbours.
          // Both ends are known traversable here (the expanded node, or the free start, and the
          // neighbour just tested), so only the edge's interior samples are left.
          const bool from_start = top.key == start_key;
          const bool check_edge = res > options.line_of_sight_step_m && (!from_start || start_free);
          if (it == nodes.end() && nk != goal_key &&
              (!IsTraversable(map, center(n), policy) ||
               (check_edge && !InteriorIsTraversable(map, from_start ? start_W : center(c), center(n),
                                                     options.line_of_sight_step_m, policy)))) {
            nodes[nk] = {0.0, -1, true};  // blocked: remember so it is tested once
            continue;
          }
          nodes[nk] = {g, top.key, false};
          open.push({g + options.heuristic_weight * heuristic(n), g, nk});
        }
      }
    }
  }
  result.search_time_s = total.ElapsedSeconds();
  if (!found) {
    result.total_time_s = total.ElapsedSeconds();
    return Fail(result, fail_status,
                fail_status == PathSearchStatus::kNoPath
                    ? fmt::format("no path: free space exhausted after {} expansions", result.expansions)
                    : fmt::format("search budget exhausted after {} expansions", result.expansions));
  }
  std::vector<Vec3d> raw;
  for (std::int64_t k = nodes[goal_key].parent; k != -1 && k != start_key; k = nodes[k].parent) raw.push_back(center(cell_of(k)));
  raw.push_back(start_W);
  std::reverse(raw.begin(), raw.end());
  raw.push_back(goal_W);
  result.raw_path_W = raw;
  result.path_W = options.shorten_path ? ShortenPath(map, raw, options.line_of_sight_step_m, policy) : raw;
  result.length_m = PathLength(result.path_W);
  result.status = PathSearchStatus::kOk;
  result.total_time_s = total.ElapsedSeconds();
  return result;
}

PathSearchResult SearchPathGoalDirected(const OccupancyQuery& map, const Vec3d& start_W, const Vec3d& goal_W,
                                        const PathSearchOptions& options, const Clock& clock) {
  const Stopwatch total(clock);
  if (options.Validate().empty() &&
      SegmentIsTraversable(map, start_W, goal_W, options.line_of_sight_step_m, options.unknown_policy)) {
    PathSearchResult r;
    r.status = PathSearchStatus::kOk;
    r.straight_line = true;
    r.path_W = {start_W, goal_W};
    r.raw_path_W = r.path_W;
    r.length_m = (goal_W - start_W).norm();
    r.total_time_s = total.ElapsedSeconds();
    return r;
  }
  return SearchPath(map, start_W, goal_W, options, clock);
}

}  // namespace airhunt::planning
