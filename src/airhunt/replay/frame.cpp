#include "airhunt/replay/frame.hpp"

#include <fmt/format.h>

#include <cmath>

#include "airhunt/reasoning/image_codec.hpp"

namespace airhunt::replay {

std::string FrameOptions::Validate() const {
  if (jpeg_quality < 1 || jpeg_quality > 100) return FieldError("jpeg_quality", jpeg_quality, "must be in [1, 100]");
  return "";
}

void VisitFields(FieldVisitor& v, FrameOptions& o) {
  v.Field("jpeg_quality", &o.jpeg_quality, "JPEG quality of keyframe images in the replay [1, 100]");
  v.Field("png", &o.png, "store keyframe images as PNG (lossless, ~5x larger) instead of JPEG");
}

Result<FrameRecord> EncodeFrameImage(const reasoning::Image& image, const FrameOptions& options, const std::string& note) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("frame options: " + why);
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return InvalidArgument(fmt::format("image is {}x{} px with {} rgb bytes; expected width*height*3", image.width,
                                       image.height, image.rgb.size()));
  }
  auto bytes = options.png ? reasoning::EncodePng(image) : reasoning::EncodeJpeg(image, options.jpeg_quality);
  if (!bytes.ok()) return bytes.status();
  FrameRecord r;
  r.width = image.width;
  r.height = image.height;
  r.format = options.png ? "png" : "jpeg";
  r.bytes = std::move(bytes).value();
  r.note = note;
  return r;
}

Result<FrameRecord> MakeFrameRecord(const sim::CameraImage& image, const FrameOptions& options, const std::string& note) {
  if (const std::string why = options.Validate(); !why.empty()) return InvalidArgument("frame options: " + why);
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return InvalidArgument(fmt::format("camera image '{}' is {}x{} px with {} rgb bytes; expected width*height*3",
                                       image.name, image.width, image.height, image.rgb.size()));
  }
  reasoning::Image img;
  img.width = image.width;
  img.height = image.height;
  img.rgb = image.rgb;
  Result<FrameRecord> r = EncodeFrameImage(img, options, note);
  if (!r.ok()) return r.status();
  r->t_s = image.t_s;
  r->camera = image.name;
  r->camera_pose = CameraPoseOf(image.X_WC);
  return r;
}

PoseYaw CameraPoseOf(const Iso3d& X_WC) {
  PoseYaw p;
  p.p_W = X_WC.translation();
  // The optical axis is the camera's z axis (OpenCV convention); its heading is the yaw.
  const Vec3d z_W = X_WC.linear().col(2);
  p.yaw_rad = std::atan2(z_W.y(), z_W.x());
  return p;
}

}  // namespace airhunt::replay
