#pragma once
/// @file
/// The records of an episode replay log (format in src/airhunt/replay/README.md): plain structs,
/// one per kind of event, and ReplayLog, everything a reader got back from one file. Times are
/// episode seconds (the mission's clock); positions are world frame W, metres.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/geometry.hpp"

namespace airhunt::reasoning {
struct QueryLogRecord;
}  // namespace airhunt::reasoning

namespace airhunt::replay {

/// Version of the on-disk format; a reader refuses files with a newer major version.
/// 2: adds the `world` record (the world's geometry inside the file; version-1 readers reject
/// it as an unknown type). Files of version 1 are still read.
inline constexpr int kFormatVersion = 2;

/// First record of every file: what episode this is and how to regenerate its world.
struct ReplayHeader {
  int format_version = kFormatVersion;  ///< written by the writer (always kFormatVersion)
  std::string airhunt_version;          ///< "0.1.0+<git sha>"; the writer fills it when empty
  std::string world_family;             ///< generator family; "" when the world is not generated
  std::uint64_t world_seed = 0;
  double world_size_m = 0.0;            ///< generator size_m (0 = the family default)
  std::string instruction;
  std::string method;                   ///< "airhunt", "geometric", ...
  std::uint32_t target_instance_id = 0; ///< ground-truth target (scene instance id)
  std::string target_description;       ///< "red sedan car on road"
  Aabb target_box;                      ///< ground-truth target bounds
  PoseYaw start_pose;
  std::string config_hash;              ///< HashOptions of the effective config (hex)
  double value_resolution_m = 0.4;      ///< voxel edge of the value snapshots
  nlohmann::json metadata = nlohmann::json::object();  ///< free-form extras (run seed, suite, ...)
};

/// One solid of the world as the viewer and the figures draw it.
struct WorldPrimitive {
  enum class Kind {
    kBox,     ///< building, fence, lamp post, ...: a yawed box standing at base_W
    kTree,    ///< a tree: trunk and crown, radius 0.5 * size_m.x(), height size_m.z()
    kObject,  ///< a target-category object (catalogue): a yawed box
  };
  Kind kind = Kind::kBox;
  Vec3d base_W = Vec3d::Zero();   ///< centre of the bottom face
  Vec3d size_m = Vec3d::Zero();   ///< length (along yaw), width, height
  double yaw_rad = 0.0;
  std::array<std::uint8_t, 3> rgb{0, 0, 0};      ///< side colour
  std::array<std::uint8_t, 3> top_rgb{0, 0, 0};  ///< top colour (a building's roof)
  std::uint16_t label = 0;        ///< world::Label (semantic class or object category)
  std::uint32_t instance_id = 0;  ///< scene instance id

  friend bool operator==(const WorldPrimitive&, const WorldPrimitive&) = default;
};

/// The world's geometry, recorded so that a replay needs no world generator: the ground's
/// semantic classes as a raster (the ground is the plane z = 0) and every structure as a
/// primitive.
struct WorldRecord {
  double size_x_m = 0.0;
  double size_y_m = 0.0;
  double cell_m = 1.0;            ///< ground raster cell edge
  int nx = 0;                     ///< cells along +x
  int ny = 0;                     ///< cells along +y
  Vec2d min_xy = Vec2d::Zero();   ///< corner of cell (0, 0)
  std::vector<std::uint16_t> ground_labels;  ///< ny rows of nx (row 0 at min y); 0 = unknown
  /// Colour of each ground label that occurs (label, rgb).
  std::vector<std::pair<std::uint16_t, std::array<std::uint8_t, 3>>> palette;
  std::vector<WorldPrimitive> primitives;

  [[nodiscard]] std::array<std::uint8_t, 3> GroundColour(std::uint16_t label) const;
};

/// One sample of the drone's state (the writer's caller decimates, e.g. to 10 Hz).
struct PoseSample {
  double t_s = 0.0;
  PoseYaw pose;
  Vec3d velocity_W = Vec3d::Zero();
};

/// A planned global tour: the drone's position first, then the viewpoints in visiting order.
struct TourRecord {
  double t_s = 0.0;
  std::vector<PoseYaw> waypoints;
  std::vector<int> cluster_ids;  ///< cluster of each waypoint after the first ("" when unknown)
  double cost_s = 0.0;           ///< tour cost as the planner scored it
  std::string strategy;          ///< "sgcp", "value-greedy", ...
};

/// One frontier cluster.
struct FrontierCluster {
  int id = 0;
  Vec3d centroid_W = Vec3d::Zero();
  double value = 0.0;   ///< mean semantic value of its voxels, [0, 1]
  int voxel_count = 0;
  std::optional<PoseYaw> viewpoint;  ///< its prime viewpoint, when one was found
};

/// All frontier clusters at one time (the full set, not a change list).
struct ClusterRecord {
  double t_s = 0.0;
  std::vector<FrontierCluster> clusters;
};

/// One value-map voxel, quantised: value and confidence in [0, 1] mapped to 0..255.
struct ValueVoxelSample {
  std::int32_t x = 0, y = 0, z = 0;  ///< voxel key (map/voxel_key.hpp) at the snapshot resolution
  std::uint8_t value_q = 0;
  std::uint8_t confidence_q = 0;     ///< 0 = never observed (removes the voxel in a delta)

  friend bool operator==(const ValueVoxelSample&, const ValueVoxelSample&) = default;
};

/// Value-map voxels at one time. `full`: the complete observed map; otherwise only the voxels
/// whose quantised channels changed since the previous snapshot (apply in order).
struct ValueSnapshot {
  double t_s = 0.0;
  double resolution_m = 0.4;
  bool full = false;
  std::vector<ValueVoxelSample> voxels;
};

/// One detector output (perception).
struct DetectionRecord {
  double t_s = 0.0;
  std::string camera;              ///< "front", "left", "right"
  std::string category;            ///< detector label ("car")
  double score = 0.0;
  Vec3d p_W = Vec3d::Zero();       ///< back-projected centre
  std::array<int, 4> box_px{0, 0, 0, 0};  ///< u0, v0, u1, v1 in the camera image
  std::uint32_t instance_id = 0;   ///< ground truth, simulator only (0 = unknown)
};

/// One entry of the 3D object map at a time (written when it changes).
struct ObjectRecord {
  double t_s = 0.0;
  int object_id = 0;
  std::string category;
  Vec3d p_W = Vec3d::Zero();
  Vec3d size_m = Vec3d::Zero();
  double confidence = 0.0;
  int observations = 0;
  std::string status;  ///< "candidate", "verified", "rejected"
};

/// One VLM query: when it was sent and answered, and what came back.
struct VlmQueryRecord {
  double send_time_s = 0.0;
  double receive_time_s = 0.0;
  std::string task;    ///< "task0", "task1", "task2"
  std::string status;  ///< "ok", "timeout", ...
  nlohmann::json detail = nlohmann::json::object();  ///< reasoning::ToJson(QueryLogRecord)
};

/// The replay record of a dispatcher log entry.
[[nodiscard]] VlmQueryRecord FromQueryLog(const reasoning::QueryLogRecord& record);

/// A mission state-machine transition.
struct StateTransition {
  double t_s = 0.0;
  std::string from;
  std::string to;
  std::string reason;
};

/// A camera frame kept at a keyframe, as encoded image bytes. Frames of a VLM batch carry the
/// query's send time in t_s (so frame records stay in time order) and the image's own time in
/// taken_t_s.
struct FrameRecord {
  double t_s = 0.0;
  std::optional<double> taken_t_s;  ///< when the image was taken, if not t_s (`taken_t`, optional)
  std::string camera;
  PoseYaw camera_pose;          ///< camera centre and heading of its optical axis
  int width = 0;
  int height = 0;
  std::string format = "jpeg";  ///< "jpeg" or "png"
  std::vector<std::uint8_t> bytes;
  std::string note;             ///< why it was kept ("coverage keyframe 3")
};

/// Last record of a complete file: how the episode ended.
struct EpisodeEnd {
  double t_s = 0.0;
  std::string outcome;  ///< "success", "collision", "timeout", ...
  nlohmann::json metrics = nlohmann::json::object();
};

/// Everything read from one replay file, each kind in file order.
struct ReplayLog {
  ReplayHeader header;
  std::optional<WorldRecord> world;  ///< from the `world` record (format 2), when the file has one
  std::vector<PoseSample> poses;
  std::vector<TourRecord> tours;
  std::vector<ClusterRecord> clusters;
  std::vector<ValueSnapshot> values;
  std::vector<DetectionRecord> detections;
  std::vector<ObjectRecord> objects;
  std::vector<VlmQueryRecord> vlm_queries;
  std::vector<StateTransition> transitions;
  std::vector<FrameRecord> frames;
  std::optional<EpisodeEnd> end;
  /// False when the file stopped before its end record (a killed run), read with allow_truncated.
  bool complete = false;
  std::string truncation;  ///< where and why reading stopped, when !complete
  std::size_t record_count = 0;

  /// The latest pose at or before t_s (the first one before the first sample); nullopt when empty.
  [[nodiscard]] std::optional<PoseSample> PoseAt(double t_s) const;
  /// Latest quantised value of every voxel after applying the snapshots with t_s <= t_s.
  [[nodiscard]] std::vector<ValueVoxelSample> ValuesAt(double t_s) const;
  /// Time of the last record with a time stamp (0 when none).
  [[nodiscard]] double Duration() const;
};

}  // namespace airhunt::replay
