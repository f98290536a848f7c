// The ROS node's conversions of outside messages (src/airhunt/ros/conversions.hpp): the
// detections JSON, and clouds and images whose size fields and bytes come from the input. Every
// input must give a value or a status, never a crash or an out-of-bounds read.
#include <cstdint>
#include <cstring>

#include "airhunt/ros/conversions.hpp"
#include "fuzz_input.hpp"

namespace {

std::uint32_t Take32(const std::uint8_t*& data, std::size_t& size) {
  std::uint32_t v = 0;
  if (size >= 4) {
    std::memcpy(&v, data, 4);
    data += 4;
    size -= 4;
  }
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace airhunt::ros1;
  (void)DetectionsFromJson(airhunt::fuzz::AsString(data, size));

  const std::uint8_t* p = data;
  std::size_t n = size;
  msg::PointCloud2 cloud;
  cloud.header.frame_id = kMapFrame;
  cloud.width = Take32(p, n) % 4096;
  cloud.height = Take32(p, n) % 4;
  cloud.point_step = Take32(p, n) % 64;
  cloud.row_step = Take32(p, n) % 65536;
  for (const char* name : {"x", "y", "z"}) {
    msg::PointField f;
    f.name = name;
    f.offset = Take32(p, n) % 64;
    f.datatype = msg::PointField::FLOAT32;
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.data.assign(p, p + n);
  (void)ScanFromPointCloud2(cloud, airhunt::Vec3d::Zero(), 10.0f);

  msg::Image image;
  image.width = Take32(p, n) % 64;
  image.height = Take32(p, n) % 64;
  image.step = Take32(p, n) % 512;
  image.encoding = (size % 2) ? "rgb8" : "bgr8";
  image.data.assign(p, p + n);
  msg::Image depth = image;
  depth.encoding = "32FC1";
  depth.step = image.width * 4;
  msg::CameraInfo info;
  info.width = image.width;
  info.height = image.height;
  info.K = {50.0, 0.0, image.width / 2.0, 0.0, 50.0, image.height / 2.0, 0.0, 0.0, 1.0};
  (void)CheckImageMessage(image, "image");
  (void)CameraFrameFromImages("front", 0.0, image, depth, info, airhunt::Iso3d::Identity());
  return 0;
}
