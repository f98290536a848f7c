#include "airhunt/reasoning/image_codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<std::uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Base64Encode(Bytes("")), "");
  EXPECT_EQ(Base64Encode(Bytes("f")), "Zg==");
  EXPECT_EQ(Base64Encode(Bytes("fo")), "Zm8=");
  EXPECT_EQ(Base64Encode(Bytes("foo")), "Zm9v");
  EXPECT_EQ(Base64Encode(Bytes("foob")), "Zm9vYg==");
  EXPECT_EQ(Base64Encode(Bytes("fooba")), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode(Bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode({0xff, 0xfe, 0x00}), "//4A");
}

TEST(EncodePngTest, RoundTripsExactly) {
  const Image img = testing::MakeImage(23, 17);
  Result<std::vector<std::uint8_t>> png = EncodePng(img);
  ASSERT_TRUE(png.ok());
  const std::vector<std::uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ASSERT_GE(png->size(), signature.size());
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png->begin()));
  Result<Image> back = DecodeImage(*png, "mem.png");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->width, 23);
  EXPECT_EQ(back->height, 17);
  EXPECT_EQ(back->rgb, img.rgb);
}

TEST(EncodeJpegTest, DecodesToTheSameSize) {
  Result<std::vector<std::uint8_t>> jpg = EncodeJpeg(testing::MakeImage(32, 24), 80);
  ASSERT_TRUE(jpg.ok());
  ASSERT_GE(jpg->size(), 2u);
  EXPECT_EQ((*jpg)[0], 0xff);
  EXPECT_EQ((*jpg)[1], 0xd8);
  Result<Image> back = DecodeImage(*jpg, "mem.jpg");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->width, 32);
  EXPECT_EQ(back->height, 24);
}

TEST(EncodeTest, MalformedImageIsRejected) {
  Image img = testing::MakeImage(4, 4);
  img.rgb.resize(5);
  EXPECT_EQ(EncodePng(img).status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(EncodeJpeg(testing::MakeImage(4, 4), 0).status().message(), HasSubstr("jpeg_quality: 0"));
}

TEST(ImageDataUrlTest, HasMimeAndBase64Payload) {
  Result<std::string> png = ImageDataUrl(testing::MakeImage(4, 4), ImageFormat::kPng, 90);
  ASSERT_TRUE(png.ok());
  EXPECT_THAT(*png, StartsWith("data:image/png;base64,iVBORw0KGgo"));  // base64 of the PNG signature
  Result<std::string> jpg = ImageDataUrl(testing::MakeImage(4, 4), ImageFormat::kJpeg, 90);
  ASSERT_TRUE(jpg.ok());
  EXPECT_THAT(*jpg, StartsWith("data:image/jpeg;base64,/9j/"));
}

TEST(DownscaleToFitTest, AveragesWholeBlocks) {
  Image img;
  img.width = 4;
  img.height = 2;
  // Left 2x2 block: red 0,10,20,30 -> mean 15; right block: red 100 everywhere.
  const std::uint8_t reds[8] = {0, 10, 100, 100, 20, 30, 100, 100};
  for (std::uint8_t r : reds) img.rgb.insert(img.rgb.end(), {r, 7, 255});
  const Image small = DownscaleToFit(img, 2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.rgb, (std::vector<std::uint8_t>{15, 7, 255, 100, 7, 255}));
}

TEST(DownscaleToFitTest, SmallImageIsUnchangedAndBadSideThrows) {
  const Image img = testing::MakeImage(5, 3);
  EXPECT_EQ(DownscaleToFit(img, 5).rgb, img.rgb);
  const Image shrunk = DownscaleToFit(testing::MakeImage(640, 480), 100);
  EXPECT_LE(shrunk.width, 100);
  EXPECT_LE(shrunk.height, 100);
  EXPECT_EQ(shrunk.Validate(), "");
  EXPECT_THROW((void)DownscaleToFit(img, 0), std::invalid_argument);
}

TEST(DecodeImageTest, GarbageAndMissingFilesAreReported) {
  Result<Image> bad = DecodeImage(Bytes("not an image"), "x.png");
  EXPECT_EQ(bad.status().code(), StatusCode::kParseError);
  EXPECT_THAT(bad.status().message(), HasSubstr("image 'x.png': cannot decode"));
  EXPECT_EQ(LoadImageFile("/nonexistent/y.png").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace airhunt::reasoning
