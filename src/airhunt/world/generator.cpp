#include "airhunt/world/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "airhunt/world/generator_internal.hpp"

namespace airhunt::world {

const std::vector<std::string>& FamilyNames() {
  static const std::vector<std::string> kNames = {"downtown", "cabinlake", "neighborhood", "venice"};
  return kNames;
}

std::string GeneratorOptions::Validate() const {
  const auto& names = FamilyNames();
  if (std::find(names.begin(), names.end(), family) == names.end()) {
    return fmt::format("family '{}' is not one of: downtown, cabinlake, neighborhood, venice", family);
  }
  if (size_m != 0.0 && !(size_m >= 100.0 && size_m <= 1000.0)) {
    return FieldError("size_m", size_m, "must be 0 (family default) or in [100, 1000]");
  }
  if (!(raster_m >= 0.25 && raster_m <= 4.0)) return FieldError("raster_m", raster_m, "must be in [0.25, 4]");
  if (!(object_density >= 0.0 && object_density <= 10.0)) {
    return FieldError("object_density", object_density, "must be in [0, 10]");
  }
  if (!(tree_density >= 0.0 && tree_density <= 10.0)) {
    return FieldError("tree_density", tree_density, "must be in [0, 10]");
  }
  // The ceiling bounds every ray the simulator casts; 1e20 reached an Embree assertion. 1000 m
  // is far above any family's tallest building (~150 m).
  constexpr double kMaxAltitudeM = 1000.0;
  if (!(min_altitude_m >= 0.0 && min_altitude_m <= kMaxAltitudeM)) {
    return FieldError("min_altitude_m", min_altitude_m, fmt::format("must be in [0, {}]", kMaxAltitudeM));
  }
  if (!(max_altitude_m > min_altitude_m + 1.0 && max_altitude_m <= kMaxAltitudeM)) {
    return FieldError("max_altitude_m", max_altitude_m,
                      fmt::format("must exceed min_altitude_m + 1 = {} and be at most {}", min_altitude_m + 1.0, kMaxAltitudeM));
  }
  if (!(border_m >= 0.0 && border_m <= 50.0)) return FieldError("border_m", border_m, "must be in [0, 50]");
  return "";
}

void VisitFields(FieldVisitor& v, GeneratorOptions& o) {
  v.Field("family", &o.family, "downtown, cabinlake, neighborhood or venice");
  v.Field("seed", &o.seed, "generator seed");
  v.Field("size_m", &o.size_m, "side of the square scene [m]; 0 = family default");
  v.Field("raster_m", &o.raster_m, "ground raster cell [m]");
  v.Field("object_density", &o.object_density, "multiplier on object counts");
  v.Field("tree_density", &o.tree_density, "multiplier on tree counts");
  v.Field("distractors", &o.distractors, "place other-colour and look-alike distractors");
  v.Field("min_altitude_m", &o.min_altitude_m, "flight volume floor [m]");
  v.Field("max_altitude_m", &o.max_altitude_m, "flight volume ceiling [m]");
  v.Field("border_m", &o.border_m, "flight volume margin inside the scene edge [m]");
}

namespace internal {
namespace {

constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kBlocked = 1;

Rgb Darker(const Rgb& c, double f) {
  return {static_cast<std::uint8_t>(c[0] * f), static_cast<std::uint8_t>(c[1] * f),
          static_cast<std::uint8_t>(c[2] * f)};
}

Rgb ColourRgb(const std::string& name) {
  const auto idx = ColourFromName(name);
  return idx ? Colours()[static_cast<std::size_t>(*idx)].rgb : Rgb{128, 128, 128};
}

template <std::size_t N>
int CountNonEmpty(const std::array<std::string_view, N>& a) {
  int n = 0;
  for (auto s : a) n += s.empty() ? 0 : 1;
  return n;
}

}  // namespace

Layout::Layout(const GeneratorOptions& options, double size_m, Scene* scene)
    : options_(options), scene_(scene), half_(0.5 * size_m), res_(options.raster_m), streams_(options.seed) {
  n_ = static_cast<int>(std::ceil(size_m / res_));
  ground_.assign(static_cast<std::size_t>(n_) * n_, SurfaceClass::kGrass);
  blocked_.assign(ground_.size(), kFree);
  if (scene_->instance_labels.empty()) scene_->instance_labels.push_back(LabelOf(SurfaceClass::kUnknown));
}

Rng& Layout::rng(const char* stream) {
  auto it = rngs_.find(stream);
  if (it == rngs_.end()) it = rngs_.emplace(stream, streams_.Stream(stream)).first;
  return it->second;
}

int Layout::Cell(double x, double y) const {
  const int i = static_cast<int>(std::floor((x + half_) / res_));
  const int j = static_cast<int>(std::floor((y + half_) / res_));
  if (i < 0 || j < 0 || i >= n_ || j >= n_) return -1;
  return j * n_ + i;
}

SurfaceClass Layout::At(double x, double y) const {
  const int c = Cell(x, y);
  return c < 0 ? SurfaceClass::kUnknown : ground_[static_cast<std::size_t>(c)];
}

bool Layout::IsBlocked(double x, double y) const {
  const int c = Cell(x, y);
  return c < 0 || blocked_[static_cast<std::size_t>(c)] != kFree;
}

namespace {
// Cell index range [lo, hi) covering [a, b) on an axis.
void Span(double a, double b, double half, double res, int n, int* lo, int* hi) {
  *lo = std::clamp(static_cast<int>(std::floor((a + half) / res + 1e-9)), 0, n);
  *hi = std::clamp(static_cast<int>(std::ceil((b + half) / res - 1e-9)), 0, n);
}
}  // namespace

void Layout::PaintRect(double x0, double y0, double x1, double y1, SurfaceClass cls) {
  int i0, i1, j0, j1;
  Span(std::min(x0, x1), std::max(x0, x1), half_, res_, n_, &i0, &i1);
  Span(std::min(y0, y1), std::max(y0, y1), half_, res_, n_, &j0, &j1);
  for (int j = j0; j < j1; ++j) {
    std::fill(ground_.begin() + j * n_ + i0, ground_.begin() + j * n_ + i1, cls);
  }
}

void Layout::PaintEllipseOver(double cx, double cy, double rx, double ry, SurfaceClass cls, SurfaceClass only) {
  int i0, i1, j0, j1;
  Span(cx - rx, cx + rx, half_, res_, n_, &i0, &i1);
  Span(cy - ry, cy + ry, half_, res_, n_, &j0, &j1);
  for (int j = j0; j < j1; ++j) {
    const double y = -half_ + (j + 0.5) * res_;
    for (int i = i0; i < i1; ++i) {
      const double x = -half_ + (i + 0.5) * res_;
      const double u = (x - cx) / rx, w = (y - cy) / ry;
      if (u * u + w * w > 1.0) continue;
      auto& g = ground_[static_cast<std::size_t>(j) * n_ + i];
      if (only == SurfaceClass::kUnknown || g == only) g = cls;
    }
  }
}

void Layout::PaintEllipse(double cx, double cy, double rx, double ry, SurfaceClass cls) {
  PaintEllipseOver(cx, cy, rx, ry, cls, SurfaceClass::kUnknown);
}

void Layout::BlockRect(double x0, double y0, double x1, double y1) {
  int i0, i1, j0, j1;
  Span(std::min(x0, x1), std::max(x0, x1), half_, res_, n_, &i0, &i1);
  Span(std::min(y0, y1), std::max(y0, y1), half_, res_, n_, &j0, &j1);
  for (int j = j0; j < j1; ++j) {
    std::fill(blocked_.begin() + j * n_ + i0, blocked_.begin() + j * n_ + i1, kBlocked);
  }
}

void Layout::BlockDisk(double cx, double cy, double r) {
  int i0, i1, j0, j1;
  Span(cx - r, cx + r, half_, res_, n_, &i0, &i1);
  Span(cy - r, cy + r, half_, res_, n_, &j0, &j1);
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      // Block a cell when any part of it is within r (conservative for thin trunks).
      const double x = std::clamp(cx, -half_ + i * res_, -half_ + (i + 1) * res_);
      const double y = std::clamp(cy, -half_ + j * res_, -half_ + (j + 1) * res_);
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) blocked_[static_cast<std::size_t>(j) * n_ + i] = kBlocked;
    }
  }
}

bool Layout::RectIsAll(double x0, double y0, double x1, double y1, SurfaceClass cls) const {
  for (double y = y0 + 0.5 * res_; y < y1; y += res_) {
    for (double x = x0 + 0.5 * res_; x < x1; x += res_) {
      if (At(x, y) != cls) return false;
    }
  }
  return true;
}

bool Layout::FootprintFree(const Vec2d& c, double yaw, double len, double wid, double margin, int category) const {
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  const double hl = 0.5 * len + margin, hw = 0.5 * wid + margin;
  const double step = 0.5 * res_;
  const int nl = std::max(1, static_cast<int>(std::ceil(2.0 * hl / step)));
  const int nw = std::max(1, static_cast<int>(std::ceil(2.0 * hw / step)));
  for (int a = 0; a <= nl; ++a) {
    const double lx = -hl + 2.0 * hl * a / nl;
    for (int b = 0; b <= nw; ++b) {
      const double ly = -hw + 2.0 * hw * b / nw;
      const double x = c.x() + cs * lx - sn * ly, y = c.y() + sn * lx + cs * ly;
      const int cell = Cell(x, y);
      if (cell < 0 || blocked_[static_cast<std::size_t>(cell)] != kFree) return false;
      if (!IsAllowedSurface(category, ground_[static_cast<std::size_t>(cell)])) return false;
    }
  }
  return true;
}

void Layout::IndexCells() {
  cells_by_class_.assign(kSurfaceClassCount, {});
  for (int c = 0; c < n_ * n_; ++c) {
    cells_by_class_[static_cast<std::size_t>(ground_[static_cast<std::size_t>(c)])].push_back(c);
  }
}

// --- structures -------------------------------------------------------------------------------

BuildingRecord& Layout::AddBuilding(double x0, double y0, double x1, double y1, double height_m, const Rgb& wall,
                                    const Rgb& roof) {
  const std::uint32_t id = scene_->NewInstance(LabelOf(SurfaceClass::kBuilding));
  AddBoxWithTop(&scene_->mesh, Vec3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0), 0.0,
                Vec3d(x1 - x0, y1 - y0, height_m), Paint{LabelOf(SurfaceClass::kBuilding), id, wall},
                Paint{LabelOf(SurfaceClass::kRoof), id, roof});
  BlockRect(x0 - 0.5, y0 - 0.5, x1 + 0.5, y1 + 0.5);
  buildings_.push_back({x0, y0, x1, y1, height_m, id, {}});
  return buildings_.back();
}

void Layout::AddTree(double x, double y, double height_m, bool conifer) {
  const std::uint32_t id = scene_->NewInstance(LabelOf(SurfaceClass::kTree));
  const Label l = LabelOf(SurfaceClass::kTree);
  Rng& r = rng("tree_shape");
  const double trunk_r = 0.12 + 0.02 * height_m;
  const double crown_r = conifer ? 0.22 * height_m : 0.3 * height_m;
  const double trunk_h = conifer ? 0.25 * height_m : 0.45 * height_m;
  const Rgb bark{95, 70, 45};
  const auto g = static_cast<std::uint8_t>(90 + r.UniformInt(0, 50));
  const Rgb leaf{static_cast<std::uint8_t>(30 + r.UniformInt(0, 30)), g, static_cast<std::uint8_t>(35)};
  AddPrism(&scene_->mesh, Vec3d(x, y, 0.0), trunk_r, trunk_h + 0.3, 5, Paint{l, id, bark});
  if (conifer) {
    AddPyramid(&scene_->mesh, Vec3d(x, y, trunk_h), crown_r, height_m - trunk_h, 6, Paint{l, id, leaf});
  } else {
    // Two pyramids base to base: a rough rounded crown.
    const double mid = trunk_h + 0.45 * (height_m - trunk_h);
    AddPyramid(&scene_->mesh, Vec3d(x, y, mid), crown_r, height_m - mid, 6, Paint{l, id, leaf});
    AddPyramid(&scene_->mesh, Vec3d(x, y, mid), crown_r, -(mid - trunk_h), 6, Paint{l, id, Darker(leaf, 0.85)});
  }
  BlockDisk(x, y, std::max(crown_r, 1.0));
}

void Layout::AddLampPost(double x, double y, double yaw_rad) {
  const std::uint32_t id = scene_->NewInstance(LabelOf(SurfaceClass::kLampPost));
  const Paint p{LabelOf(SurfaceClass::kLampPost), id, Rgb{45, 45, 50}};
  AddPrism(&scene_->mesh, Vec3d(x, y, 0.0), 0.08, 6.0, 6, p);
  const Vec3d arm_base(x + 0.6 * std::cos(yaw_rad), y + 0.6 * std::sin(yaw_rad), 5.85);
  AddBox(&scene_->mesh, arm_base, yaw_rad, Vec3d(1.2, 0.08, 0.08), p, true);
  const Vec3d lamp(x + 1.2 * std::cos(yaw_rad), y + 1.2 * std::sin(yaw_rad), 5.7);
  AddBox(&scene_->mesh, lamp, yaw_rad, Vec3d(0.5, 0.25, 0.18), Paint{p.label, id, Rgb{230, 225, 190}}, true);
  BlockDisk(x, y, 0.8);
}

void Layout::AddFence(const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double len = d.norm();
  if (len < 0.2) return;
  const std::uint32_t id = scene_->NewInstance(LabelOf(SurfaceClass::kFence));
  const Paint p{LabelOf(SurfaceClass::kFence), id, Rgb{150, 115, 75}};
  const double yaw = std::atan2(d.y(), d.x());
  const Vec2d m = 0.5 * (a + b);
  AddBox(&scene_->mesh, Vec3d(m.x(), m.y(), 0.1), yaw, Vec3d(len, 0.05, 1.1), p, true);
  for (const Vec2d& e : {a, b}) AddPrism(&scene_->mesh, Vec3d(e.x(), e.y(), 0.0), 0.06, 1.3, 4, p);
  const int steps = static_cast<int>(std::ceil(len / (0.5 * res_)));
  for (int k = 0; k <= steps; ++k) {
    const Vec2d q = a + d * (static_cast<double>(k) / steps);
    BlockDisk(q.x(), q.y(), 0.6);
  }
}

void Layout::AddStairs(double x, double y, double yaw_rad, double width_m) {
  const std::uint32_t id = scene_->NewInstance(LabelOf(SurfaceClass::kStairs));
  const Paint p{LabelOf(SurfaceClass::kStairs), id, Rgb{180, 175, 168}};
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  for (int k = 0; k < 3; ++k) {
    const double along = 0.35 * k;  // each step 0.35 m deep, 0.18 m high, stacked
    const double depth = 1.05 - along;
    const double off = along + 0.5 * depth;
    AddBox(&scene_->mesh, Vec3d(x + c * off, y + s * off, 0.18 * k), yaw_rad, Vec3d(depth, width_m, 0.18), p);
  }
  BlockDisk(x + 0.5 * c, y + 0.5 * s, 0.5 * width_m + 0.8);
}

void Layout::AddBridge(const Vec2d& a, const Vec2d& b, double width_m) {
  const int cat = *CategoryFromName("bridge");
  const CategoryInfo& info = CategoryInfoOf(cat);
  Rng& r = rng("bridges");
  SceneObject o;
  o.category = cat;
  o.colour = std::string(info.colours[static_cast<std::size_t>(r.UniformInt(0, CountNonEmpty(info.colours) - 1))]);
  o.type = "footbridge";
  const Vec2d m = 0.5 * (a + b);
  o.p_W = Vec3d(m.x(), m.y(), 0.0);
  o.yaw_rad = std::atan2(b.y() - a.y(), b.x() - a.x());
  o.size_m = Vec3d((b - a).norm(), width_m, info.size_m[2]);
  o.surface = At(m.x(), m.y());
  o.instance_id = scene_->NewInstance(LabelOfCategory(cat));
  AddObjectMesh(o);
  const Aabb box = o.Bounds();
  BlockRect(box.min.x() - 0.5, box.min.y() - 0.5, box.max.x() + 0.5, box.max.y() + 0.5);
  scene_->objects.push_back(std::move(o));
}

// --- objects ----------------------------------------------------------------------------------

void Layout::AddObjectMesh(const SceneObject& o) {
  const CategoryInfo& info = CategoryInfoOf(o.category);
  Mesh* m = &scene_->mesh;
  const Label l = LabelOfCategory(o.category);
  const Rgb rgb = ColourRgb(o.colour);
  const Paint main{l, o.instance_id, rgb};
  const Paint dark{l, o.instance_id, Darker(rgb, 0.55)};
  const Paint metal{l, o.instance_id, Rgb{150, 150, 155}};
  const Paint glass{l, o.instance_id, Rgb{45, 55, 70}};
  const double L = o.size_m.x(), W = o.size_m.y(), H = o.size_m.z();
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  auto local = [&](double lx, double ly, double lz) {
    return Vec3d(o.p_W.x() + c * lx - s * ly, o.p_W.y() + s * lx + c * ly, o.p_W.z() + lz);
  };
  switch (info.shape) {
    case ObjectShape::kBox: AddBox(m, o.p_W, o.yaw_rad, o.size_m, main); break;
    case ObjectShape::kVehicle:
      AddBox(m, local(0, 0, 0.12 * H), o.yaw_rad, Vec3d(L, W, 0.48 * H), main);
      AddBox(m, local(-0.05 * L, 0, 0.6 * H), o.yaw_rad, Vec3d(0.55 * L, 0.9 * W, 0.4 * H), glass);
      AddBox(m, local(0.3 * L, 0, 0), o.yaw_rad, Vec3d(0.2 * L, W, 0.12 * H), dark);
      AddBox(m, local(-0.3 * L, 0, 0), o.yaw_rad, Vec3d(0.2 * L, W, 0.12 * H), dark);
      break;
    case ObjectShape::kBoat:
      AddBox(m, o.p_W, o.yaw_rad, Vec3d(L, W, 0.5 * H), main);
      if (o.type != "gondola") {
        AddBox(m, local(-0.1 * L, 0, 0.5 * H), o.yaw_rad, Vec3d(0.35 * L, 0.6 * W, 0.5 * H),
               Paint{l, o.instance_id, Rgb{235, 235, 235}});
      }
      break;
    case ObjectShape::kTent: AddTentPrism(m, o.p_W, o.yaw_rad, o.size_m, main); break;
    case ObjectShape::kUmbrella:
      AddPrism(m, o.p_W, 0.04, 0.85 * H, 4, metal);
      AddPyramid(m, local(0, 0, 0.72 * H), 0.5 * std::min(L, W) * std::sqrt(2.0), 0.28 * H, 4, main);
      break;
    case ObjectShape::kCone: AddPyramid(m, o.p_W, 0.5 * std::min(L, W), H, 4, main, false); break;
    case ObjectShape::kTable: {
      AddBox(m, local(0, 0, 0.85 * H), o.yaw_rad, Vec3d(L, W, 0.15 * H), main);
      for (int k = 0; k < 4; ++k) {
        const double lx = ((k & 1) ? 0.42 : -0.42) * L, ly = ((k & 2) ? 0.38 : -0.38) * W;
        AddBox(m, local(lx, ly, 0), o.yaw_rad, Vec3d(0.08, 0.08, 0.85 * H), dark);
      }
      break;
    }
    case ObjectShape::kFrame: {
      for (int k = 0; k < 4; ++k) {
        const double lx = ((k & 1) ? 0.45 : -0.45) * L, ly = ((k & 2) ? 0.4 : -0.4) * W;
        AddBox(m, local(lx, ly, 0), o.yaw_rad, Vec3d(0.1, 0.1, H), main);
      }
      AddBox(m, local(0, 0, 0.9 * H), o.yaw_rad, Vec3d(L, 0.12, 0.1 * H), main);
      AddBox(m, local(0, 0, 0.35 * H), o.yaw_rad, Vec3d(0.6 * L, 0.5 * W, 0.06), dark);
      break;
    }
    case ObjectShape::kPool: {
      const double rim = 0.3;
      const Paint white{l, o.instance_id, Rgb{225, 225, 220}};
      AddBox(m, local(0, 0.5 * W - 0.5 * rim, 0), o.yaw_rad, Vec3d(L, rim, H), white);
      AddBox(m, local(0, -0.5 * W + 0.5 * rim, 0), o.yaw_rad, Vec3d(L, rim, H), white);
      AddBox(m, local(0.5 * L - 0.5 * rim, 0, 0), o.yaw_rad, Vec3d(rim, W - 2 * rim, H), white);
      AddBox(m, local(-0.5 * L + 0.5 * rim, 0, 0), o.yaw_rad, Vec3d(rim, W - 2 * rim, H), white);
      AddBox(m, local(0, 0, 0), o.yaw_rad, Vec3d(L - 2 * rim, W - 2 * rim, 0.8 * H),
             Paint{l, o.instance_id, Rgb{60, 170, 220}});
      break;
    }
    case ObjectShape::kStatue:
      AddBox(m, o.p_W, o.yaw_rad, Vec3d(L, W, 0.35 * H), Paint{l, o.instance_id, Rgb{160, 158, 150}});
      AddPrism(m, local(0, 0, 0.35 * H), 0.25 * std::min(L, W), 0.65 * H, 6, main);
      break;
    case ObjectShape::kFountain:
      AddPrism(m, o.p_W, 0.5 * std::min(L, W), 0.4 * H, 8, main);
      AddPrism(m, local(0, 0, 0.4 * H), 0.1 * std::min(L, W), 0.6 * H, 6, main);
      AddPrism(m, local(0, 0, 0.4 * H), 0.42 * std::min(L, W), 0.02, 8, Paint{l, o.instance_id, Rgb{70, 150, 210}});
      break;
    case ObjectShape::kBridge: {
      const double deck_z = H - 1.0;  // deck top at H - 0.7, railings 0.7 m above it... rough
      AddBox(m, local(0, 0, deck_z), o.yaw_rad, Vec3d(L, W, 0.3), main, true);
      AddBox(m, local(0, 0.5 * W - 0.05, deck_z + 0.3), o.yaw_rad, Vec3d(L, 0.08, 0.7), dark);
      AddBox(m, local(0, -0.5 * W + 0.05, deck_z + 0.3), o.yaw_rad, Vec3d(L, 0.08, 0.7), dark);
      AddBox(m, local(0.5 * L - 0.6, 0, 0), o.yaw_rad, Vec3d(1.2, W, deck_z), main);
      AddBox(m, local(-0.5 * L + 0.6, 0, 0), o.yaw_rad, Vec3d(1.2, W, deck_z), main);
      break;
    }
    case ObjectShape::kDish:
      AddPrism(m, o.p_W, 0.05, 0.5 * H, 4, metal);
      AddBox(m, local(0, 0, 0.5 * H), o.yaw_rad, Vec3d(L, W, 0.5 * H > 0.3 ? 0.3 : 0.5 * H), main, true);
      break;
  }
}

double Layout::RoadYaw(double x, double y) const {
  int run_x = 0, run_y = 0;
  for (double d = -8.0; d <= 8.0; d += res_) {
    run_x += At(x + d, y) == SurfaceClass::kRoad ? 1 : 0;
    run_y += At(x, y + d) == SurfaceClass::kRoad ? 1 : 0;
  }
  return run_x >= run_y ? 0.0 : 0.5 * kPi;
}

void Layout::FinishObject(SceneObject o, Rng& rng, const SceneObject* distract, DistractorKind kind) {
  const CategoryInfo& info = CategoryInfoOf(o.category);
  const int n_colours = CountNonEmpty(info.colours);
  const int n_types = CountNonEmpty(info.types);
  o.colour = std::string(info.colours[static_cast<std::size_t>(rng.UniformInt(0, n_colours - 1))]);
  if (n_types > 0) o.type = std::string(info.types[static_cast<std::size_t>(rng.UniformInt(0, n_types - 1))]);
  if (distract != nullptr && distract->category == o.category) {
    if (kind == DistractorKind::kOtherColour && n_colours > 1) {
      o.type = distract->type;
      while (o.colour == distract->colour) {
        o.colour = std::string(info.colours[static_cast<std::size_t>(rng.UniformInt(0, n_colours - 1))]);
      }
    } else if (kind == DistractorKind::kOtherType && n_types > 1) {
      o.colour = distract->colour;
      while (o.type == distract->type) {
        o.type = std::string(info.types[static_cast<std::size_t>(rng.UniformInt(0, n_types - 1))]);
      }
    }
  }
  if (distract != nullptr) {
    o.distractor_of = distract->instance_id;
    o.distractor_kind = kind;
  }
  o.instance_id = scene_->NewInstance(LabelOfCategory(o.category));
  AddObjectMesh(o);
  scene_->objects.push_back(std::move(o));
}

std::optional<std::size_t> Layout::PlaceOnRoof(int category, Rng& rng, const SceneObject* distract,
                                               DistractorKind kind) {
  if (buildings_.empty()) return std::nullopt;
  const CategoryInfo& info = CategoryInfoOf(category);
  const Vec3d size(info.size_m[0] * rng.Uniform(0.9, 1.1), info.size_m[1] * rng.Uniform(0.9, 1.1),
                   info.size_m[2] * rng.Uniform(0.9, 1.1));
  for (int attempt = 0; attempt < 40; ++attempt) {
    BuildingRecord* b = nullptr;
    if (distract != nullptr && attempt < 20) {
      for (auto& rec : buildings_) {
        if (distract->p_W.x() >= rec.x0 && distract->p_W.x() <= rec.x1 && distract->p_W.y() >= rec.y0 &&
            distract->p_W.y() <= rec.y1) {
          b = &rec;
        }
      }
    }
    if (b == nullptr) b = &buildings_[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(buildings_.size()) - 1))];
    const double margin = 0.6;
    const double hx = 0.5 * size.x() + margin, hy = 0.5 * size.y() + margin;
    if (b->x1 - b->x0 < 2 * hx || b->y1 - b->y0 < 2 * hy) continue;
    const double x = rng.Uniform(b->x0 + hx, b->x1 - hx), y = rng.Uniform(b->y0 + hy, b->y1 - hy);
    const Aabb box(Vec3d(x - hx, y - hy, b->height_m), Vec3d(x + hx, y + hy, b->height_m + size.z()));
    bool clash = false;
    for (const Aabb& other : b->roof_items) clash = clash || other.Intersects(box);
    if (clash) continue;
    b->roof_items.push_back(box);
    SceneObject o;
    o.category = category;
    o.p_W = Vec3d(x, y, b->height_m);
    o.yaw_rad = 0.0;
    o.size_m = size;
    o.surface = SurfaceClass::kRoof;
    FinishObject(std::move(o), rng, distract, kind);
    return scene_->objects.size() - 1;
  }
  return std::nullopt;
}

std::optional<std::size_t> Layout::PlaceObject(int category, Rng& rng, const Vec2d* near, double near_radius_m,
                                               const SceneObject* distract, DistractorKind kind) {
  const CategoryInfo& info = CategoryInfoOf(category);
  if (IsAllowedSurface(category, SurfaceClass::kRoof)) return PlaceOnRoof(category, rng, distract, kind);
  if (cells_by_class_.empty()) IndexCells();
  std::int64_t total = 0;
  for (SurfaceClass s : info.allowed) {
    if (s != SurfaceClass::kUnknown) total += static_cast<std::int64_t>(cells_by_class_[static_cast<std::size_t>(s)].size());
  }
  if (total == 0) return std::nullopt;
  const Vec3d size(info.size_m[0] * rng.Uniform(0.85, 1.15), info.size_m[1] * rng.Uniform(0.85, 1.15),
                   info.size_m[2] * rng.Uniform(0.9, 1.1));
  const bool vehicle = info.shape == ObjectShape::kVehicle || category == *CategoryFromName("bus");
  for (int attempt = 0; attempt < 80; ++attempt) {
    Vec2d c = Vec2d::Zero();
    if (near != nullptr) {
      const double r = near_radius_m * std::sqrt(rng.Uniform01()), a = rng.Uniform(0.0, 2.0 * kPi);
      c = *near + Vec2d(r * std::cos(a), r * std::sin(a));
    } else {
      std::int64_t k = rng.UniformInt(0, total - 1);
      for (SurfaceClass s : info.allowed) {
        if (s == SurfaceClass::kUnknown) continue;
        const auto& cells = cells_by_class_[static_cast<std::size_t>(s)];
        if (k < static_cast<std::int64_t>(cells.size())) {
          const int cell = cells[static_cast<std::size_t>(k)];
          c = Vec2d(-half_ + (cell % n_ + rng.Uniform01()) * res_, -half_ + (cell / n_ + rng.Uniform01()) * res_);
          break;
        }
        k -= static_cast<std::int64_t>(cells.size());
      }
    }
    const SurfaceClass under = At(c.x(), c.y());
    if (!IsAllowedSurface(category, under)) continue;
    double yaw = rng.Uniform(-kPi, kPi);
    if (vehicle && under == SurfaceClass::kRoad) {
      yaw = RoadYaw(c.x(), c.y()) + (rng.Bernoulli(0.5) ? 0.0 : kPi);
    } else if (vehicle || under == SurfaceClass::kSidewalk) {
      yaw = 0.5 * kPi * static_cast<double>(rng.UniformInt(0, 3));
    }
    if (!FootprintFree(c, yaw, size.x(), size.y(), 0.3, category)) continue;
    SceneObject o;
    o.category = category;
    o.p_W = Vec3d(c.x(), c.y(), 0.0);
    o.yaw_rad = WrapAngle(yaw);
    o.size_m = size;
    o.surface = under;
    const Aabb box = o.Bounds();
    BlockRect(box.min.x() - 0.3, box.min.y() - 0.3, box.max.x() + 0.3, box.max.y() + 0.3);
    FinishObject(std::move(o), rng, distract, kind);
    return scene_->objects.size() - 1;
  }
  return std::nullopt;
}

void Layout::PlaceQuotas(const std::vector<Quota>& quotas, double default_area_m2) {
  IndexCells();
  const double scale = scene_->AreaM2() / default_area_m2 * options_.object_density;
  Rng& r = rng("objects");
  Rng& rd = rng("distractors");
  for (const Quota& q : quotas) {
    const auto cat = CategoryFromName(q.category);
    AIRHUNT_CHECK(cat.has_value());
    const int count = std::max(q.count > 0 && options_.object_density > 0 ? 1 : 0,
                               static_cast<int>(std::lround(q.count * scale)));
    for (int k = 0; k < count; ++k) {
      const auto idx = PlaceObject(*cat, r);
      if (!idx || !options_.distractors) continue;
      // About one object in three gets a distractor nearby: same category in another colour or
      // type, or a look-alike category (the paper's detector confusions).
      if (!rd.Bernoulli(0.35)) continue;
      const SceneObject primary = scene_->objects[*idx];
      const Vec2d at(primary.p_W.x(), primary.p_W.y());
      const CategoryInfo& info = CategoryInfoOf(*cat);
      const double u = rd.Uniform01();
      if (u < 0.45 && CountNonEmpty(info.colours) > 1) {
        PlaceObject(*cat, rd, &at, 30.0, &primary, DistractorKind::kOtherColour);
      } else if (u < 0.65 && CountNonEmpty(info.types) > 1) {
        PlaceObject(*cat, rd, &at, 30.0, &primary, DistractorKind::kOtherType);
      } else {
        const int n = CountNonEmpty(info.confusable_with);
        if (n == 0) continue;
        const auto other = CategoryFromName(info.confusable_with[static_cast<std::size_t>(rd.UniformInt(0, n - 1))]);
        if (other) PlaceObject(*other, rd, &at, 40.0, &primary, DistractorKind::kLookAlike);
      }
    }
  }
}

void Layout::EmitTerrain() {
  // Greedy rectangle merge: grow a run along x, then extend it along y while the whole run
  // matches. Keeps ~10^3-10^4 triangles for a 750 m scene instead of 10^6.
  std::vector<std::uint8_t> done(ground_.size(), 0);
  Mesh* m = &scene_->mesh;
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) {
      const std::size_t idx = static_cast<std::size_t>(j) * n_ + i;
      if (done[idx]) continue;
      const SurfaceClass cls = ground_[idx];
      int w = 1;
      while (i + w < n_ && !done[idx + w] && ground_[idx + w] == cls) ++w;
      int h = 1;
      for (; j + h < n_; ++h) {
        const std::size_t row = static_cast<std::size_t>(j + h) * n_ + i;
        bool same = true;
        for (int k = 0; k < w && same; ++k) same = !done[row + k] && ground_[row + k] == cls;
        if (!same) break;
      }
      for (int b = 0; b < h; ++b) {
        std::fill(done.begin() + static_cast<std::ptrdiff_t>((j + b) * n_ + i),
                  done.begin() + static_cast<std::ptrdiff_t>((j + b) * n_ + i + w), 1);
      }
      const double x0 = -half_ + i * res_, y0 = -half_ + j * res_;
      const double x1 = std::min(half_, x0 + w * res_), y1 = std::min(half_, y0 + h * res_);
      AddGroundRect(m, x0, y0, x1, y1, 0.0, Paint{LabelOf(cls), kNoInstance, InfoOf(cls).rgb});
    }
  }
}

}  // namespace internal

Result<Scene> GenerateScene(const GeneratorOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("generator options: " + why);
  double size = options.size_m;
  if (size == 0.0) {
    if (options.family == "downtown") size = 500.0;
    if (options.family == "cabinlake") size = 750.0;
    if (options.family == "neighborhood") size = 400.0;
    if (options.family == "venice") size = 600.0;
  }
  Scene scene;
  scene.family = options.family;
  scene.seed = options.seed;
  scene.size_x_m = size;
  scene.size_y_m = size;
  const double half = 0.5 * size;
  scene.flight_volume.min_xy = Vec2d(-half + options.border_m, -half + options.border_m);
  scene.flight_volume.max_xy = Vec2d(half - options.border_m, half - options.border_m);
  scene.flight_volume.min_altitude_m = options.min_altitude_m;
  scene.flight_volume.max_altitude_m = options.max_altitude_m;
  internal::Layout layout(options, size, &scene);
  if (options.family == "downtown") internal::BuildDowntown(layout);
  if (options.family == "cabinlake") internal::BuildCabinlake(layout);
  if (options.family == "neighborhood") internal::BuildNeighborhood(layout);
  if (options.family == "venice") internal::BuildVenice(layout);
  layout.EmitTerrain();
  AIRHUNT_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

}  // namespace airhunt::world
