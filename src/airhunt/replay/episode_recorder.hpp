#pragma once
/// @file
/// Records a running episode into a replay file (README.md in this folder): a
/// harness::EpisodeObserver that decimates what the runner reports and writes it with
/// ReplayWriter. Pass it as RunHooks::observer.
///
/// A write error (disk full, a removed directory) stops the recording: status() keeps the
/// first error, the records written before it stay readable (the file reads as truncated), and
/// the episode itself goes on undisturbed.

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/harness/episode_observer.hpp"
#include "airhunt/reasoning/vlm_types.hpp"
#include "airhunt/replay/frame.hpp"
#include "airhunt/replay/value_delta.hpp"
#include "airhunt/replay/world_record.hpp"
#include "airhunt/replay/writer.hpp"

namespace airhunt::replay {

/// What is kept and how often. The rates are ours (the paper has no replay): they keep a 300 s
/// episode at a few MB while the viewer still shows smooth motion.
struct RecorderOptions {
  double pose_rate_hz = 10.0;           ///< pose samples per second (the runner reports 100 Hz)
  /// A complete value snapshot at least this often (the others are deltas): bounds how far a
  /// reader must go back, and repairs a reader that skipped a record.
  double full_values_period_s = 60.0;
  /// Value snapshots: 2 x 2 x 2 map voxels per replay voxel (0.8 m at the default 0.4 m map) and
  /// a dead band of 4/255: a 200 s demo episode measured 9.0 MB at full resolution, mostly
  /// value deltas of ~190 k voxels per Task-1 answer.
  ValueDeltaOptions values{2, 4};
  double clusters_period_s = 1.0;       ///< frontier cluster sets at most this often (and with every tour)
  double detection_period_s = 1.0;      ///< per camera: detections of one frame at most this often
  double object_period_s = 1.0;         ///< per object: a record at most this often, unless its status changes
  /// Images of VLM requests kept (each distinct image once, the first ones). 200: a 50-query
  /// episode sends about 4 images per query (Task-1 batches of up to 5, Task 2 up to 3), ~4 kB
  /// each as JPEG.
  int max_frames = 200;
  /// At least this long between VLM requests whose images are kept (0: every request).
  double min_frame_interval_s = 0.0;
  /// Camera images remembered (camera name and pose, not pixels) to tell where a request's image
  /// came from: 3 cameras at 2 Hz for 10 minutes; a batch is never older than its keyframe set's
  /// timeout (15 s by default).
  int image_history = 3600;
  bool record_world = true;             ///< the `world` record (the world's geometry)
  WorldRecordOptions world;
  FrameOptions frame;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, RecorderOptions& o);

class EpisodeRecorder final : public harness::EpisodeObserver {
 public:
  /// The file is created at OnStart. `metadata` goes into the header (suite, run id, ...).
  /// Throws std::invalid_argument when options.Validate() fails.
  EpisodeRecorder(std::string path, const RecorderOptions& options = {},
                  nlohmann::json metadata = nlohmann::json::object());
  ~EpisodeRecorder() override;
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  void OnStart(const harness::EpisodeStartInfo& info) override;
  void OnPose(double t_s, const PoseYaw& pose_W, const Vec3d& velocity_W) override;
  void OnTour(const mission::TourInfo& tour) override;
  void OnClusters(double t_s, std::span<const planning::FrontierCluster> clusters) override;
  void OnValueMap(double t_s, const map::ValueMap& values) override;
  void OnDetections(const perception::CameraFrame& frame, std::span<const perception::Detection> detections,
                    std::span<const std::uint32_t> instance_ids) override;
  void OnObjects(double t_s, const perception::ObjectMap& objects, std::optional<std::int64_t> verified) override;
  void OnVlmQuery(const reasoning::QueryLogRecord& record) override;
  void OnTransition(double t_s, std::string_view from, std::string_view to, std::string_view reason) override;
  void OnCameraImage(double t_s, const perception::CameraFrame& frame) override;
  /// Thread-safe (a blocking back end calls it on a worker thread): only copies the images to
  /// keep; they are encoded and written by the next callback on the executor's thread.
  void OnVlmRequest(double send_time_s, const reasoning::VlmRequest& request) override;
  void OnEnd(const harness::EpisodeResult& result) override;

  /// Ok, or the first error (recording stopped there).
  [[nodiscard]] const Status& status() const { return status_; }
  /// True once the end record was written.
  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] std::size_t records_written() const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void Fail(Status s);
  template <class R>
  void Put(const R& record);
  void FlushClusters();
  /// Writes the queued request images (executor thread).
  void DrainFrames();

  std::string path_;
  RecorderOptions options_;
  nlohmann::json metadata_;
  std::optional<ReplayWriter> writer_;
  Status status_;
  bool finished_ = false;
  std::size_t records_at_failure_ = 0;

  double next_pose_s_ = 0.0;
  std::optional<PoseSample> last_pose_;
  bool last_pose_written_ = false;
  std::unique_ptr<ValueDeltaTracker> values_;
  double last_full_values_s_ = -1e300;
  std::optional<ClusterRecord> pending_clusters_;
  double last_clusters_s_ = -1e300;
  std::map<std::string, double> last_detection_s_;  // per camera
  struct ObjectState {
    int observations = 0;
    std::string status;
    double t_s = -1e300;
  };
  std::map<std::int64_t, ObjectState> objects_;
  std::set<std::int64_t> rejected_;
  // Request images: key (image time in ms, hash of its pixels) -> where it was taken.
  using ImageKey = std::pair<std::int64_t, std::uint64_t>;
  struct ImageInfo {
    std::string camera;
    PoseYaw camera_pose;
  };
  std::map<ImageKey, ImageInfo> images_;
  std::deque<ImageKey> image_order_;  // oldest first, for the history bound
  struct PendingFrame {
    ImageKey key;
    double send_time_s = 0.0;
    double taken_s = 0.0;
    reasoning::Image image;
    std::string note;
  };
  std::mutex pending_mutex_;  // guards pending_, framed_, frames_, last_frame_s_
  std::vector<PendingFrame> pending_;
  std::atomic<bool> has_pending_{false};
  std::set<ImageKey> framed_;  // images kept or queued
  int frames_ = 0;
  double last_frame_s_ = -1e300;
};

}  // namespace airhunt::replay
