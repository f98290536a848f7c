// RenderTopDownFigure / WriteTopDownFigure (figure.hpp): pixels where the trajectory, start,
// target and value map are.
#include "airhunt/replay/figure.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "airhunt/reasoning/image_codec.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::replay {
namespace {

world::Rgb PixelAt(const world::RgbImage& img, const Vec2d& px) {
  const int x = static_cast<int>(std::floor(px.x())), y = static_cast<int>(std::floor(px.y()));
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) {
    ADD_FAILURE() << "pixel (" << x << ", " << y << ") outside the " << img.width << "x" << img.height << " image";
    return {0, 0, 0};
  }
  const auto* p = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 3];
  return {p[0], p[1], p[2]};
}

ReplayLog StraightFlight() {
  ReplayLog log;
  log.header.start_pose.p_W = Vec3d(0, 0, 5);
  log.header.target_box = Aabb(Vec3d(59, -1, 0), Vec3d(61, 1, 1));
  for (int i = 0; i <= 40; ++i) {
    log.poses.push_back(PoseSample{0.1 * i, PoseYaw{Vec3d(i, 0.0, 5.0), 0.0}, Vec3d::Zero()});
  }
  // Observed voxels (0.4 m) in a patch north of the path, inside the figure, value 1 (yellow end of the ramp).
  ValueSnapshot s{1.0, 0.4, true, {}};
  for (int x = 50; x < 75; ++x) {
    for (int y = 25; y < 35; ++y) s.voxels.push_back({x, y, 3, 255, 200});
  }
  log.values.push_back(s);
  log.header.value_resolution_m = 0.4;
  return log;
}

TEST(FigureOptions, ValidateQuotesBadValues) {
  FigureOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.value_alpha = 2.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("value_alpha = 2"));
  auto r = RenderTopDownFigure(ReplayLog{}, o, nullptr);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

TEST(ValueColour, RampEndsDiffer) {
  EXPECT_EQ(ValueColour(0.0), (world::Rgb{68, 1, 84}));
  EXPECT_EQ(ValueColour(1.0), (world::Rgb{253, 231, 37}));
  EXPECT_EQ(ValueColour(5.0), ValueColour(1.0));
}

TEST(RenderTopDownFigure, DrawsTrajectoryStartTargetAndValues) {
  const ReplayLog log = StraightFlight();
  FigureOptions o;
  o.metres_per_pixel = 0.5;
  o.value_alpha = 1.0;
  auto frame = FigureFrameFor(log, o, nullptr);
  ASSERT_TRUE(frame.ok());
  // Bounds: x in [0, 61] and y in [-1, 1] (the target box), plus 20 m margins: 101 m x 42 m at 0.5 m/px.
  EXPECT_EQ(frame->width, 202);
  EXPECT_EQ(frame->height, 84);
  auto img = RenderTopDownFigure(log, o, nullptr);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  ASSERT_EQ(img->width, frame->width);

  // Middle of the path (x = 20 m) is trajectory colour; 10 m to the side it is background.
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(20.2, 0.1, 0))), kTrajectoryColour);
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(20.2, -10.0, 0))), (world::Rgb{40, 40, 40}));
  // Beyond the last pose (x = 40) the line stops.
  EXPECT_NE(PixelAt(*img, frame->PixelOf(Vec3d(50.0, 0.1, 0))), kTrajectoryColour);
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(0.1, 0.1, 0))), kStartColour);
  // The target is a ring: its edge is red, its centre is not painted.
  const Vec2d target_px = frame->PixelOf(Vec3d(60, 0, 0));
  int red = 0;
  for (int dx = -12; dx <= 12; ++dx) red += PixelAt(*img, target_px + Vec2d(dx, 0)) == kTargetColour ? 1 : 0;
  EXPECT_GE(red, 2);
  EXPECT_NE(PixelAt(*img, target_px), kTargetColour);
  // Value patch: voxels x 50..74, y 25..34 at 0.4 m = [20, 30) x [10, 14) m.
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(25.0, 12.0, 0))), ValueColour(1.0));
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(25.0, 16.0, 0))), (world::Rgb{40, 40, 40}));
}

TEST(RenderTopDownFigure, AtTimeCutsTheTrajectory) {
  const ReplayLog log = StraightFlight();
  FigureOptions o;
  o.metres_per_pixel = 0.5;
  o.at_time_s = 2.0;  // pose x = 20 m
  o.draw_value_map = false;
  auto frame = FigureFrameFor(log, o, nullptr);
  auto img = RenderTopDownFigure(log, o, nullptr);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(10.2, 0.1, 0))), kTrajectoryColour);
  EXPECT_NE(PixelAt(*img, frame->PixelOf(Vec3d(30.2, 0.1, 0))), kTrajectoryColour);
}

TEST(RenderTopDownFigure, WorldRenderUnderneathFillsTheSceneExtent) {
  world::GeneratorOptions g;
  g.family = "neighborhood";
  g.seed = 3;
  g.size_m = 120.0;
  auto scene = world::GenerateScene(g);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  ReplayLog log = StraightFlight();
  FigureOptions o;
  o.metres_per_pixel = 1.0;
  auto img = RenderTopDownFigure(log, o, &*scene);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  EXPECT_EQ(img->width, 120);
  EXPECT_EQ(img->height, 120);
  auto frame = FigureFrameFor(log, o, &*scene);
  EXPECT_EQ(PixelAt(*img, frame->PixelOf(Vec3d(20.5, 0.5, 0))), kTrajectoryColour);
  // Away from the overlays the pixels are the world's (not the plain background).
  int background = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) background += PixelAt(*img, Vec2d(x, y)) == world::Rgb{40, 40, 40} ? 1 : 0;
  }
  EXPECT_LT(background, 10);
}

TEST(WriteTopDownFigure, WritesADecodablePng) {
  const std::string path = (std::filesystem::temp_directory_path() / "airhunt_replay_figure_test.png").string();
  FigureOptions o;
  o.draw_world = false;
  ASSERT_TRUE(WriteTopDownFigure(StraightFlight(), o, path).ok());
  auto img = reasoning::LoadImageFile(path);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  EXPECT_EQ(img->width, 101);  // 61 m + 2 x 20 m at 1 m/px
  std::filesystem::remove(path);
  const Status bad = WriteTopDownFigure(StraightFlight(), o, "/no/such/dir/fig.png");
  EXPECT_EQ(bad.code(), StatusCode::kIoError);
}

}  // namespace
}  // namespace airhunt::replay
