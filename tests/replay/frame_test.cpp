// MakeFrameRecord (frame.hpp): encoding of a camera image for the replay.
#include "airhunt/replay/frame.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/map/camera.hpp"
#include "airhunt/reasoning/image_codec.hpp"

namespace airhunt::replay {
namespace {

sim::CameraImage Gradient(int w, int h) {
  sim::CameraImage img;
  img.name = "left";
  img.t_s = 12.5;
  img.width = w;
  img.height = h;
  img.X_WC = map::CameraPoseLookingAlong(Vec3d(1, 2, 3), 1.0);
  img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      auto* p = &img.rgb[img.Index(u, v) * 3];
      p[0] = static_cast<std::uint8_t>(u * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(v * 255 / (h - 1));
      p[2] = 100;
    }
  }
  return img;
}

TEST(FrameOptions, ValidateQuotesTheBadValue) {
  FrameOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.jpeg_quality = 0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("jpeg_quality = 0"));
}

TEST(MakeFrameRecord, PngRoundTripsPixelsAndKeepsPose) {
  const sim::CameraImage img = Gradient(20, 10);
  FrameOptions o;
  o.png = true;
  auto r = MakeFrameRecord(img, o, "kf 1");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, "png");
  EXPECT_EQ(r->camera, "left");
  EXPECT_EQ(r->t_s, 12.5);
  EXPECT_EQ(r->note, "kf 1");
  EXPECT_TRUE(r->camera_pose.p_W.isApprox(Vec3d(1, 2, 3)));
  EXPECT_NEAR(r->camera_pose.yaw_rad, 1.0, 1e-9);
  auto decoded = reasoning::DecodeImage(r->bytes, "frame");
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->width, 20);
  EXPECT_EQ(decoded->rgb, img.rgb);
}

TEST(MakeFrameRecord, JpegIsCloseAndSmallerThanRaw) {
  const sim::CameraImage img = Gradient(160, 92);
  auto r = MakeFrameRecord(img, FrameOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->format, "jpeg");
  EXPECT_LT(r->bytes.size(), img.rgb.size() / 4);
  auto decoded = reasoning::DecodeImage(r->bytes, "frame");
  ASSERT_TRUE(decoded.ok());
  ASSERT_EQ(decoded->rgb.size(), img.rgb.size());
  double err = 0;
  for (std::size_t i = 0; i < img.rgb.size(); ++i) err += std::abs(decoded->rgb[i] - img.rgb[i]);
  EXPECT_LT(err / img.rgb.size(), 6.0);
}

TEST(MakeFrameRecord, MismatchedBufferIsAnError) {
  sim::CameraImage img = Gradient(8, 8);
  img.rgb.pop_back();
  auto r = MakeFrameRecord(img, FrameOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("8x8"));
}

}  // namespace
}  // namespace airhunt::replay
