#pragma once
/// @file
/// ROS 1 messages <-> the mission core's types: pure functions, no node handles, no logging.
/// Conventions (REP 103 / REP 105): the world frame W is ENU and called `map`; the vehicle's body
/// frame is `base_link` (x forward, y left, z up); camera optical frames are x right, y down,
/// z forward. The node treats `odom` as `map` (a LiDAR-inertial odometry such as FAST-LIO gives
/// a drift-free enough `odom`; no loop closure moves it).
///
/// Every From* function checks what it reads and returns kInvalidArgument naming the field at
/// fault (a NaN pose, an empty cloud, a wrong encoding, sizes that do not agree): the node logs the
/// message and drops the message, it never crashes on input.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/ColorRGBA.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/map/scan.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/mission/mission.hpp"
#include "airhunt/mission/trajectory_follower.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/planning/frontier_clusters.hpp"
#include "airhunt/ros/odometry_history.hpp"

namespace airhunt::ros1 {

/// ROS 1's generated messages and roscpp's serializers name `Allocator::rebind`, which C++20
/// removed from std::allocator. The messages are instantiated with MessageAllocator instead:
/// strings stay std::string, vectors get VectorAllocator (std::allocator with rebind); the wire
/// format and the MD5 sums are the same.
template <class T>
struct VectorAllocator : std::allocator<T> {
  VectorAllocator() = default;
  template <class U>
  VectorAllocator(const VectorAllocator<U>&) noexcept {}  // NOLINT: allocators convert implicitly
  template <class U>
  struct rebind {
    using other = VectorAllocator<U>;
  };
};
struct MessageAllocator : std::allocator<void> {
  template <class T>
  struct rebind {
    using other = VectorAllocator<T>;
  };
};
template <>
struct MessageAllocator::rebind<char> {
  using other = std::allocator<char>;
};

/// The messages the node and the bridge use, with MessageAllocator.
namespace msg {
using Odometry = nav_msgs::Odometry_<MessageAllocator>;
using PointCloud2 = sensor_msgs::PointCloud2_<MessageAllocator>;
using PointField = sensor_msgs::PointField_<MessageAllocator>;
using Image = sensor_msgs::Image_<MessageAllocator>;
using CameraInfo = sensor_msgs::CameraInfo_<MessageAllocator>;
using MultiDOFJointTrajectory = trajectory_msgs::MultiDOFJointTrajectory_<MessageAllocator>;
using MultiDOFJointTrajectoryPoint = trajectory_msgs::MultiDOFJointTrajectoryPoint_<MessageAllocator>;
using MarkerArray = visualization_msgs::MarkerArray_<MessageAllocator>;
using Marker = visualization_msgs::Marker_<MessageAllocator>;
using ColorRGBA = std_msgs::ColorRGBA_<MessageAllocator>;
using String = std_msgs::String_<MessageAllocator>;
using Point = geometry_msgs::Point_<MessageAllocator>;
using Quaternion = geometry_msgs::Quaternion_<MessageAllocator>;
using Transform = geometry_msgs::Transform_<MessageAllocator>;
using TransformStamped = geometry_msgs::TransformStamped_<MessageAllocator>;
using Twist = geometry_msgs::Twist_<MessageAllocator>;
using Vector3 = geometry_msgs::Vector3_<MessageAllocator>;
using Pose = geometry_msgs::Pose_<MessageAllocator>;
using TFMessage = tf2_msgs::TFMessage_<MessageAllocator>;
using Clock = rosgraph_msgs::Clock_<MessageAllocator>;
}  // namespace msg

inline constexpr const char* kMapFrame = "map";
inline constexpr const char* kOdomFrame = "odom";
inline constexpr const char* kBaseFrame = "base_link";

/// Yaw [rad] of a quaternion (rotation about z of the heading); the quaternion must be finite and
/// non-zero (checked by the callers).
[[nodiscard]] double YawOf(const msg::Quaternion& q);
[[nodiscard]] msg::Quaternion QuaternionOfYaw(double yaw_rad);

/// nav_msgs/Odometry (frame map or odom; twist in child_frame_id, i.e. the body frame, per the
/// message's definition) -> the vehicle state in W. `t_s` is the mission's time of the stamp.
/// The acceleration is left zero (odometry has none; the node differences the twist instead,
/// OdometryHistory::AccelerationAt).
[[nodiscard]] Result<mission::VehicleState> VehicleStateFromOdometry(const msg::Odometry& msg, double t_s);
/// The simulator bridge's odometry (frame map, child base_link, twist in base_link).
[[nodiscard]] msg::Odometry OdometryFromVehicleState(const mission::VehicleState& state, const ::ros::Time& stamp);

/// sensor_msgs/PointCloud2 with float32 x, y, z fields, in the map frame (a registered scan, as
/// LiDAR-inertial odometry publishes it) -> a scan from `origin_W`. Non-finite points are skipped
/// (counted in `*skipped` when given); a cloud with no finite point is an error.
[[nodiscard]] Result<map::Scan> ScanFromPointCloud2(const msg::PointCloud2& msg, const Vec3d& origin_W,
                                                    float max_range_m, int* skipped = nullptr);
/// The cloud as a scan from where the vehicle was at the cloud's header stamp (`odometry`),
/// not where the latest odometry puts it: a registered cloud's rays start at the sensor when it
/// was taken. Errors: no odometry within the history's max_gap_s of the stamp, and those of
/// ScanFromPointCloud2.
[[nodiscard]] Result<map::Scan> ScanAtStamp(const msg::PointCloud2& msg, const OdometryHistory& odometry,
                                            float max_range_m, int* skipped = nullptr);
[[nodiscard]] msg::PointCloud2 PointCloud2FromScan(const map::Scan& scan, const ::ros::Time& stamp);

/// A camera's colour image (rgb8 or bgr8), depth image (32FC1 in metres or 16UC1 in millimetres,
/// the two conventions of REP 118) and CameraInfo (K) -> a frame taken from pose X_WC (optical
/// frame in W). `labels` (optional, simulation only: 32SC2, channel 0 class id, channel 1
/// instance id) become the frame's labels. Sizes must agree with CameraInfo.
[[nodiscard]] Result<perception::CameraFrame> CameraFrameFromImages(const std::string& camera, double t_s,
                                                                    const msg::Image& rgb,
                                                                    const msg::Image& depth,
                                                                    const msg::CameraInfo& info,
                                                                    const Iso3d& X_WC,
                                                                    const msg::Image* labels = nullptr);
/// One image message on its own (before its frame is complete): the encoding `kind` allows
/// ("image": rgb8/bgr8, "depth": 32FC1/16UC1, "labels": 32SC2) and data = step * height with
/// step >= width * bytes per pixel; errors name the field.
[[nodiscard]] Status CheckImageMessage(const msg::Image& img, const std::string& kind);
/// The bridge's side: a frame as rgb8, 32FC1 depth, CameraInfo and (with labels) 32SC2 labels.
struct CameraMessages {
  msg::Image rgb;
  msg::Image depth;
  msg::CameraInfo info;
  std::optional<msg::Image> labels;
};
[[nodiscard]] CameraMessages MessagesFromCameraFrame(const perception::CameraFrame& frame, const std::string& frame_id,
                                                     const ::ros::Time& stamp);

/// Pose of a camera's optical frame in W for a body pose and a mount (yaw offset about the body z
/// axis, position in the body frame): level cameras, as the project's rig and the paper's.
[[nodiscard]] Iso3d CameraPoseFromBody(const PoseYaw& X_WB, double mount_yaw_rad, const Vec3d& p_BC);

/// The detections convention (std_msgs/String with JSON; Debian has no vision_msgs):
///   {"camera": "front", "stamp": 12.5,
///    "detections": [{"category": "car", "score": 0.8, "box": [x_min, y_min, x_max, y_max],
///                    "mask": [pixel indices v*width+u, ...] (optional), "id": 17 (optional)}]}
/// `stamp` is the image's header stamp [s] (ROS time), `box` in pixels (x_max/y_max exclusive).
struct DetectionsMessage {
  std::string camera;
  double stamp_s = 0.0;
  std::vector<perception::Detection> detections;
};
[[nodiscard]] Result<DetectionsMessage> DetectionsFromJson(const std::string& text);
[[nodiscard]] std::string DetectionsToJson(const DetectionsMessage& message);

/// A setpoint as a one-point trajectory_msgs/MultiDOFJointTrajectory (frame map): transform
/// (position, yaw), velocity, acceleration, the fields a flight-controller bridge (MAVROS
/// PositionTarget, PX4 TrajectorySetpoint) takes.
[[nodiscard]] msg::MultiDOFJointTrajectory TrajectoryFromSetpoint(const mission::FlightSetpoint& setpoint,
                                                                             const ::ros::Time& stamp);
[[nodiscard]] Result<mission::FlightSetpoint> SetpointFromTrajectory(const msg::MultiDOFJointTrajectory& msg);

/// The value map's observed voxels as a PointCloud2 (frame map) with fields x, y, z, value,
/// confidence (float32).
[[nodiscard]] msg::PointCloud2 PointCloud2FromValueMap(const map::ValueMap& values, const ::ros::Time& stamp);
/// Frontier clusters (spheres coloured by value, namespace "clusters"), their prime viewpoints
/// (arrows, "viewpoints") and the tour (a line strip from the vehicle, "tour"), frame map. Each
/// array starts with a DELETEALL marker so stale markers disappear.
[[nodiscard]] msg::MarkerArray MarkersFromPlan(const std::vector<planning::FrontierCluster>& clusters,
                                                              const PoseYaw& vehicle_W, const std::vector<PoseYaw>& tour,
                                                              const ::ros::Time& stamp);

}  // namespace airhunt::ros1
