#pragma once
/// @file
/// The reasoning pathway (paper §IV): camera frames → detections (object map, task-aware
/// keyframes) and coverage-aware keyframes → VLM queries through the dispatcher → the value map
/// (Task 1) and the verified target (Task 2). It never blocks: requests are submitted and their
/// answers applied when Poll() delivers them. The value map is the only thing it writes that the
/// planning pathway reads; the verified target is handed over as a value.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/map/occupancy_map.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/perception/keyframes.hpp"
#include "airhunt/perception/object_map.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/detector.hpp"

namespace airhunt::mission {

/// Keyframes, objects and the detector. Values the paper leaves out are chosen in the
/// perception options; the mission adds:
struct ReasoningOptions {
  perception::CoverageKeyframeOptions coverage;
  perception::TaskKeyframeOptions task;
  perception::ObjectMapOptions objects;
  sim::SimulatedDetectorOptions detector;
  int top_k = 5;  ///< Task 0: K categories
  /// Pixel stride when a frame's depth image becomes its visible-voxel set V(I).
  int visibility_stride_px = 3;
  /// d_max of the value map's confidence (paper §IV-C) [m]. Camera keyframes see farther than the
  /// 10 m LiDAR; 30 m weights what the image shows clearly.
  double value_d_max_m = 30.0;
  /// At most this many Task-1 queries in flight (the dispatcher runs two workers).
  int max_task1_in_flight = 2;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ReasoningOptions& o);

/// A VLM verdict handed to the mission.
struct VerifiedTarget {
  std::int64_t object_id = 0;  ///< object-map id
  Vec3d p_W = Vec3d::Zero();
  std::uint32_t sim_instance_id = 0;  ///< what the detector saw (simulation only; for the log)
  double t_s = 0.0;
};

/// Which frames go to Task 1.
enum class KeyframePolicy {
  kCoverage,    ///< airhunt: coverage-aware keyframes (§IV-A)
  kMostRecent,  ///< rec-task1: the most recent frames, as many as the coverage capacity
};

class ReasoningPathway {
 public:
  /// `dispatcher`, `values` and `detector` must outlive the pathway.
  ReasoningPathway(const ReasoningOptions& options, KeyframePolicy policy, std::string instruction,
                   reasoning::VlmDispatcher* dispatcher, map::ValueMap* values, perception::Detector* detector);

  /// Task 0 (once; again after a failed answer).
  void Start(double now_s);
  /// A new camera frame (called at the camera rate).
  void OnFrame(const sim::CameraImage& image, double now_s);
  /// rec-task2: one raw frame and its detections to Task 2 ("is the target visible here?").
  /// Returns false when nothing was sent (no detection, a query in flight, no budget).
  bool SubmitRawFrame(const sim::CameraImage& image, double now_s);
  /// Delivers the answers due by now_s; applies Task 1 to the value map (occlusion from
  /// `occupancy`; `wall` times it) and Task 2 to the verified target. Returns the answers.
  std::vector<reasoning::VlmAnswer> Poll(double now_s, const map::OccupancyMap& occupancy, const Clock* wall);

  [[nodiscard]] const std::optional<VerifiedTarget>& verified() const { return verified_; }
  [[nodiscard]] const perception::ObjectMap& objects() const { return objects_; }
  [[nodiscard]] bool task0_done() const { return task0_done_; }
  [[nodiscard]] const std::vector<double>& value_map_ms() const { return value_map_ms_; }

  /// Task-1 results not yet taken (naive-async turns them into motions).
  struct ValuedKeyframe {
    Iso3d X_WC = Iso3d::Identity();
    double value = 0.0;
    double t_s = 0.0;
  };
  [[nodiscard]] std::vector<ValuedKeyframe> TakeNewValues() { return std::exchange(new_values_, {}); }

 private:
  void SubmitTask1(std::vector<perception::CoverageKeyframe> batch, double now_s);
  void SubmitTask2(std::vector<perception::TaskKeyframe> batch, double now_s);

  ReasoningOptions options_;
  KeyframePolicy policy_;
  std::string instruction_;
  reasoning::VlmDispatcher* dispatcher_;
  map::ValueMap* values_;
  perception::Detector* detector_;
  perception::CoverageKeyframeSet coverage_;
  perception::TaskKeyframeSet task_;
  perception::ObjectMap objects_;
  std::vector<perception::CoverageKeyframe> recent_;
  double last_recent_query_s_ = -1e9;
  std::vector<std::string> categories_;
  bool task0_pending_ = false;
  bool task0_done_ = false;
  std::uint64_t next_frame_id_ = 1;
  std::map<std::uint64_t, std::vector<perception::CoverageKeyframe>> task1_in_flight_;
  std::map<std::uint64_t, std::vector<perception::TaskKeyframe>> task2_in_flight_;
  std::optional<VerifiedTarget> verified_;
  std::vector<ValuedKeyframe> new_values_;
  std::vector<double> value_map_ms_;
};

}  // namespace airhunt::mission
