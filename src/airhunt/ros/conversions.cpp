#include "airhunt/ros/conversions.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

namespace airhunt::ros1 {

namespace {

bool Finite(const msg::Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool Finite(const msg::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Finite(const msg::Quaternion& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
double Norm(const msg::Quaternion& q) { return std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w); }

Eigen::Quaterniond ToEigen(const msg::Quaternion& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(); }

// The offset of a float32 field named `name`, or an error naming it.
Result<std::uint32_t> FloatField(const msg::PointCloud2& msg, const char* name) {
  for (const msg::PointField& f : msg.fields) {
    if (f.name != name) continue;
    if (f.datatype != msg::PointField::FLOAT32 || f.count != 1) {
      return InvalidArgument(fmt::format("fields['{}']: datatype {} count {}; expected FLOAT32 (7) count 1", name,
                                         f.datatype, f.count));
    }
    if (f.offset + 4 > msg.point_step) {
      return InvalidArgument(fmt::format("fields['{}'].offset = {} beyond point_step = {}", name, f.offset, msg.point_step));
    }
    return f.offset;
  }
  return InvalidArgument(fmt::format("fields: no '{}' field", name));
}

msg::PointField Field(const char* name, std::uint32_t offset) {
  msg::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = msg::PointField::FLOAT32;
  f.count = 1;
  return f;
}

// An unorganised cloud of float32 fields (x, y, z first), `rows` points.
msg::PointCloud2 MakeCloud(const std::vector<const char*>& names, std::size_t rows, const ::ros::Time& stamp) {
  msg::PointCloud2 c;
  c.header.stamp = stamp;
  c.header.frame_id = kMapFrame;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(rows);
  for (std::size_t i = 0; i < names.size(); ++i) c.fields.push_back(Field(names[i], static_cast<std::uint32_t>(4 * i)));
  c.is_bigendian = false;
  c.point_step = static_cast<std::uint32_t>(4 * names.size());
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  return c;
}

void PutFloat(msg::PointCloud2* c, std::size_t point, std::size_t field, float value) {
  std::memcpy(c->data.data() + point * c->point_step + 4 * field, &value, 4);
}

// Checks an image's size fields against the expected ones and its data length.
Status CheckImage(const char* what, const msg::Image& img, std::uint32_t width, std::uint32_t height,
                  std::uint32_t bytes_per_pixel) {
  if (img.width != width || img.height != height) {
    return InvalidArgument(fmt::format("{}: {}x{} px but camera_info says {}x{}", what, img.width, img.height, width, height));
  }
  if (img.step < width * bytes_per_pixel) {
    return InvalidArgument(fmt::format("{}.step = {} < width * {} bytes = {}", what, img.step, bytes_per_pixel,
                                       width * bytes_per_pixel));
  }
  if (img.data.size() < static_cast<std::size_t>(img.step) * height) {
    return InvalidArgument(fmt::format("{}.data: {} bytes, expected step * height = {}", what, img.data.size(),
                                       static_cast<std::size_t>(img.step) * height));
  }
  if (img.is_bigendian && bytes_per_pixel > 1) return InvalidArgument(fmt::format("{}.is_bigendian: not supported", what));
  return Status::Ok();
}

}  // namespace

double YawOf(const msg::Quaternion& q) {
  const Eigen::Quaterniond e = ToEigen(q);
  const Vec3d x_W = e * Vec3d::UnitX();
  return std::atan2(x_W.y(), x_W.x());
}

msg::Quaternion QuaternionOfYaw(double yaw_rad) {
  msg::Quaternion q;
  q.w = std::cos(0.5 * yaw_rad);
  q.z = std::sin(0.5 * yaw_rad);
  return q;
}

Result<mission::VehicleState> VehicleStateFromOdometry(const msg::Odometry& msg, double t_s) {
  if (msg.header.frame_id != kMapFrame && msg.header.frame_id != kOdomFrame) {
    return InvalidArgument(fmt::format("header.frame_id = '{}': expected '{}' or '{}'", msg.header.frame_id, kMapFrame,
                                       kOdomFrame));
  }
  const msg::Pose& pose = msg.pose.pose;
  if (!Finite(pose.position)) {
    return InvalidArgument(fmt::format("pose.pose.position = ({}, {}, {}): not finite", pose.position.x, pose.position.y,
                                       pose.position.z));
  }
  if (!Finite(pose.orientation) || std::abs(Norm(pose.orientation) - 1.0) > 1e-2) {
    return InvalidArgument(fmt::format("pose.pose.orientation = ({}, {}, {}, {}): not a unit quaternion",
                                       pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w));
  }
  if (!Finite(msg.twist.twist.linear)) return InvalidArgument("twist.twist.linear: not finite");
  if (!std::isfinite(t_s)) return InvalidArgument("header.stamp: not finite");
  mission::VehicleState s;
  s.t_s = t_s;
  s.p_W = {pose.position.x, pose.position.y, pose.position.z};
  s.yaw_rad = YawOf(pose.orientation);
  const Vec3d v_B(msg.twist.twist.linear.x, msg.twist.twist.linear.y, msg.twist.twist.linear.z);
  s.v_W = ToEigen(pose.orientation) * v_B;
  return s;
}

msg::Odometry OdometryFromVehicleState(const mission::VehicleState& state, const ::ros::Time& stamp) {
  msg::Odometry o;
  o.header.stamp = stamp;
  o.header.frame_id = kMapFrame;
  o.child_frame_id = kBaseFrame;
  o.pose.pose.position.x = state.p_W.x();
  o.pose.pose.position.y = state.p_W.y();
  o.pose.pose.position.z = state.p_W.z();
  o.pose.pose.orientation = QuaternionOfYaw(state.yaw_rad);
  const Vec3d v_B = Eigen::AngleAxisd(-state.yaw_rad, Vec3d::UnitZ()) * state.v_W;
  o.twist.twist.linear.x = v_B.x();
  o.twist.twist.linear.y = v_B.y();
  o.twist.twist.linear.z = v_B.z();
  return o;
}

Result<map::Scan> ScanFromPointCloud2(const msg::PointCloud2& msg, const Vec3d& origin_W, float max_range_m,
                                      int* skipped) {
  if (msg.header.frame_id != kMapFrame && msg.header.frame_id != kOdomFrame) {
    return InvalidArgument(fmt::format("header.frame_id = '{}': expected a registered cloud in '{}'", msg.header.frame_id,
                                       kMapFrame));
  }
  const std::size_t points = static_cast<std::size_t>(msg.width) * msg.height;
  if (points == 0) return InvalidArgument("width * height = 0: empty cloud");
  if (msg.is_bigendian) return InvalidArgument("is_bigendian: big-endian clouds are not supported");
  if (msg.point_step == 0 || static_cast<std::size_t>(msg.point_step) * msg.width > msg.row_step) {
    return InvalidArgument(fmt::format("point_step = {} * width = {} exceeds row_step = {}", msg.point_step, msg.width,
                                       msg.row_step));
  }
  if (msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height) {
    return InvalidArgument(fmt::format("data: {} bytes, expected row_step * height = {}", msg.data.size(),
                                       static_cast<std::size_t>(msg.row_step) * msg.height));
  }
  if (!origin_W.allFinite()) return InvalidArgument("origin: the vehicle's position is not finite");
  Result<std::uint32_t> ox = FloatField(msg, "x");
  if (!ox.ok()) return ox.status();
  Result<std::uint32_t> oy = FloatField(msg, "y");
  if (!oy.ok()) return oy.status();
  Result<std::uint32_t> oz = FloatField(msg, "z");
  if (!oz.ok()) return oz.status();
  map::Scan scan;
  scan.origin_W = origin_W.cast<float>();
  scan.max_range_m = max_range_m;
  scan.points_W.reserve(points);
  int bad = 0;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    for (std::uint32_t c = 0; c < msg.width; ++c) {
      const std::uint8_t* p = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step +
                              static_cast<std::size_t>(c) * msg.point_step;
      float x, y, z;
      std::memcpy(&x, p + *ox, 4);
      std::memcpy(&y, p + *oy, 4);
      std::memcpy(&z, p + *oz, 4);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        ++bad;
        continue;
      }
      scan.points_W.emplace_back(x, y, z);
    }
  }
  if (skipped != nullptr) *skipped = bad;
  if (scan.points_W.empty()) return InvalidArgument(fmt::format("data: none of the {} points is finite", points));
  return scan;
}

Result<map::Scan> ScanAtStamp(const msg::PointCloud2& msg, const OdometryHistory& odometry, float max_range_m,
                              int* skipped) {
  // The cloud's own faults first (an empty cloud is that, whatever its stamp), then its origin.
  Result<map::Scan> scan = ScanFromPointCloud2(msg, Vec3d::Zero(), max_range_m, skipped);
  if (!scan.ok()) return scan;
  const std::optional<mission::VehicleState> at = odometry.At(msg.header.stamp.toSec());
  if (!at) {
    return InvalidArgument(fmt::format("header.stamp = {:.3f} s: no odometry near it (the scan's origin is unknown)",
                                       msg.header.stamp.toSec()));
  }
  if (!at->p_W.allFinite()) return InvalidArgument("origin: the vehicle's position is not finite");
  scan->origin_W = at->p_W.cast<float>();
  return scan;
}

msg::PointCloud2 PointCloud2FromScan(const map::Scan& scan, const ::ros::Time& stamp) {
  msg::PointCloud2 c = MakeCloud({"x", "y", "z"}, scan.points_W.size(), stamp);
  for (std::size_t i = 0; i < scan.points_W.size(); ++i) {
    for (int k = 0; k < 3; ++k) PutFloat(&c, i, static_cast<std::size_t>(k), scan.points_W[i][k]);
  }
  return c;
}

Result<perception::CameraFrame> CameraFrameFromImages(const std::string& camera, double t_s,
                                                      const msg::Image& rgb, const msg::Image& depth,
                                                      const msg::CameraInfo& info, const Iso3d& X_WC,
                                                      const msg::Image* labels) {
  if (info.width == 0 || info.height == 0 || info.width > 8192 || info.height > 8192) {
    return InvalidArgument(fmt::format("camera_info: {}x{} px", info.width, info.height));
  }
  const double fx = info.K[0], fy = info.K[4], cx = info.K[2], cy = info.K[5];
  if (!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) && fx > 0.0 && fy > 0.0)) {
    return InvalidArgument(fmt::format("camera_info.K: fx = {}, fy = {}, cx = {}, cy = {}", fx, fy, cx, cy));
  }
  if (rgb.encoding != "rgb8" && rgb.encoding != "bgr8") {
    return InvalidArgument(fmt::format("image.encoding = '{}': expected rgb8 or bgr8", rgb.encoding));
  }
  const bool depth_mm = depth.encoding == "16UC1" || depth.encoding == "mono16";
  if (depth.encoding != "32FC1" && !depth_mm) {
    return InvalidArgument(fmt::format("depth.encoding = '{}': expected 32FC1 [m] or 16UC1 [mm]", depth.encoding));
  }
  if (!X_WC.matrix().allFinite()) return InvalidArgument("camera pose: not finite (odometry)");
  const std::uint32_t w = info.width, h = info.height;
  AIRHUNT_RETURN_IF_ERROR(CheckImage("image", rgb, w, h, 3));
  AIRHUNT_RETURN_IF_ERROR(CheckImage("depth", depth, w, h, depth_mm ? 2 : 4));
  if (labels != nullptr) {
    if (labels->encoding != "32SC2") {
      return InvalidArgument(fmt::format("labels.encoding = '{}': expected 32SC2", labels->encoding));
    }
    AIRHUNT_RETURN_IF_ERROR(CheckImage("labels", *labels, w, h, 8));
  }
  perception::CameraFrame f;
  f.camera = camera;
  f.t_s = t_s;
  f.intrinsics.width = static_cast<int>(w);
  f.intrinsics.height = static_cast<int>(h);
  f.intrinsics.fx = fx;
  f.intrinsics.fy = fy;
  f.intrinsics.cx = cx;
  f.intrinsics.cy = cy;
  f.X_WC = X_WC;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  f.rgb.resize(3 * n);
  f.depth_m.resize(n);
  const bool bgr = rgb.encoding == "bgr8";
  for (std::uint32_t v = 0; v < h; ++v) {
    const std::uint8_t* row = rgb.data.data() + static_cast<std::size_t>(v) * rgb.step;
    const std::uint8_t* drow = depth.data.data() + static_cast<std::size_t>(v) * depth.step;
    for (std::uint32_t u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      for (int k = 0; k < 3; ++k) f.rgb[3 * i + static_cast<std::size_t>(k)] = row[3 * u + static_cast<std::size_t>(bgr ? 2 - k : k)];
      float d = 0.0f;
      if (depth_mm) {
        std::uint16_t mm;
        std::memcpy(&mm, drow + 2 * u, 2);
        d = 0.001f * static_cast<float>(mm);
      } else {
        std::memcpy(&d, drow + 4 * u, 4);
      }
      // 0 = no return (the frame's convention); NaN and inf are what ROS drivers send for it.
      f.depth_m[i] = std::isfinite(d) && d > 0.0f ? d : 0.0f;
    }
  }
  if (labels != nullptr) {
    perception::FrameLabels l;
    l.class_ids.resize(n);
    l.instance_ids.resize(n);
    for (std::uint32_t v = 0; v < h; ++v) {
      const std::uint8_t* row = labels->data.data() + static_cast<std::size_t>(v) * labels->step;
      for (std::uint32_t u = 0; u < w; ++u) {
        std::int32_t cls, inst;
        std::memcpy(&cls, row + 8 * u, 4);
        std::memcpy(&inst, row + 8 * u + 4, 4);
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        l.class_ids[i] = static_cast<std::uint32_t>(std::max(0, cls));
        l.instance_ids[i] = static_cast<std::uint32_t>(std::max(0, inst));
      }
    }
    f.labels = std::move(l);
  }
  if (const std::string why = f.Validate(); !why.empty()) return InvalidArgument("frame: " + why);
  return f;
}

CameraMessages MessagesFromCameraFrame(const perception::CameraFrame& frame, const std::string& frame_id,
                                       const ::ros::Time& stamp) {
  CameraMessages m;
  const std::uint32_t w = static_cast<std::uint32_t>(frame.width()), h = static_cast<std::uint32_t>(frame.height());
  const auto header = [&](msg::Image* img, const char* encoding, std::uint32_t bytes) {
    img->header.stamp = stamp;
    img->header.frame_id = frame_id;
    img->width = w;
    img->height = h;
    img->encoding = encoding;
    img->is_bigendian = false;
    img->step = w * bytes;
    img->data.resize(static_cast<std::size_t>(img->step) * h);
  };
  header(&m.rgb, "rgb8", 3);
  if (frame.rgb.size() == m.rgb.data.size()) std::memcpy(m.rgb.data.data(), frame.rgb.data(), frame.rgb.size());
  header(&m.depth, "32FC1", 4);
  if (frame.depth_m.size() * 4 == m.depth.data.size()) {
    std::memcpy(m.depth.data.data(), frame.depth_m.data(), m.depth.data.size());
  }
  m.info.header = m.rgb.header;
  m.info.width = w;
  m.info.height = h;
  m.info.distortion_model = "plumb_bob";
  m.info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  m.info.K = {frame.intrinsics.fx, 0.0, frame.intrinsics.cx, 0.0, frame.intrinsics.fy, frame.intrinsics.cy, 0.0, 0.0, 1.0};
  m.info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  m.info.P = {frame.intrinsics.fx, 0.0, frame.intrinsics.cx, 0.0, 0.0, frame.intrinsics.fy, frame.intrinsics.cy, 0.0,
              0.0, 0.0, 1.0, 0.0};
  if (frame.labels) {
    msg::Image l;
    header(&l, "32SC2", 8);
    const std::size_t n = frame.PixelCount();
    for (std::size_t i = 0; i < n && i < frame.labels->class_ids.size() && i < frame.labels->instance_ids.size(); ++i) {
      const std::int32_t cls = static_cast<std::int32_t>(frame.labels->class_ids[i]);
      const std::int32_t inst = static_cast<std::int32_t>(frame.labels->instance_ids[i]);
      std::memcpy(l.data.data() + 8 * i, &cls, 4);
      std::memcpy(l.data.data() + 8 * i + 4, &inst, 4);
    }
    m.labels = std::move(l);
  }
  return m;
}

Status CheckImageMessage(const msg::Image& img, const std::string& kind) {
  std::uint32_t bytes = 0;
  if (kind == "image" && (img.encoding == "rgb8" || img.encoding == "bgr8")) bytes = 3;
  if (kind == "depth" && img.encoding == "32FC1") bytes = 4;
  if (kind == "depth" && (img.encoding == "16UC1" || img.encoding == "mono16")) bytes = 2;
  if (kind == "labels" && img.encoding == "32SC2") bytes = 8;
  if (bytes == 0) {
    const char* expected = kind == "image" ? "rgb8 or bgr8" : kind == "depth" ? "32FC1 or 16UC1" : "32SC2";
    return InvalidArgument(fmt::format("{}.encoding = '{}': expected {}", kind, img.encoding, expected));
  }
  if (img.width == 0 || img.height == 0) return InvalidArgument(fmt::format("{}: {}x{} px", kind, img.width, img.height));
  if (img.step < img.width * bytes) {
    return InvalidArgument(fmt::format("{}.step = {} < width * {} bytes", kind, img.step, bytes));
  }
  if (img.data.size() < static_cast<std::size_t>(img.step) * img.height) {
    return InvalidArgument(fmt::format("{}.data: {} bytes, expected step * height = {}", kind, img.data.size(),
                                       static_cast<std::size_t>(img.step) * img.height));
  }
  return Status::Ok();
}

Iso3d CameraPoseFromBody(const PoseYaw& X_WB, double mount_yaw_rad, const Vec3d& p_BC) {
  // Optical frame of a camera looking along body +x: x_C = -y_B, y_C = -z_B, z_C = +x_B.
  Mat3d R_B_opt;
  R_B_opt.col(0) = Vec3d(0, -1, 0);
  R_B_opt.col(1) = Vec3d(0, 0, -1);
  R_B_opt.col(2) = Vec3d(1, 0, 0);
  const Mat3d R_WB = Eigen::AngleAxisd(X_WB.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  const Mat3d R_BC = Eigen::AngleAxisd(mount_yaw_rad, Vec3d::UnitZ()).toRotationMatrix() * R_B_opt;
  Iso3d X_WC = Iso3d::Identity();
  X_WC.linear() = R_WB * R_BC;
  X_WC.translation() = X_WB.p_W + R_WB * p_BC;
  return X_WC;
}

Result<DetectionsMessage> DetectionsFromJson(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return InvalidArgument("data: not a JSON object");
  DetectionsMessage m;
  if (!j.contains("camera") || !j["camera"].is_string()) return InvalidArgument("camera: missing or not a string");
  if (!j.contains("stamp") || !j["stamp"].is_number()) return InvalidArgument("stamp: missing or not a number");
  if (!j.contains("detections") || !j["detections"].is_array()) return InvalidArgument("detections: missing or not an array");
  m.camera = j["camera"].get<std::string>();
  m.stamp_s = j["stamp"].get<double>();
  if (!std::isfinite(m.stamp_s)) return InvalidArgument("stamp: not finite");
  for (std::size_t i = 0; i < j["detections"].size(); ++i) {
    const nlohmann::json& d = j["detections"][i];
    const std::string where = fmt::format("detections[{}]", i);
    if (!d.is_object()) return InvalidArgument(where + ": not an object");
    if (!d.contains("category") || !d["category"].is_string()) return InvalidArgument(where + ".category: missing");
    if (!d.contains("score") || !d["score"].is_number()) return InvalidArgument(where + ".score: missing");
    if (!d.contains("box") || !d["box"].is_array() || d["box"].size() != 4) {
      return InvalidArgument(where + ".box: expected [x_min, y_min, x_max, y_max]");
    }
    perception::Detection det;
    det.category = d["category"].get<std::string>();
    det.score = d["score"].get<double>();
    if (!(det.score >= 0.0 && det.score <= 1.0)) return InvalidArgument(fmt::format("{}.score = {}: not in [0, 1]", where, det.score));
    for (const nlohmann::json& b : d["box"]) {
      if (!b.is_number()) return InvalidArgument(where + ".box: not numbers");
    }
    det.box.x_min = d["box"][0].get<double>();
    det.box.y_min = d["box"][1].get<double>();
    det.box.x_max = d["box"][2].get<double>();
    det.box.y_max = d["box"][3].get<double>();
    if (!(det.box.x_max > det.box.x_min && det.box.y_max > det.box.y_min)) {
      return InvalidArgument(where + ".box: x_max <= x_min or y_max <= y_min");
    }
    if (d.contains("mask")) {
      if (!d["mask"].is_array()) return InvalidArgument(where + ".mask: not an array");
      for (const nlohmann::json& px : d["mask"]) {
        if (!px.is_number_unsigned()) return InvalidArgument(where + ".mask: not pixel indices");
        det.mask.push_back(px.get<std::uint32_t>());
      }
      std::sort(det.mask.begin(), det.mask.end());
    }
    if (d.contains("id")) {
      if (!d["id"].is_number_unsigned()) return InvalidArgument(where + ".id: not an unsigned integer");
      det.detection_id = d["id"].get<std::uint64_t>();
    }
    det.camera = m.camera;
    det.stamp_s = m.stamp_s;
    m.detections.push_back(std::move(det));
  }
  return m;
}

std::string DetectionsToJson(const DetectionsMessage& m) {
  nlohmann::json j;
  j["camera"] = m.camera;
  j["stamp"] = m.stamp_s;
  j["detections"] = nlohmann::json::array();
  for (const perception::Detection& d : m.detections) {
    nlohmann::json o = {{"category", d.category},
                        {"score", d.score},
                        {"box", {d.box.x_min, d.box.y_min, d.box.x_max, d.box.y_max}},
                        {"mask", d.mask}};
    if (d.detection_id != 0) o["id"] = d.detection_id;
    j["detections"].push_back(std::move(o));
  }
  return j.dump();
}

msg::MultiDOFJointTrajectory TrajectoryFromSetpoint(const mission::FlightSetpoint& s, const ::ros::Time& stamp) {
  msg::MultiDOFJointTrajectory t;
  t.header.stamp = stamp;
  t.header.frame_id = kMapFrame;
  t.joint_names = {kBaseFrame};
  msg::MultiDOFJointTrajectoryPoint p;
  msg::Transform x;
  x.translation.x = s.p_W.x();
  x.translation.y = s.p_W.y();
  x.translation.z = s.p_W.z();
  x.rotation = QuaternionOfYaw(s.yaw_rad);
  msg::Twist v;
  v.linear.x = s.v_W.x();
  v.linear.y = s.v_W.y();
  v.linear.z = s.v_W.z();
  msg::Twist a;
  a.linear.x = s.a_W.x();
  a.linear.y = s.a_W.y();
  a.linear.z = s.a_W.z();
  p.transforms.push_back(x);
  p.velocities.push_back(v);
  p.accelerations.push_back(a);
  p.time_from_start = ::ros::Duration(0.0);
  t.points.push_back(p);
  return t;
}

Result<mission::FlightSetpoint> SetpointFromTrajectory(const msg::MultiDOFJointTrajectory& msg) {
  if (msg.header.frame_id != kMapFrame) {
    return InvalidArgument(fmt::format("header.frame_id = '{}': expected '{}'", msg.header.frame_id, kMapFrame));
  }
  if (msg.points.empty() || msg.points[0].transforms.empty()) return InvalidArgument("points[0].transforms: empty");
  const msg::MultiDOFJointTrajectoryPoint& p = msg.points[0];
  const msg::Transform& x = p.transforms[0];
  if (!Finite(x.translation) || !Finite(x.rotation) || Norm(x.rotation) < 0.5) {
    return InvalidArgument("points[0].transforms[0]: not finite or not a rotation");
  }
  mission::FlightSetpoint s;
  s.p_W = {x.translation.x, x.translation.y, x.translation.z};
  s.yaw_rad = YawOf(x.rotation);
  if (!p.velocities.empty()) {
    if (!Finite(p.velocities[0].linear)) return InvalidArgument("points[0].velocities[0]: not finite");
    s.v_W = {p.velocities[0].linear.x, p.velocities[0].linear.y, p.velocities[0].linear.z};
  }
  if (!p.accelerations.empty()) {
    if (!Finite(p.accelerations[0].linear)) return InvalidArgument("points[0].accelerations[0]: not finite");
    s.a_W = {p.accelerations[0].linear.x, p.accelerations[0].linear.y, p.accelerations[0].linear.z};
  }
  return s;
}

msg::PointCloud2 PointCloud2FromValueMap(const map::ValueMap& values, const ::ros::Time& stamp) {
  std::vector<std::array<float, 5>> points;
  const map::VoxelGeometry& g = values.storage_geometry();
  values.ForEachObserved([&](const map::VoxelKey& k, const map::ValueVoxel& v) {
    const Vec3d c = g.Center(k);
    points.push_back({static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()), v.value,
                      v.confidence});
  });
  msg::PointCloud2 c = MakeCloud({"x", "y", "z", "value", "confidence"}, points.size(), stamp);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t k = 0; k < 5; ++k) PutFloat(&c, i, k, points[i][k]);
  }
  return c;
}

msg::MarkerArray MarkersFromPlan(const std::vector<planning::FrontierCluster>& clusters,
                                                const PoseYaw& vehicle_W, const std::vector<PoseYaw>& tour,
                                                const ::ros::Time& stamp) {
  msg::MarkerArray out;
  msg::Marker clear;
  clear.header.stamp = stamp;
  clear.header.frame_id = kMapFrame;
  clear.action = msg::Marker::DELETEALL;
  out.markers.push_back(clear);
  const auto base = [&](const char* ns, int id, int type) {
    msg::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = kMapFrame;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = msg::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.color.a = 0.9f;
    return m;
  };
  msg::Marker spheres = base("clusters", 0, msg::Marker::SPHERE_LIST);
  spheres.scale.x = spheres.scale.y = spheres.scale.z = 1.0;
  int id = 0;
  for (const planning::FrontierCluster& c : clusters) {
    msg::Point p;
    p.x = c.centroid_W.x();
    p.y = c.centroid_W.y();
    p.z = c.centroid_W.z();
    spheres.points.push_back(p);
    msg::ColorRGBA col;
    const float v = static_cast<float>(std::clamp(c.mean_value, 0.0, 1.0));
    col.r = v;
    col.g = 0.2f;
    col.b = 1.0f - v;
    col.a = c.dormant ? 0.3f : 0.9f;
    spheres.colors.push_back(col);
    if (!c.viewpoints.empty()) {
      const PoseYaw& vp = c.viewpoints.front().pose_W;
      msg::Marker arrow = base("viewpoints", id++, msg::Marker::ARROW);
      arrow.pose.position.x = vp.p_W.x();
      arrow.pose.position.y = vp.p_W.y();
      arrow.pose.position.z = vp.p_W.z();
      arrow.pose.orientation = QuaternionOfYaw(vp.yaw_rad);
      arrow.scale.x = 1.5;
      arrow.scale.y = arrow.scale.z = 0.2;
      arrow.color.g = 1.0f;
      out.markers.push_back(arrow);
    }
  }
  out.markers.push_back(spheres);
  msg::Marker line = base("tour", 0, msg::Marker::LINE_STRIP);
  line.scale.x = 0.3;
  line.color.r = line.color.g = 1.0f;
  const auto add = [&](const Vec3d& p_W) {
    msg::Point p;
    p.x = p_W.x();
    p.y = p_W.y();
    p.z = p_W.z();
    line.points.push_back(p);
  };
  add(vehicle_W.p_W);
  for (const PoseYaw& w : tour) add(w.p_W);
  out.markers.push_back(line);
  return out;
}

}  // namespace airhunt::ros1
