#pragma once
/// @file
/// The static transforms of /tf_static (tf2_msgs/TFMessage, latched): where the cameras sit on
/// the vehicle. The node reads each camera's mount from here by the images' frame_id
/// (base_link -> ... -> the optical frame), so a tilted or offset camera is taken as mounted.
/// Only static transforms: the mounts do not move; the body pose comes from the odometry.

#include <map>
#include <optional>
#include <string>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/ros/conversions.hpp"

namespace airhunt::ros1 {

/// geometry_msgs/Transform -> an isometry; errors name the field (not finite, not a unit
/// quaternion within 1e-2).
[[nodiscard]] Result<Iso3d> IsometryFromTransform(const msg::Transform& transform);
/// The isometry X_PC as the transform parent -> child of a TF message (IsometryFromTransform's
/// inverse); the header's stamp is left for the caller.
[[nodiscard]] msg::TransformStamped TransformFromIsometry(const std::string& parent, const std::string& child,
                                                          const Iso3d& X_PC);

/// Pose of a camera's optical frame in W for a body pose (level: yaw only, as the odometry's
/// heading) and the mount X_BC (optical frame in base_link, from TF).
[[nodiscard]] Iso3d CameraPoseFromMount(const PoseYaw& X_WB, const Iso3d& X_BC);

class StaticTransforms {
 public:
  /// Adds every transform of a /tf_static message (a later one for the same child replaces the
  /// earlier). Errors name the transform at fault; the others are still added.
  Status Add(const msg::TFMessage& message);
  /// X_PC: frame `child` in frame `parent`, composed along the chain of parents; nullopt when the
  /// chain from `child` does not reach `parent` (or loops).
  [[nodiscard]] std::optional<Iso3d> Lookup(const std::string& parent, const std::string& child) const;

 private:
  struct Edge {
    std::string parent;
    Iso3d X_PC;
  };
  std::map<std::string, Edge> by_child_;
};

}  // namespace airhunt::ros1
