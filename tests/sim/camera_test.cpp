#include "airhunt/sim/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::sim {
namespace {

using world::LabelOf;
using world::Paint;
using world::SurfaceClass;

// Ground plus a 2 m cube (instance 1) centred 11 m ahead (+x) of the origin at z 0..2, and a
// second cube (instance 2) 11 m to the left (+y).
world::Scene TwoBoxes() {
  world::Scene s;
  s.size_x_m = s.size_y_m = 100.0;
  s.flight_volume = {Vec2d(-50, -50), Vec2d(50, 50), 0.5, 30.0};
  world::AddGroundRect(&s.mesh, -50, -50, 50, 50, 0.0, Paint{LabelOf(SurfaceClass::kGrass), 0, {80, 160, 60}});
  const auto a = s.NewInstance(LabelOf(SurfaceClass::kBuilding));
  world::AddBox(&s.mesh, Vec3d(11, 0, 0), 0.0, Vec3d(2, 2, 2), Paint{LabelOf(SurfaceClass::kBuilding), a, {200, 200, 200}});
  const auto b = s.NewInstance(LabelOf(SurfaceClass::kFence));
  world::AddBox(&s.mesh, Vec3d(0, 11, 0), 0.0, Vec3d(2, 2, 2), Paint{LabelOf(SurfaceClass::kFence), b, {150, 100, 50}});
  return s;
}

std::unique_ptr<world::RayCaster> Caster(const world::Scene& s) { return std::move(world::RayCaster::Create(s)).value(); }

TEST(CameraTest, IntrinsicsReproduceTheFieldOfView) {
  const auto k = CameraIntrinsics::FromFov(160, 106, 90.0 * kPi / 180.0, 60.0 * kPi / 180.0);
  EXPECT_NEAR(k.fx, 80.0, 1e-9);
  EXPECT_NEAR(k.fy, 53.0 / std::tan(kPi / 6.0), 1e-9);
  EXPECT_NEAR(k.HfovRad(), kPi / 2.0, 1e-12);
  EXPECT_NEAR(k.VfovRad(), kPi / 3.0, 1e-12);
  CameraOptions o;
  const auto d = CameraIntrinsics::FromFov(o.width_px, o.height_px, o.hfov_deg * kPi / 180.0, o.vfov_deg * kPi / 180.0);
  EXPECT_NEAR(d.fx / d.fy, 1.0, 0.01) << "default resolution has square pixels";
}

TEST(CameraTest, BoxAheadIsInTheCentrePixelAtItsDepth) {
  const world::Scene scene = TwoBoxes();
  const auto caster = Caster(scene);
  CameraOptions o;
  o.width_px = 81;  // odd sizes put a pixel centre on the optical axis
  o.height_px = 61;
  const auto rig = ThreeCameraRig(o);
  const PoseYaw pose{Vec3d(0, 0, 1), 0.0};
  const CameraImage front = RenderCamera(*caster, pose, rig[0], 2.5);
  EXPECT_EQ(front.name, "front");
  EXPECT_DOUBLE_EQ(front.t_s, 2.5);
  const std::size_t c = front.Index(40, 30);
  EXPECT_NEAR(front.depth_m[c], 10.0f, 1e-3f);
  EXPECT_EQ(front.class_id[c], LabelOf(SurfaceClass::kBuilding));
  EXPECT_EQ(front.instance_id[c], 1u);
  // The top row looks 30° up: over a 2 m box 10 m away that is sky (no depth, no label).
  const std::size_t top = front.Index(40, 0);
  EXPECT_EQ(front.depth_m[top], 0.0f);
  EXPECT_EQ(front.instance_id[top], 0u);
  // The bottom row looks 30° down from 1 m: ground at z-depth 1 / tan(30°).
  const std::size_t bottom = front.Index(40, 60);
  EXPECT_EQ(front.class_id[bottom], LabelOf(SurfaceClass::kGrass));
  const double angle = std::atan((60.5 - 30.5) / front.intrinsics.fy);
  EXPECT_NEAR(front.depth_m[bottom], 1.0 / std::tan(angle), 1e-3);
}

TEST(CameraTest, LeftAndRightCamerasLookSideways) {
  const world::Scene scene = TwoBoxes();
  const auto caster = Caster(scene);
  CameraOptions o;
  o.width_px = 81;
  o.height_px = 61;
  const auto images = RenderRig(*caster, PoseYaw{Vec3d(0, 0, 1), 0.0}, ThreeCameraRig(o), 0.0);
  EXPECT_EQ(images[1].name, "left");
  EXPECT_EQ(images[1].instance_id[images[1].Index(40, 30)], 2u);
  EXPECT_NEAR(images[1].depth_m[images[1].Index(40, 30)], 10.0f, 1e-3f);
  // Right camera looks at -y: nothing but ground below the horizon and sky above.
  EXPECT_EQ(images[2].instance_id[images[2].Index(40, 30)], 0u);
  // Turning the drone by +90° makes the front camera see the left box.
  const CameraImage turned = RenderCamera(*caster, PoseYaw{Vec3d(0, 0, 1), 0.5 * kPi}, ThreeCameraRig(o)[0], 0.0);
  EXPECT_EQ(turned.instance_id[turned.Index(40, 30)], 2u);
}

TEST(CameraTest, ProjectAndUnprojectAreInverse) {
  const world::Scene scene = TwoBoxes();
  const auto caster = Caster(scene);
  CameraOptions o;
  const CameraImage img = RenderCamera(*caster, PoseYaw{Vec3d(0, 0, 1), 0.3}, ThreeCameraRig(o)[0], 0.0);
  int checked = 0;
  for (int v = 0; v < img.height; v += 7) {
    for (int u = 0; u < img.width; u += 9) {
      const auto p = img.Unproject(u, v);
      if (!p) continue;
      const auto px = img.Project(*p);
      ASSERT_TRUE(px.has_value());
      EXPECT_NEAR(px->x(), u, 1e-3);
      EXPECT_NEAR(px->y(), v, 1e-3);
      // The unprojected point lies on the pixel's ray.
      const Vec3d ray = img.PixelRay_W(u, v);
      const Vec3d rel = *p - img.X_WC.translation();
      EXPECT_NEAR(rel.normalized().dot(ray), 1.0, 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
  EXPECT_FALSE(img.Project(img.X_WC.translation() - img.X_WC.linear().col(2)).has_value()) << "behind the camera";
}

TEST(CameraTest, ShadedImageHasSkyGroundAndShadows) {
  const world::Scene scene = TwoBoxes();
  const auto caster = Caster(scene);
  CameraOptions o;
  o.width_px = 81;
  o.height_px = 61;
  const CameraImage img = RenderCamera(*caster, PoseYaw{Vec3d(0, 0, 1), 0.0}, ThreeCameraRig(o)[0], 0.0);
  const auto* sky = &img.rgb[img.Index(40, 0) * 3];
  const auto* ground = &img.rgb[img.Index(40, 60) * 3];
  EXPECT_GT(sky[2], sky[0]) << "sky is blue-ish";
  EXPECT_GT(ground[1], ground[2]) << "grass is green-ish";
  CameraOptions flat = o;
  flat.shadows = false;
  const CameraImage no_shadow = RenderCamera(*caster, PoseYaw{Vec3d(0, 0, 1), 0.0}, ThreeCameraRig(flat)[0], 0.0);
  EXPECT_NE(img.rgb, no_shadow.rgb) << "the box casts a shadow somewhere in view";
}

// Regression (issue 23): sim.camera.rate_hz: 1e9 hung the episode.
TEST(CameraTest, RateIsBounded) {
  CameraOptions o;
  o.rate_hz = 1e9;
  EXPECT_NE(o.Validate().find("rate_hz = 1e+09: must be in (0, 60]"), std::string::npos) << o.Validate();
  o.rate_hz = 60.0;
  o.width_px = 4096;
  o.height_px = 4096;
  EXPECT_NE(o.Validate().find("pixels per second"), std::string::npos) << o.Validate();
}

TEST(CameraTest, OptionsValidateNamesTheField) {
  CameraOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.hfov_deg = 200;
  EXPECT_NE(o.Validate().find("hfov_deg = 200"), std::string::npos);
  o = CameraOptions{};
  o.width_px = 0;
  EXPECT_NE(o.Validate().find("width_px = 0"), std::string::npos);
}

}  // namespace
}  // namespace airhunt::sim
