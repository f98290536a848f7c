// The four scene families. Each paints the ground raster, adds structures (which block the
// raster), then places its object quota. Every random draw comes from a named stream of the
// layout, so adding draws to one stage does not reshuffle another.

#include <algorithm>
#include <cmath>

#include "airhunt/world/generator_internal.hpp"

namespace airhunt::world::internal {
namespace {

using S = SurfaceClass;

constexpr Rgb kFacades[] = {{210, 195, 170}, {185, 180, 175}, {165, 95, 75},  {230, 225, 215},
                            {150, 150, 160}, {200, 170, 120}, {120, 125, 135}};
constexpr Rgb kRoofs[] = {{90, 90, 95}, {150, 70, 55}, {120, 100, 85}, {70, 75, 80}};
constexpr Rgb kVeniceFacades[] = {{215, 160, 100}, {200, 110, 80}, {225, 195, 140}, {190, 130, 110},
                                  {235, 215, 185}};

template <std::size_t N>
Rgb Pick(Rng& r, const Rgb (&palette)[N]) {
  return palette[static_cast<std::size_t>(r.UniformInt(0, static_cast<std::int64_t>(N) - 1))];
}

// Centre lines of streets/canals: first offset then irregular pitch, staying `margin` inside.
std::vector<double> Lines(Rng& r, double lo, double hi, double pitch_lo, double pitch_hi, double margin) {
  std::vector<double> out;
  for (double x = lo + r.Uniform(0.4, 0.8) * pitch_lo; x < hi - margin; x += r.Uniform(pitch_lo, pitch_hi)) {
    out.push_back(x);
  }
  return out;
}

// Intervals between consecutive lines (inset by `inset` from each line), including the edges.
std::vector<std::pair<double, double>> Gaps(const std::vector<double>& lines, double lo, double hi, double inset) {
  std::vector<std::pair<double, double>> out;
  double prev = lo - inset;
  for (double x : lines) {
    out.emplace_back(prev + inset, x - inset);
    prev = x;
  }
  out.emplace_back(prev + inset, hi);
  if (!out.empty() && out.front().first < lo) out.front().first = lo;
  return out;
}

// Trees on a jittered grid over cells of class `on`, keeping `clear_m` from other classes.
void ScatterTrees(Layout& L, double x0, double y0, double x1, double y1, double pitch, double prob, S on,
                  double conifer_share, double h_lo, double h_hi, double clear_m) {
  Rng& r = L.rng("trees");
  pitch /= std::sqrt(std::max(L.options().tree_density, 1e-3));
  if (L.options().tree_density <= 0.0) return;
  for (double y = y0 + 0.5 * pitch; y < y1; y += pitch) {
    for (double x = x0 + 0.5 * pitch; x < x1; x += pitch) {
      const double px = x + r.Uniform(-0.4, 0.4) * pitch, py = y + r.Uniform(-0.4, 0.4) * pitch;
      const bool keep = r.Bernoulli(prob);
      const double h = r.Uniform(h_lo, h_hi);
      const bool conifer = r.Bernoulli(conifer_share);
      if (!keep || L.At(px, py) != on || L.IsBlocked(px, py)) continue;
      bool clear = true;
      for (int k = 0; k < 8 && clear; ++k) {
        const double a = kPi * k / 4.0;
        const S s = L.At(px + clear_m * std::cos(a), py + clear_m * std::sin(a));
        clear = s == on && !L.IsBlocked(px + clear_m * std::cos(a), py + clear_m * std::sin(a));
      }
      if (clear) L.AddTree(px, py, h, conifer);
    }
  }
}

// Lamp posts every `spacing` along a straight line, where the ground is `on` and free.
void LampsAlong(Layout& L, const Vec2d& a, const Vec2d& b, double spacing, S on, double arm_yaw) {
  const double len = (b - a).norm();
  for (double t = 0.5 * spacing; t < len; t += spacing) {
    const Vec2d p = a + (b - a) * (t / len);
    if (L.At(p.x(), p.y()) != on || L.IsBlocked(p.x(), p.y())) continue;
    L.AddLampPost(p.x(), p.y(), arm_yaw);
  }
}

void DarkPatches(Layout& L, double x0, double y0, double x1, double y1, int count, S over) {
  Rng& r = L.rng("dark_patches");
  for (int k = 0; k < count; ++k) {
    const double cx = r.Uniform(x0, x1), cy = r.Uniform(y0, y1);
    const double rx = r.Uniform(1.5, 4.0), ry = r.Uniform(1.0, 2.5);
    L.PaintEllipseOver(cx, cy, rx, ry, S::kDarkPatch, over);
  }
}

}  // namespace

void BuildDowntown(Layout& L) {
  const double h = L.Half();
  Rng& r = L.rng("layout");
  const double road = 6.0, walk = 4.0;
  const auto xs = Lines(r, -h, h, 70.0, 110.0, 25.0);
  const auto ys = Lines(r, -h, h, 70.0, 110.0, 25.0);
  for (double x : xs) L.PaintRect(x - road - walk, -h, x + road + walk, h, S::kSidewalk);
  for (double y : ys) L.PaintRect(-h, y - road - walk, h, y + road + walk, S::kSidewalk);
  for (double x : xs) L.PaintRect(x - road, -h, x + road, h, S::kRoad);
  for (double y : ys) L.PaintRect(-h, y - road, h, y + road, S::kRoad);

  struct Block { double x0, y0, x1, y1; int kind; };
  std::vector<Block> blocks;
  for (const auto& [bx0, bx1] : Gaps(xs, -h, h, road + walk)) {
    for (const auto& [by0, by1] : Gaps(ys, -h, h, road + walk)) {
      const double u = r.Uniform01();
      int kind = u < 0.55 ? 0 : u < 0.67 ? 1 : u < 0.79 ? 2 : 3;  // buildings, plaza, parking, park
      if (bx1 - bx0 < 20.0 || by1 - by0 < 20.0) kind = 3;
      blocks.push_back({bx0, by0, bx1, by1, kind});
    }
  }
  for (const Block& b : blocks) {
    if (b.kind == 0) {
      L.PaintRect(b.x0, b.y0, b.x1, b.y1, S::kSidewalk);
    } else if (b.kind == 1) {
      L.PaintRect(b.x0, b.y0, b.x1, b.y1, S::kPlaza);
      L.PaintRect(0.5 * (b.x0 + b.x1) - 8, b.y0 + 6, 0.5 * (b.x0 + b.x1) + 8, b.y0 + 14, S::kGrass);
    } else if (b.kind == 2) {
      L.PaintRect(b.x0, b.y0, b.x1, b.y1, S::kParking);
    } else {
      L.PaintRect(b.x0, b.y0, b.x1, b.y1, S::kGrass);
      const double mx = r.Uniform(b.x0 + 0.3 * (b.x1 - b.x0), b.x1 - 0.3 * (b.x1 - b.x0));
      L.PaintRect(mx - 1.5, b.y0, mx + 1.5, b.y1, S::kDirtPath);
      const double my = r.Uniform(b.y0 + 0.3 * (b.y1 - b.y0), b.y1 - 0.3 * (b.y1 - b.y0));
      L.PaintRect(b.x0, my - 1.5, b.x1, my + 1.5, S::kDirtPath);
      DarkPatches(L, b.x0 + 5, b.y0 + 5, b.x1 - 5, b.y1 - 5, 2, S::kGrass);
    }
  }
  Rng& rb = L.rng("buildings");
  for (const Block& b : blocks) {
    if (b.kind != 0) continue;
    const int nx = std::max(1, static_cast<int>(std::lround((b.x1 - b.x0) / 35.0)));
    const int ny = std::max(1, static_cast<int>(std::lround((b.y1 - b.y0) / 35.0)));
    const double lw = (b.x1 - b.x0 - 6.0) / nx, lh = (b.y1 - b.y0 - 6.0) / ny;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const double x0 = b.x0 + 3.0 + i * lw + 1.0, x1 = x0 + lw - 2.0;
        const double y0 = b.y0 + 3.0 + j * lh + 1.0, y1 = y0 + lh - 2.0;
        if (rb.Bernoulli(0.1)) {
          L.PaintRect(x0, y0, x1, y1, S::kPlaza);
          continue;
        }
        const double height = rb.Bernoulli(0.2) ? rb.Uniform(30.0, 50.0) : rb.Uniform(8.0, 30.0);
        const bool stairs = rb.Bernoulli(0.3);
        L.AddBuilding(x0, y0 + (stairs ? 1.2 : 0.0), x1, y1, height, Pick(rb, kFacades), Pick(rb, kRoofs));
        if (stairs) L.AddStairs(0.5 * (x0 + x1), y0 - 0.2, 0.5 * kPi, 3.0);
      }
    }
  }
  for (const Block& b : blocks) {
    if (b.kind == 3) ScatterTrees(L, b.x0, b.y0, b.x1, b.y1, 10.0, 0.65, S::kGrass, 0.2, 6.0, 14.0, 1.5);
    if (b.kind == 1) ScatterTrees(L, b.x0, b.y0, b.x1, b.y1, 14.0, 0.25, S::kPlaza, 0.0, 5.0, 9.0, 1.0);
    if (b.kind == 2) {
      LampsAlong(L, Vec2d(b.x0 + 1, 0.5 * (b.y0 + b.y1)), Vec2d(b.x1 - 1, 0.5 * (b.y0 + b.y1)), 20.0, S::kParking, 0.0);
      // Fences along the back and one side of the lot (thin obstacles), leaving the street sides open.
      L.AddFence(Vec2d(b.x0 + 0.5, b.y1 - 0.5), Vec2d(b.x1 - 0.5, b.y1 - 0.5));
      L.AddFence(Vec2d(b.x1 - 0.5, b.y0 + 8.0), Vec2d(b.x1 - 0.5, b.y1 - 0.5));
    }
  }
  for (double x : xs) {
    LampsAlong(L, Vec2d(x - road - 0.6, -h), Vec2d(x - road - 0.6, h), 30.0, S::kSidewalk, 0.0);
    LampsAlong(L, Vec2d(x + road + 0.6, -h + 15), Vec2d(x + road + 0.6, h), 30.0, S::kSidewalk, kPi);
  }
  for (double y : ys) {
    LampsAlong(L, Vec2d(-h, y - road - 0.6), Vec2d(h, y - road - 0.6), 30.0, S::kSidewalk, 0.5 * kPi);
  }
  L.PlaceQuotas({{"car", 45},          {"truck", 8},         {"bus", 5},          {"motorcycle", 8},
                 {"bicycle", 10},      {"scooter", 6},       {"traffic_cone", 10}, {"bench", 15},
                 {"trash_bin", 15},    {"fire_hydrant", 10}, {"mailbox", 8},      {"phone_booth", 5},
                 {"statue", 4},        {"fountain", 3},      {"solar_panel", 10}, {"ac_unit", 15},
                 {"satellite_dish", 6}, {"dumpster", 6},     {"planter", 10},     {"beach_umbrella", 4},
                 {"picnic_table", 3},  {"swing_set", 2},     {"playground_slide", 2}},
                500.0 * 500.0);
}

void BuildCabinlake(Layout& L) {
  const double h = L.Half(), size = 2.0 * h;
  Rng& r = L.rng("layout");
  L.PaintRect(-h, -h, h, h, S::kForestFloor);
  const double cx = r.Uniform(-0.08, 0.08) * size, cy = r.Uniform(-0.08, 0.08) * size;
  const double rx = r.Uniform(0.2, 0.26) * size, ry = r.Uniform(0.15, 0.2) * size;
  for (int k = 0; k < 6; ++k) {
    const double a = r.Uniform(0.0, 2.0 * kPi), d = r.Uniform(1.2, 1.8);
    L.PaintEllipse(cx + d * rx * std::cos(a), cy + d * ry * std::sin(a), r.Uniform(25, 60), r.Uniform(20, 45),
                   S::kGrass);
  }
  L.PaintEllipse(cx, cy, rx + 45, ry + 45, S::kGrass);
  L.PaintEllipse(cx, cy, rx + 20, ry + 20, S::kBeach);
  L.PaintEllipse(cx, cy, rx, ry, S::kWater);
  // Ring road outside the lawn, plus an access road to the south edge.
  const double rrx = rx + 62, rry = ry + 62;
  for (double t = 0; t < 2 * kPi; t += 0.5 / std::max(rrx, rry)) {
    L.PaintDisk(cx + rrx * std::cos(t), cy + rry * std::sin(t), 3.5, S::kRoad);
  }
  L.PaintRect(cx - 3.5, -h, cx + 3.5, cy - rry, S::kRoad);
  for (int k = 0; k < 4; ++k) {
    const double t = r.Uniform(0.0, 2.0 * kPi);
    const Vec2d a(cx + (rrx - 3) * std::cos(t), cy + (rry - 3) * std::sin(t));
    const Vec2d b(cx + (rx + 10) * std::cos(t), cy + (ry + 10) * std::sin(t));
    for (double s = 0; s <= 1.0; s += 0.01) {
      const Vec2d p = a + (b - a) * s;
      L.PaintDisk(p.x(), p.y(), 1.3, S::kDirtPath);
    }
  }
  std::vector<Vec2d> lots;
  for (int k = 0; k < 2; ++k) {
    const double t = r.Uniform(0.0, 2.0 * kPi);
    const Vec2d p(cx + (rrx + 22) * std::cos(t), cy + (rry + 22) * std::sin(t));
    L.PaintRect(p.x() - 20, p.y() - 13, p.x() + 20, p.y() + 13, S::kParking);
    lots.push_back(p);
  }
  DarkPatches(L, cx - rx - 45, cy - ry - 45, cx + rx + 45, cy + ry + 45, 8, S::kGrass);
  // Cabins with clearings outside the ring road.
  Rng& rb = L.rng("buildings");
  const int cabins = static_cast<int>(std::lround(24.0 * size * size / (750.0 * 750.0))) + 2;
  std::vector<Vec2d> cabin_at;
  for (int k = 0; k < cabins; ++k) {
    const double t = 2.0 * kPi * (k + rb.Uniform(0.1, 0.9)) / cabins;
    const double d = rb.Uniform(24.0, 40.0);
    const Vec2d p(cx + (rrx + d) * std::cos(t), cy + (rry + d) * std::sin(t));
    if (std::abs(p.x()) > h - 20 || std::abs(p.y()) > h - 20) continue;
    if (L.At(p.x(), p.y()) == S::kParking || L.At(p.x(), p.y()) == S::kRoad) continue;
    L.PaintDisk(p.x(), p.y(), 14.0, S::kGrass);
    cabin_at.push_back(p);
  }
  for (const Vec2d& p : cabin_at) {
    const double w = rb.Uniform(6.0, 9.0), d = rb.Uniform(7.0, 10.0);
    L.AddBuilding(p.x() - 0.5 * w, p.y() - 0.5 * d, p.x() + 0.5 * w, p.y() + 0.5 * d, rb.Uniform(4.0, 6.5),
                  Rgb{140, 100, 65}, Pick(rb, kRoofs));
    if (rb.Bernoulli(0.4)) {
      const double f = 11.0;
      const Vec2d c00(p.x() - f, p.y() - f), c10(p.x() + f, p.y() - f), c11(p.x() + f, p.y() + f),
          c01(p.x() - f, p.y() + f);
      L.AddFence(c00, Vec2d(p.x() - 2.0, p.y() - f));
      L.AddFence(Vec2d(p.x() + 2.0, p.y() - f), c10);
      L.AddFence(c10, c11);
      L.AddFence(c11, c01);
      L.AddFence(c01, c00);
    }
  }
  for (const Vec2d& p : lots) {
    LampsAlong(L, Vec2d(p.x() - 19, p.y() - 12.5), Vec2d(p.x() + 19, p.y() - 12.5), 12.0, S::kParking, 0.5 * kPi);
  }
  LampsAlong(L, Vec2d(cx + 4.2, -h), Vec2d(cx + 4.2, cy - rry - 5), 40.0, S::kForestFloor, kPi);
  ScatterTrees(L, -h, -h, h, h, 9.0, 0.75, S::kForestFloor, 0.7, 8.0, 20.0, 2.0);
  ScatterTrees(L, -h, -h, h, h, 25.0, 0.3, S::kGrass, 0.2, 6.0, 12.0, 2.0);
  L.PlaceQuotas({{"boat", 12},          {"kayak", 10},      {"jet_ski", 6},       {"tent", 12},
                 {"beach_umbrella", 10}, {"beach_chair", 10}, {"surfboard", 6},    {"picnic_table", 10},
                 {"barbecue_grill", 6}, {"car", 14},        {"truck", 5},         {"bench", 8},
                 {"trash_bin", 6},      {"swing_set", 2},   {"playground_slide", 2}, {"traffic_cone", 4},
                 {"bicycle", 3},        {"dumpster", 2},    {"satellite_dish", 4}, {"solar_panel", 6}},
                750.0 * 750.0);
}

void BuildNeighborhood(Layout& L) {
  const double h = L.Half();
  Rng& r = L.rng("layout");
  const double road = 4.5, walk = 2.5;
  const auto xs = Lines(r, -h, h, 85.0, 110.0, 30.0);
  const auto ys = Lines(r, -h, h, 60.0, 80.0, 25.0);
  L.PaintRect(-h, -h, h, h, S::kGrass);
  for (double x : xs) L.PaintRect(x - road - walk, -h, x + road + walk, h, S::kSidewalk);
  for (double y : ys) L.PaintRect(-h, y - road - walk, h, y + road + walk, S::kSidewalk);
  for (double x : xs) L.PaintRect(x - road, -h, x + road, h, S::kRoad);
  for (double y : ys) L.PaintRect(-h, y - road, h, y + road, S::kRoad);
  Rng& rb = L.rng("buildings");
  struct Lot { double x0, y0, x1, y1; bool front_low; };  // front is the low-y side
  std::vector<Lot> lots;
  std::vector<std::array<double, 4>> parks;
  for (const auto& [bx0, bx1] : Gaps(xs, -h, h, road + walk)) {
    for (const auto& [by0, by1] : Gaps(ys, -h, h, road + walk)) {
      if (bx1 - bx0 < 30.0 || by1 - by0 < 30.0 || r.Bernoulli(0.12)) {
        parks.push_back({bx0, by0, bx1, by1});
        continue;
      }
      const double mid = 0.5 * (by0 + by1);
      const int n = std::max(1, static_cast<int>((bx1 - bx0) / r.Uniform(18.0, 25.0)));
      const double w = (bx1 - bx0) / n;
      for (int i = 0; i < n; ++i) {
        lots.push_back({bx0 + i * w, by0, bx0 + (i + 1) * w, mid, true});
        lots.push_back({bx0 + i * w, mid, bx0 + (i + 1) * w, by1, false});
      }
    }
  }
  for (const auto& p : parks) {
    L.PaintRect(p[0] + 10, 0.5 * (p[1] + p[3]) - 1.2, p[2] - 10, 0.5 * (p[1] + p[3]) + 1.2, S::kDirtPath);
  }
  struct House { double x0, y0, x1, y1; };
  std::vector<House> houses;
  for (const Lot& lot : lots) {
    L.PaintRect(lot.x0, lot.y0, lot.x1, lot.y1, S::kGarden);
    const double lw = lot.x1 - lot.x0, ld = lot.y1 - lot.y0;
    const double hw = std::min(lw - 7.0, rb.Uniform(9.0, 13.0)), hd = std::min(ld - 12.0, rb.Uniform(8.0, 11.0));
    if (hw < 5.0 || hd < 5.0) continue;
    const double front = rb.Uniform(5.0, 7.0);
    const double hx0 = lot.x0 + 1.5 + rb.Uniform(0.0, lw - hw - 6.5);
    const double hy0 = lot.front_low ? lot.y0 + front : lot.y1 - front - hd;
    houses.push_back({hx0, hy0, hx0 + hw, hy0 + hd});
    // Driveway from the street edge along the free side of the house.
    const double dx0 = hx0 + hw + 0.5, dx1 = std::min(lot.x1 - 1.0, dx0 + 3.5);
    if (lot.front_low) {
      L.PaintRect(dx0, lot.y0, dx1, hy0 + hd, S::kParking);
    } else {
      L.PaintRect(dx0, hy0, dx1, lot.y1, S::kParking);
    }
    if (rb.Bernoulli(0.3)) {
      const double by = lot.front_low ? 0.5 * (hy0 + hd + lot.y1) : 0.5 * (lot.y0 + hy0);
      L.PaintEllipseOver(0.5 * (lot.x0 + hx0 + hw), by, rb.Uniform(1.5, 3.0), rb.Uniform(1.0, 2.0), S::kDarkPatch,
                         S::kGarden);
    }
  }
  for (const House& hs : houses) {
    L.AddBuilding(hs.x0, hs.y0, hs.x1, hs.y1, rb.Uniform(6.0, 9.0), Pick(rb, kFacades), Pick(rb, kRoofs));
  }
  for (std::size_t k = 0; k < lots.size(); ++k) {
    const Lot& lot = lots[k];
    const double back = lot.front_low ? lot.y1 - 0.3 : lot.y0 + 0.3;
    const double front = lot.front_low ? lot.y0 + 0.3 : lot.y1 - 0.3;
    L.AddFence(Vec2d(lot.x0 + 0.3, back), Vec2d(lot.x1 - 0.3, back));
    // Side fences stop short of the front yard so driveways and front lawns stay open.
    const double side_end = lot.front_low ? lot.y0 + 5.0 : lot.y1 - 5.0;
    if (L.At(lot.x1 - 0.3, 0.5 * (lot.y0 + lot.y1)) == S::kGarden) {
      L.AddFence(Vec2d(lot.x1 - 0.3, back), Vec2d(lot.x1 - 0.3, side_end));
    }
    (void)front;
  }
  for (const House& hs : houses) {
    ScatterTrees(L, hs.x0 - 8, hs.y0 - 8, hs.x1 + 8, hs.y1 + 8, 7.0, 0.3, S::kGarden, 0.2, 5.0, 10.0, 1.2);
  }
  for (const auto& p : parks) ScatterTrees(L, p[0], p[1], p[2], p[3], 12.0, 0.6, S::kGrass, 0.2, 6.0, 14.0, 1.5);
  for (double x : xs) LampsAlong(L, Vec2d(x - road - 0.5, -h), Vec2d(x - road - 0.5, h), 35.0, S::kSidewalk, 0.0);
  for (double y : ys) LampsAlong(L, Vec2d(-h, y + road + 0.5), Vec2d(h, y + road + 0.5), 35.0, S::kSidewalk, -0.5 * kPi);
  L.PlaceQuotas({{"pool", 14},       {"trampoline", 8},   {"swing_set", 6},     {"playground_slide", 5},
                 {"barbecue_grill", 8}, {"beach_chair", 6}, {"mailbox", 14},     {"car", 25},
                 {"truck", 4},       {"motorcycle", 4},   {"bicycle", 6},       {"trash_bin", 10},
                 {"fire_hydrant", 6}, {"solar_panel", 12}, {"satellite_dish", 6}, {"ac_unit", 6},
                 {"bench", 5},       {"traffic_cone", 3}, {"dumpster", 2},      {"scooter", 3},
                 {"picnic_table", 2}, {"statue", 1}},
                400.0 * 400.0);
}

void BuildVenice(Layout& L) {
  const double h = L.Half(), size = 2.0 * h;
  Rng& r = L.rng("layout");
  L.PaintRect(-h, -h, h, h, S::kSidewalk);
  const double shore = -h + 0.15 * size;
  L.PaintRect(-h, -h, h, shore, S::kWater);
  L.PaintRect(-h, shore, h, shore + 20.0, S::kBeach);
  const double north_lo = shore + 20.0;
  const double grand_x = r.Uniform(-0.15, 0.15) * size, grand_w = 36.0;
  struct Canal { bool vertical; double at, half_w; };
  std::vector<Canal> canals;
  for (double x : Lines(r, -h, h, 75.0, 105.0, 30.0)) {
    if (std::abs(x - grand_x) < grand_w) continue;
    canals.push_back({true, x, r.Uniform(5.0, 7.0)});
  }
  for (double y : Lines(r, north_lo, h, 75.0, 105.0, 30.0)) canals.push_back({false, y, r.Uniform(5.0, 7.0)});
  canals.push_back({true, grand_x, 0.5 * grand_w});
  for (const Canal& c : canals) {
    if (c.vertical) {
      L.PaintRect(c.at - c.half_w, north_lo - 20.0, c.at + c.half_w, h, S::kWater);
    } else {
      L.PaintRect(-h, c.at - c.half_w, h, c.at + c.half_w, S::kWater);
    }
  }
  // Blocks: cells of the canal grid, inset by the fondamenta (4 m).
  std::vector<double> vx, hy;
  std::vector<double> vhw, hhw;
  for (const Canal& c : canals) (c.vertical ? vx : hy).push_back(c.at);
  std::sort(vx.begin(), vx.end());
  std::sort(hy.begin(), hy.end());
  auto half_w_at = [&](bool vertical, double at) {
    for (const Canal& c : canals) {
      if (c.vertical == vertical && c.at == at) return c.half_w;
    }
    return 0.0;
  };
  std::vector<double> xb = {-h};
  for (double x : vx) {
    xb.push_back(x - half_w_at(true, x));
    xb.push_back(x + half_w_at(true, x));
  }
  xb.push_back(h);
  std::vector<double> yb = {north_lo};
  for (double y : hy) {
    yb.push_back(y - half_w_at(false, y));
    yb.push_back(y + half_w_at(false, y));
  }
  yb.push_back(h);
  Rng& rb = L.rng("buildings");
  struct Campo { double x0, y0, x1, y1; };
  std::vector<Campo> campi;
  for (std::size_t i = 0; i + 1 < xb.size(); i += 2) {
    for (std::size_t j = 0; j + 1 < yb.size(); j += 2) {
      const double x0 = xb[i] + 4.0, x1 = xb[i + 1] - 4.0, y0 = yb[j] + 4.0, y1 = yb[j + 1] - 4.0;
      if (x1 - x0 < 12.0 || y1 - y0 < 12.0) continue;
      if (rb.Bernoulli(0.18)) {
        L.PaintRect(x0, y0, x1, y1, S::kPlaza);
        campi.push_back({x0, y0, x1, y1});
        continue;
      }
      const int nx = std::max(1, static_cast<int>(std::lround((x1 - x0) / 28.0)));
      const int ny = std::max(1, static_cast<int>(std::lround((y1 - y0) / 28.0)));
      const double lw = (x1 - x0) / nx, lh = (y1 - y0) / ny;
      for (int a = 0; a < nx; ++a) {
        for (int b = 0; b < ny; ++b) {
          const double bx0 = x0 + a * lw + 1.5, bx1 = x0 + (a + 1) * lw - 1.5;
          const double by0 = y0 + b * lh + 1.5, by1 = y0 + (b + 1) * lh - 1.5;
          if (rb.Bernoulli(0.12)) {
            L.PaintRect(bx0, by0, bx1, by1, S::kPlaza);
            campi.push_back({bx0, by0, bx1, by1});
            continue;
          }
          const bool stairs = rb.Bernoulli(0.2);
          L.AddBuilding(bx0, by0 + (stairs ? 1.2 : 0.0), bx1, by1, rb.Uniform(9.0, 22.0), Pick(rb, kVeniceFacades),
                        Rgb{165, 80, 55});
          if (stairs) L.AddStairs(0.5 * (bx0 + bx1), by0 - 0.2, 0.5 * kPi, 2.5);
        }
      }
    }
  }
  // Bridges: one or two per canal stretch between crossings, spanning 2 m past each edge.
  Rng& rg = L.rng("bridges");
  for (const Canal& c : canals) {
    const std::vector<double>& cross = c.vertical ? yb : xb;
    for (std::size_t k = 0; k + 1 < cross.size(); k += 2) {
      const double lo = cross[k] + 8.0, hi = cross[k + 1] - 8.0;
      if (hi - lo < 10.0) continue;
      const int n = rg.Bernoulli(0.6) ? 1 : 0;
      for (int b = 0; b < n; ++b) {
        const double t = rg.Uniform(lo, hi);
        const double span = c.half_w + 2.5;
        const Vec2d a = c.vertical ? Vec2d(c.at - span, t) : Vec2d(t, c.at - span);
        const Vec2d e = c.vertical ? Vec2d(c.at + span, t) : Vec2d(t, c.at + span);
        const Vec2d side = c.vertical ? Vec2d(0, 2.5) : Vec2d(2.5, 0);
        if (L.IsBlocked(a.x(), a.y()) || L.IsBlocked(e.x(), e.y()) || L.IsBlocked(a.x() + side.x(), a.y() + side.y()) ||
            L.IsBlocked(e.x() - side.x(), e.y() - side.y()) || L.IsBlocked(a.x() - side.x(), a.y() - side.y()) ||
            L.IsBlocked(e.x() + side.x(), e.y() + side.y())) {
          continue;
        }
        L.AddBridge(a, e, rg.Uniform(3.0, 4.5));
      }
    }
  }
  // Railings (fences) along stretches of canal edges: the bridge look-alikes.
  Rng& rf = L.rng("fences");
  for (const Canal& c : canals) {
    for (int k = 0; k < 4; ++k) {
      const double len = rf.Uniform(10.0, 25.0);
      const double t = c.vertical ? rf.Uniform(north_lo, h - len) : rf.Uniform(-h, h - len);
      const double side = rf.Bernoulli(0.5) ? 1.0 : -1.0;
      const double off = c.at + side * (c.half_w + 0.4);
      const Vec2d a = c.vertical ? Vec2d(off, t) : Vec2d(t, off);
      const Vec2d e = c.vertical ? Vec2d(off, t + len) : Vec2d(t + len, off);
      bool ok = true;
      for (double s = 0; s <= 1.0 && ok; s += 0.05) {
        const Vec2d p = a + (e - a) * s;
        ok = !L.IsBlocked(p.x(), p.y()) && L.At(p.x(), p.y()) == S::kSidewalk;
      }
      if (ok) L.AddFence(a, e);
    }
  }
  for (const Campo& c : campi) ScatterTrees(L, c.x0, c.y0, c.x1, c.y1, 12.0, 0.3, S::kPlaza, 0.0, 5.0, 9.0, 1.2);
  for (const Canal& c : canals) {
    const double off = c.at + c.half_w + 1.2;
    if (c.vertical) {
      LampsAlong(L, Vec2d(off, north_lo), Vec2d(off, h), 40.0, S::kSidewalk, 0.0);
    } else {
      LampsAlong(L, Vec2d(-h, off), Vec2d(h, off), 40.0, S::kSidewalk, 0.5 * kPi);
    }
  }
  LampsAlong(L, Vec2d(-h, shore + 21.0), Vec2d(h, shore + 21.0), 35.0, S::kSidewalk, -0.5 * kPi);
  L.PlaceQuotas({{"boat", 25},        {"kayak", 6},         {"jet_ski", 5},       {"bench", 12},
                 {"trash_bin", 10},   {"statue", 5},        {"fountain", 4},      {"beach_umbrella", 14},
                 {"beach_chair", 12}, {"surfboard", 5},     {"planter", 14},      {"phone_booth", 4},
                 {"bicycle", 4},      {"mailbox", 6},       {"solar_panel", 4},   {"ac_unit", 10},
                 {"satellite_dish", 6}, {"picnic_table", 2}, {"tent", 3},         {"barbecue_grill", 2},
                 {"scooter", 3}},
                600.0 * 600.0);
}

}  // namespace airhunt::world::internal
