#include "airhunt/ros/static_transforms.hpp"

#include <fmt/format.h>

#include <cmath>

namespace airhunt::ros1 {

Result<Iso3d> IsometryFromTransform(const msg::Transform& t) {
  const msg::Vector3& p = t.translation;
  const msg::Quaternion& q = t.rotation;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
    return InvalidArgument(fmt::format("translation = ({}, {}, {}): not finite", p.x, p.y, p.z));
  }
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-2) {
    return InvalidArgument(fmt::format("rotation = ({}, {}, {}, {}): not a unit quaternion", q.x, q.y, q.z, q.w));
  }
  Iso3d X = Iso3d::Identity();
  X.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  X.translation() = Vec3d(p.x, p.y, p.z);
  return X;
}

msg::TransformStamped TransformFromIsometry(const std::string& parent, const std::string& child, const Iso3d& X_PC) {
  msg::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = X_PC.translation().x();
  t.transform.translation.y = X_PC.translation().y();
  t.transform.translation.z = X_PC.translation().z();
  const Eigen::Quaterniond q(X_PC.linear());
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

Iso3d CameraPoseFromMount(const PoseYaw& X_WB, const Iso3d& X_BC) {
  Iso3d W_B = Iso3d::Identity();
  W_B.linear() = Eigen::AngleAxisd(X_WB.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  W_B.translation() = X_WB.p_W;
  return W_B * X_BC;
}

Status StaticTransforms::Add(const msg::TFMessage& message) {
  std::string errors;
  for (std::size_t i = 0; i < message.transforms.size(); ++i) {
    const msg::TransformStamped& t = message.transforms[i];
    Result<Iso3d> X = IsometryFromTransform(t.transform);
    if (t.header.frame_id.empty() || t.child_frame_id.empty() || t.header.frame_id == t.child_frame_id) {
      X = InvalidArgument(fmt::format("frame_id '{}' -> child_frame_id '{}': two different frames needed",
                                      t.header.frame_id, t.child_frame_id));
    }
    if (!X.ok()) {
      errors += fmt::format("{}transforms[{}] ({} -> {}).{}", errors.empty() ? "" : "; ", i, t.header.frame_id,
                            t.child_frame_id, X.status().message());
      continue;
    }
    by_child_[t.child_frame_id] = Edge{t.header.frame_id, *X};
  }
  if (!errors.empty()) return InvalidArgument(errors);
  return Status::Ok();
}

std::optional<Iso3d> StaticTransforms::Lookup(const std::string& parent, const std::string& child) const {
  Iso3d X_PC = Iso3d::Identity();
  std::string frame = child;
  for (std::size_t hops = 0; hops <= by_child_.size(); ++hops) {
    if (frame == parent) return X_PC;
    const auto it = by_child_.find(frame);
    if (it == by_child_.end()) return std::nullopt;
    X_PC = it->second.X_PC * X_PC;
    frame = it->second.parent;
  }
  return std::nullopt;  // a loop
}

}  // namespace airhunt::ros1
