#include "airhunt/sim/ground_truth_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>

#include "airhunt/sim/episode.hpp"

namespace airhunt::sim {
namespace {

/// Nearest-surface distance from p, capped at `cap_m` (returned when nothing is closer).
double Clearance(const world::RayCaster& caster, const Vec3d& p, double cap_m) {
  const auto c = caster.Closest(p.cast<float>(), static_cast<float>(cap_m));
  return c ? static_cast<double>(c->distance_m) : cap_m;
}

/// Point of the goal region nearest to `p` (p itself when inside): on the way to the box's
/// closest point, stopped `radius` short of it.
Vec3d NearestGoalPoint(const Vec3d& p, const world::SceneObject& target, double radius) {
  const Aabb b = target.Bounds();
  const Vec3d q = p.cwiseMax(b.min).cwiseMin(b.max);
  const double d = (p - q).norm();
  if (d <= radius) return p;
  return p + (q - p) * ((d - radius) / d);
}

struct Neighbour {
  int di, dj, dk;
  double length;
};

std::array<Neighbour, 26> MakeNeighbours(double cell) {
  std::array<Neighbour, 26> out{};
  int n = 0;
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        out[n++] = {di, dj, dk, cell * std::sqrt(static_cast<double>(di * di + dj * dj + dk * dk))};
      }
  return out;
}

constexpr int kBias = 1 << 20;
std::int64_t Key(int i, int j, int k) {
  return (static_cast<std::int64_t>(i + kBias) << 42) | (static_cast<std::int64_t>(j + kBias) << 21) |
         static_cast<std::int64_t>(k + kBias);
}

struct NodeData {
  double g = std::numeric_limits<double>::infinity();
  double clearance = -1.0;  ///< < 0: not queried yet
  std::int64_t parent = -1;
  bool closed = false;
};

}  // namespace

std::string GroundTruthPathOptions::Validate() const {
  if (!(drone_radius_m >= 0.0)) return FieldError("drone_radius_m", drone_radius_m, "must be >= 0");
  if (!(success_radius_m > 0.0)) return FieldError("success_radius_m", success_radius_m, "must be > 0");
  if (!(cell_m > 0.0)) return FieldError("cell_m", cell_m, "must be > 0");
  if (max_expansions < 1) return FieldError("max_expansions", max_expansions, "must be >= 1");
  return "";
}

void VisitFields(FieldVisitor& v, GroundTruthPathOptions& o) {
  v.Field("drone_radius_m", &o.drone_radius_m, "geometry inflation: the drone's collision radius [m]");
  v.Field("success_radius_m", &o.success_radius_m, "goal region: distance to the target's box [m]");
  v.Field("cell_m", &o.cell_m, "search lattice spacing [m]");
  v.Field("max_expansions", &o.max_expansions, "A* expansion budget");
}

bool SegmentIsFree(const world::RayCaster& caster, const Vec3d& a, const Vec3d& b, double radius) {
  const double length = (b - a).norm();
  const Vec3d dir = length > 0.0 ? Vec3d((b - a) / length) : Vec3d::UnitX();
  // Sphere tracing: the ball of radius `clearance` around p is empty, so the sphere may advance
  // by clearance - radius. The minimum step keeps grazing contacts from stalling the march; a
  // gap below it counts as a collision (1 mm, far below any sensor resolution).
  constexpr double kMinStep = 1e-3;
  double t = 0.0;
  while (true) {
    const Vec3d p = a + dir * std::min(t, length);
    const double cap = std::min(10.0, length - std::min(t, length) + radius + 1.0);
    const double c = Clearance(caster, p, cap);
    if (c <= radius) return false;
    if (t >= length) return true;
    t += std::max(c - radius, kMinStep);
    if (c - radius < kMinStep) return false;
  }
}

Result<GroundTruthPath> ShortestPathToTarget(const world::Scene& scene, const world::RayCaster& caster,
                                             const Vec3d& start, const world::SceneObject& target,
                                             const GroundTruthPathOptions& o, const Clock* clock) {
  if (const std::string why = o.Validate(); !why.empty()) return InvalidArgument("ground-truth path options: " + why);
  const double t0 = clock ? clock->NowSeconds() : 0.0;
  const auto& fv = scene.flight_volume;
  if (!fv.Contains(start)) {
    return InvalidArgument(fmt::format("ground-truth path: start ({:.2f}, {:.2f}, {:.2f}) is outside the flight volume",
                                       start.x(), start.y(), start.z()));
  }
  const double r = o.drone_radius_m;
  const double R = o.success_radius_m;
  // End points are aimed 1 µm inside the goal region so that rounding cannot leave them just
  // outside it (the success test is DistanceToObject <= radius).
  const double R_aim = R - 1e-6;
  if (Clearance(caster, start, r + 1.0) <= r) {
    return InvalidArgument(fmt::format("ground-truth path: start ({:.2f}, {:.2f}, {:.2f}) is in collision",
                                       start.x(), start.y(), start.z()));
  }
  GroundTruthPath out;
  auto finish = [&](std::vector<Vec3d> points) -> Result<GroundTruthPath> {
    out.waypoints_W = std::move(points);
    out.length_m = 0.0;
    for (std::size_t i = 1; i < out.waypoints_W.size(); ++i) {
      out.length_m += (out.waypoints_W[i] - out.waypoints_W[i - 1]).norm();
    }
    out.seconds = clock ? clock->NowSeconds() - t0 : 0.0;
    return out;
  };

  const Vec3d direct = NearestGoalPoint(start, target, R_aim);
  if (fv.Contains(direct) && SegmentIsFree(caster, start, direct, r)) {
    out.straight = true;
    return finish(direct == start ? std::vector<Vec3d>{start} : std::vector<Vec3d>{start, direct});
  }

  const double cell = o.cell_m;
  const auto neighbours = MakeNeighbours(cell);
  const double query_cap = r + cell * std::sqrt(3.0);
  std::unordered_map<std::int64_t, NodeData> nodes;
  nodes.reserve(1 << 14);
  auto position = [&](std::int64_t key) {
    const int i = static_cast<int>((key >> 42) & ((1 << 22) - 1)) - kBias;
    const int j = static_cast<int>((key >> 21) & ((1 << 21) - 1)) - kBias;
    const int k = static_cast<int>(key & ((1 << 21) - 1)) - kBias;
    return Vec3d(start + cell * Vec3d(i, j, k));
  };
  auto clearance_of = [&](NodeData& n, const Vec3d& p) {
    if (n.clearance < 0.0) n.clearance = Clearance(caster, p, query_cap);
    return n.clearance;
  };
  auto heuristic = [&](const Vec3d& p) { return std::max(0.0, DistanceToObject(p, target) - R); };

  using Entry = std::pair<double, std::int64_t>;  // (f, key)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::int64_t start_key = Key(0, 0, 0);
  nodes[start_key].g = 0.0;
  open.push({heuristic(start), start_key});
  std::int64_t goal_key = -1;
  while (!open.empty()) {
    const auto [f, key] = open.top();
    open.pop();
    NodeData& node = nodes[key];
    if (node.closed) continue;
    node.closed = true;
    const Vec3d p = position(key);
    if (DistanceToObject(p, target) <= R) {
      goal_key = key;
      break;
    }
    if (++out.expansions > o.max_expansions) {
      return Timeout(fmt::format("ground-truth path: no path to target {} within {} A* expansions (cell {} m)",
                                 target.instance_id, o.max_expansions, cell));
    }
    const double g = node.g;
    const double cp = clearance_of(node, p);
    const int i = static_cast<int>((key >> 42) & ((1 << 22) - 1)) - kBias;
    const int j = static_cast<int>((key >> 21) & ((1 << 21) - 1)) - kBias;
    const int k = static_cast<int>(key & ((1 << 21) - 1)) - kBias;
    for (const Neighbour& nb : neighbours) {
      const std::int64_t nk = Key(i + nb.di, j + nb.dj, k + nb.dk);
      const Vec3d q = p + cell * Vec3d(nb.di, nb.dj, nb.dk);
      if (!fv.Contains(q)) continue;
      NodeData& next = nodes[nk];
      if (next.closed || g + nb.length >= next.g) continue;
      const double cq = clearance_of(next, q);
      if (cq <= r) continue;
      // Two empty balls cover the segment when their free radii add up to its length.
      const bool free = (cp - r) + (cq - r) >= nb.length || SegmentIsFree(caster, p, q, r);
      if (!free) continue;
      next.g = g + nb.length;
      next.parent = key;
      open.push({next.g + heuristic(q), nk});
    }
  }
  if (goal_key < 0) {
    return Infeasible(fmt::format("ground-truth path: target {} ({}) is unreachable inside the flight volume",
                                  target.instance_id, target.Describe()));
  }
  std::vector<Vec3d> lattice;
  for (std::int64_t k = goal_key; k >= 0; k = nodes[k].parent) lattice.push_back(position(k));
  std::reverse(lattice.begin(), lattice.end());
  lattice.front() = start;

  // String pulling: from each anchor jump to the farthest lattice point still visible.
  std::vector<Vec3d> pulled{lattice.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < lattice.size()) {
    std::size_t best = anchor + 1;
    for (std::size_t j = anchor + 2; j < lattice.size(); ++j) {
      if (!SegmentIsFree(caster, lattice[anchor], lattice[j], r)) break;
      best = j;
    }
    pulled.push_back(lattice[best]);
    anchor = best;
  }
  // Cut the end: from the last-but-one point, head straight for the goal region if free, else
  // stop where the last leg first enters it (bisection on the leg).
  if (pulled.size() >= 2) {
    const Vec3d a = pulled[pulled.size() - 2];
    const Vec3d g = NearestGoalPoint(a, target, R_aim);
    if (fv.Contains(g) && SegmentIsFree(caster, a, g, r)) {
      pulled.back() = g;
    } else {
      const Vec3d b = pulled.back();
      double lo = 0.0;
      double hi = 1.0;
      for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (lo + hi);
        (DistanceToObject(a + (b - a) * mid, target) <= R ? hi : lo) = mid;
      }
      pulled.back() = a + (b - a) * hi;
    }
  }
  return finish(std::move(pulled));
}

}  // namespace airhunt::sim
