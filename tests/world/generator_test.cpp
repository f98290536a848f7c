#include "airhunt/world/generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "airhunt/world/ray_caster.hpp"

namespace airhunt::world {
namespace {

GeneratorOptions Small(const std::string& family, std::uint64_t seed, double size_m = 200.0) {
  GeneratorOptions o;
  o.family = family;
  o.seed = seed;
  o.size_m = size_m;
  return o;
}

Scene MustGenerate(const GeneratorOptions& o) {
  auto s = GenerateScene(o);
  if (!s.ok()) ADD_FAILURE() << s.status().ToString();
  return std::move(s).value();
}

std::vector<Aabb> InstanceBounds(const Scene& s) {
  std::vector<Aabb> b(s.instance_labels.size());
  for (std::size_t t = 0; t < s.mesh.triangles.size(); ++t) {
    for (auto v : s.mesh.triangles[t]) b[s.mesh.instances[t]].Extend(s.mesh.vertices[v].cast<double>());
  }
  return b;
}

// Points on the object's footprint (shrunk a little so legs and rims stay out of the way).
std::vector<Vec2d> FootprintSamples(const SceneObject& o, double frac) {
  std::vector<Vec2d> out;
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  for (double a : {-frac, 0.0, frac}) {
    for (double b : {-frac, 0.0, frac}) {
      const double lx = a * o.size_m.x(), ly = b * o.size_m.y();
      out.emplace_back(o.p_W.x() + c * lx - s * ly, o.p_W.y() + s * lx + c * ly);
    }
  }
  return out;
}

class GeneratorFamilyTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GeneratorFamilyTest, SameSeedGivesTheSameSceneAndAnotherSeedDoesNot) {
  const Scene a = MustGenerate(Small(GetParam(), 11));
  const Scene b = MustGenerate(Small(GetParam(), 11));
  const Scene c = MustGenerate(Small(GetParam(), 12));
  EXPECT_EQ(a.Hash(), b.Hash());
  EXPECT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  EXPECT_EQ(a.objects.size(), b.objects.size());
  EXPECT_NE(a.Hash(), c.Hash());
}

TEST_P(GeneratorFamilyTest, EveryObjectStandsOnAnAllowedSurfaceOverManySeeds) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scene scene = MustGenerate(Small(GetParam(), seed));
    auto caster = RayCaster::Create(scene);
    ASSERT_TRUE(caster.ok()) << caster.status().ToString();
    ASSERT_FALSE(scene.objects.empty()) << GetParam() << " seed " << seed;
    for (const SceneObject& o : scene.objects) {
      ASSERT_TRUE(IsAllowedSurface(o.category, o.surface)) << o.Describe() << " seed " << seed;
      // The bridge's deck spans water between two banks; only its centre must be over water.
      const bool bridge = CategoryInfoOf(o.category).name == "bridge";
      const auto samples = FootprintSamples(o, bridge ? 0.0 : 0.25);
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const Vec2d& xy = samples[k];
        // Look straight down from just above the object's base, through the object's own
        // triangles: the first other surface is what the object stands on.
        Ray down;
        down.origin_W = Vec3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), static_cast<float>(o.p_W.z() + 0.05));
        down.direction_W = -Vec3f::UnitZ();
        down.t_max_m = 0.5f;
        RayHit h = (*caster)->Cast(down);
        for (int skip = 0; skip < 8 && h.hit && h.instance == o.instance_id; ++skip) {
          down.t_min_m = h.distance_m + 1e-6f;
          h = (*caster)->Cast(down);
        }
        ASSERT_TRUE(h.hit) << o.Describe() << " at " << xy.transpose() << " seed " << seed;
        ASSERT_FALSE(IsObjectLabel(h.label)) << o.Describe() << " stands on another object, seed " << seed;
        const auto under = static_cast<SurfaceClass>(h.label);
        EXPECT_TRUE(IsAllowedSurface(o.category, under))
            << o.Describe() << " partly stands on " << LabelName(h.label) << " at " << xy.transpose() << " seed " << seed;
        if (samples.size() / 2 == k) {
          EXPECT_EQ(under, o.surface) << o.Describe() << " centre is on " << LabelName(h.label) << " seed " << seed;
        }
      }
    }
  }
}

TEST_P(GeneratorFamilyTest, ObjectsDoNotIntersectBuildingsPolesTreesOrFences) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scene scene = MustGenerate(Small(GetParam(), seed));
    const std::vector<Aabb> bounds = InstanceBounds(scene);
    std::vector<std::uint32_t> structures;
    for (std::uint32_t id = 1; id < scene.instance_labels.size(); ++id) {
      const Label l = scene.instance_labels[id];
      if (l == LabelOf(SurfaceClass::kBuilding) || l == LabelOf(SurfaceClass::kLampPost) ||
          l == LabelOf(SurfaceClass::kFence) || l == LabelOf(SurfaceClass::kStairs)) {
        structures.push_back(id);
      }
    }
    for (const SceneObject& o : scene.objects) {
      for (std::uint32_t id : structures) {
        const Aabb& b = bounds[id];
        if (!(o.p_W.z() + 0.01 < b.max.z() && o.p_W.z() + o.size_m.z() > b.min.z() + 0.01)) continue;
        for (const Vec2d& xy : FootprintSamples(o, 0.5)) {
          const bool inside = xy.x() > b.min.x() + 0.01 && xy.x() < b.max.x() - 0.01 && xy.y() > b.min.y() + 0.01 &&
                              xy.y() < b.max.y() - 0.01;
          EXPECT_FALSE(inside) << o.Describe() << " overlaps " << LabelName(scene.instance_labels[id]) << " " << id
                               << " seed " << seed;
        }
      }
    }
  }
}

TEST_P(GeneratorFamilyTest, FlightVolumeIsInsideTheSceneAndAboveEveryBuilding) {
  const Scene scene = MustGenerate(Small(GetParam(), 5));
  const auto& fv = scene.flight_volume;
  EXPECT_GE(fv.min_xy.x(), -0.5 * scene.size_x_m);
  EXPECT_LE(fv.max_xy.x(), 0.5 * scene.size_x_m);
  EXPECT_GE(fv.min_xy.y(), -0.5 * scene.size_y_m);
  EXPECT_LE(fv.max_xy.y(), 0.5 * scene.size_y_m);
  EXPECT_GE(fv.min_altitude_m, 0.0);
  EXPECT_GT(fv.max_altitude_m, fv.min_altitude_m + 10.0);
  double top = 0.0;
  for (const Vec3f& v : scene.mesh.vertices) top = std::max(top, static_cast<double>(v.z()));
  EXPECT_LT(top, fv.max_altitude_m) << "the drone must be able to overfly everything";
  EXPECT_DOUBLE_EQ(scene.AreaM2(), 200.0 * 200.0);
}

TEST_P(GeneratorFamilyTest, HasThinObstaclesAndDistractors) {
  const Scene scene = MustGenerate(Small(GetParam(), 2, 300.0));
  const int thin = scene.CountInstances(LabelOf(SurfaceClass::kLampPost)) + scene.CountInstances(LabelOf(SurfaceClass::kFence));
  EXPECT_GT(thin, 0);
  EXPECT_GT(scene.CountInstances(LabelOf(SurfaceClass::kTree)), 0);
  int distractors = 0;
  for (const SceneObject& o : scene.objects) {
    if (o.distractor_kind == DistractorKind::kNone) continue;
    ++distractors;
    const SceneObject* primary = scene.FindObject(o.distractor_of);
    ASSERT_NE(primary, nullptr);
    if (o.distractor_kind == DistractorKind::kOtherColour) {
      EXPECT_EQ(o.category, primary->category);
      EXPECT_NE(o.colour, primary->colour);
    } else if (o.distractor_kind == DistractorKind::kOtherType) {
      EXPECT_EQ(o.category, primary->category);
      EXPECT_NE(o.type, primary->type);
    } else {
      EXPECT_NE(o.category, primary->category);
    }
  }
  EXPECT_GT(distractors, 0);
}

INSTANTIATE_TEST_SUITE_P(Families, GeneratorFamilyTest,
                         ::testing::Values("downtown", "cabinlake", "neighborhood", "venice"));

TEST(GeneratorTest, DefaultSizesSpanThePapersAreas) {
  std::set<std::string> categories;
  double lo = 1e18, hi = 0.0;
  for (const std::string& family : FamilyNames()) {
    GeneratorOptions o;
    o.family = family;
    o.seed = 1;
    const Scene s = MustGenerate(o);
    lo = std::min(lo, s.AreaM2());
    hi = std::max(hi, s.AreaM2());
    for (const SceneObject& obj : s.objects) categories.insert(std::string(CategoryInfoOf(obj.category).name));
  }
  EXPECT_DOUBLE_EQ(lo, 160000.0);
  EXPECT_DOUBLE_EQ(hi, 562500.0);
  EXPECT_GE(categories.size(), 25u) << "the paper's benchmark has 25 target categories";
}

TEST(GeneratorTest, InvalidOptionsAreRejectedWithTheField) {
  GeneratorOptions o;
  o.family = "atlantis";
  auto r = GenerateScene(o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("atlantis"), std::string::npos);
  o = GeneratorOptions{};
  o.size_m = 20.0;
  EXPECT_NE(o.Validate().find("size_m = 20"), std::string::npos);
  o = GeneratorOptions{};
  o.max_altitude_m = 1.5;
  EXPECT_NE(o.Validate().find("max_altitude_m"), std::string::npos);
}

// Regression (issue 23): world.max_altitude_m: 1e20 passed Validate() and every ray the simulator
// cast from that high ended in an Embree assertion (exit 134).
TEST(GeneratorTest, AltitudesAreBounded) {
  for (double bad : {1e20, 1001.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    GeneratorOptions dut;
    dut.max_altitude_m = bad;
    EXPECT_NE(dut.Validate().find("max_altitude_m = "), std::string::npos) << bad;
    EXPECT_NE(dut.Validate().find("at most 1000"), std::string::npos) << bad;
  }
  GeneratorOptions dut;
  dut.min_altitude_m = 1e20;
  EXPECT_NE(dut.Validate().find("min_altitude_m = 1e+20: must be in [0, 1000]"), std::string::npos) << dut.Validate();
  dut = GeneratorOptions{};
  dut.max_altitude_m = 1000.0;
  EXPECT_EQ(dut.Validate(), "");
}

TEST(GeneratorTest, OptionsLoadFromYaml) {
  GeneratorOptions o;
  ASSERT_TRUE(LoadOptionsFromYaml("family: venice\nseed: 9\nsize_m: 450\n", "test.yaml", &o).ok());
  EXPECT_EQ(o.family, "venice");
  EXPECT_EQ(o.seed, 9u);
  EXPECT_DOUBLE_EQ(o.size_m, 450.0);
  EXPECT_FALSE(LoadOptionsFromYaml("famly: venice\n", "test.yaml", &o).ok());
}

TEST(GeneratorTest, ZeroObjectDensityPlacesNoQuotaObjects) {
  GeneratorOptions o = Small("downtown", 1);
  o.object_density = 0.0;
  const Scene s = MustGenerate(o);
  EXPECT_TRUE(s.objects.empty());
}

}  // namespace
}  // namespace airhunt::world
