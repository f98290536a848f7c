#pragma once
/// @file
/// Active keyframe construction (paper §IV-A). Two sets collect frames between VLM queries:
///  - CoverageKeyframeSet: a frame joins only if its visible-voxel overlap ratio
///    R(I_t, I_i) = |V(I_t) ∩ V(I_i)| / |V(I_t)| (map::OverlapRatio) is below tau_cov for every
///    kept keyframe. It fires (Task 1) when it holds `capacity` keyframes, or when its oldest
///    keyframe is `timeout_s` old so that a slow drone still gets values.
///  - TaskKeyframeSet: a frame joins if one of its detections has a category among the Task-0
///    top-K. It fires (Task 2) at `capacity`, or `timeout_s` after its first keyframe so that a
///    single sighting is still verified.
/// Firing hands back the batch and resets the set (§IV-B: "the sets are reset to accumulate new
/// keyframes for the next reasoning cycle").

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/map/visibility.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"

namespace airhunt::perception {

/// The paper gives neither tau_cov nor the capacities; the values below are ours.
struct CoverageKeyframeOptions {
  /// A frame joins only if its overlap with every kept keyframe is below this. 0.5: a keyframe
  /// must show at least half of its voxels that no kept keyframe shows; consecutive frames of a
  /// drone at 2 m/s overlap ~0.9, the three cameras of one instant ~0.
  double tau_cov = 0.5;
  /// Keyframes per Task-1 query. 5: with a 50-query budget and ~10-20 Task-1 queries per episode
  /// this labels 50-100 views, and 5 small images keep the request well under 1 MB.
  int capacity = 5;
  /// Fire with what is kept once the oldest keyframe is this old [s] (drone hovering / turning
  /// slowly). 15 s is about 4 Task-1 latencies.
  double timeout_s = 15.0;
  /// Frames that show fewer voxels than this (mostly sky, unmapped space) never join.
  int min_visible_voxels = 20;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, CoverageKeyframeOptions& o);

/// A coverage-aware keyframe K_s^i = <I_i, V(I_i)>.
struct CoverageKeyframe {
  std::uint64_t id = 0;  ///< the caller's frame id
  CameraFrame frame;
  map::VisibilitySet visible;
};

/// Why a batch was handed back.
enum class FireReason { kNone = 0, kCapacity, kTimeout, kFlush };
[[nodiscard]] const char* FireReasonName(FireReason reason);

struct CoverageOffer {
  bool joined = false;
  /// Largest overlap ratio of the frame against the kept keyframes (0 when the set was empty, 1
  /// for a frame below min_visible_voxels).
  double max_overlap = 0.0;
  /// Non-empty when a Task-1 query should be sent now; the set has been reset.
  std::vector<CoverageKeyframe> batch;
  FireReason fired = FireReason::kNone;
};

class CoverageKeyframeSet {
 public:
  /// Throws std::invalid_argument when options.Validate() fails.
  explicit CoverageKeyframeSet(CoverageKeyframeOptions options = {});

  /// Offers a frame with its visible-voxel set. The timeout is checked at frame.t_s after the
  /// join test, so a frame that joins can be part of the batch it triggers.
  CoverageOffer Offer(std::uint64_t id, const CameraFrame& frame, map::VisibilitySet visible);
  /// The batch when the timeout has passed at now_s (then the set is reset), else empty.
  std::vector<CoverageKeyframe> CheckTimeout(double now_s);
  /// Hands back whatever is kept and resets (e.g. at the end of a mission phase).
  std::vector<CoverageKeyframe> Flush();
  void Reset();

  [[nodiscard]] std::size_t size() const { return kept_.size(); }
  [[nodiscard]] const std::vector<CoverageKeyframe>& keyframes() const { return kept_; }
  [[nodiscard]] const CoverageKeyframeOptions& options() const { return options_; }

 private:
  CoverageKeyframeOptions options_;
  std::vector<CoverageKeyframe> kept_;
};

struct TaskKeyframeOptions {
  /// Keyframes per Task-2 query. 3: verification needs a few views, not many; the paper does not
  /// give a value.
  int capacity = 3;
  /// Fire with what is kept this long after the first keyframe joined [s]; one sighting of the
  /// target should be verified within a Task-2 latency or two.
  double timeout_s = 6.0;
  /// Detections below this score do not make a frame task-aware.
  double min_score = 0.3;
  /// When a new frame shows exactly the same relevant objects (by object id) as a kept keyframe,
  /// it replaces that keyframe if its summed score is higher instead of taking a new slot, so
  /// ten consecutive frames of one object do not fill the set with near-duplicates.
  bool replace_same_objects = true;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, TaskKeyframeOptions& o);

/// A task-aware keyframe K_e^j = <I_j, O(I_j)>: the frame and its relevant detections.
struct TaskKeyframe {
  std::uint64_t id = 0;
  CameraFrame frame;
  std::vector<Detection> detections;      ///< detections of a top-K category with score >= min_score
  std::vector<std::int64_t> object_ids;   ///< object-map id of each detection (parallel, never 0)
};

struct TaskOffer {
  bool joined = false;     ///< taken as a new keyframe or as a better view of a kept one
  bool replaced = false;   ///< joined by replacing a kept keyframe that showed the same objects
  std::vector<TaskKeyframe> batch;  ///< non-empty when a Task-2 query should be sent now
  FireReason fired = FireReason::kNone;
};

class TaskKeyframeSet {
 public:
  /// Throws std::invalid_argument when options.Validate() fails.
  explicit TaskKeyframeSet(TaskKeyframeOptions options = {});

  /// The Task-0 answer. Until it is set no frame joins. Names are compared exactly.
  void SetTargetCategories(std::vector<std::string> categories);
  [[nodiscard]] const std::vector<std::string>& target_categories() const { return categories_; }

  /// Offers a frame with its detections and their object-map ids (ObjectMap::Integrate's
  /// object_ids, parallel to `detections`; id 0 = not in the map, such detections are ignored).
  /// Throws std::invalid_argument when the spans' sizes differ.
  TaskOffer Offer(std::uint64_t id, const CameraFrame& frame, std::span<const Detection> detections,
                  std::span<const std::int64_t> object_ids);
  std::vector<TaskKeyframe> CheckTimeout(double now_s);
  std::vector<TaskKeyframe> Flush();
  void Reset();

  [[nodiscard]] std::size_t size() const { return kept_.size(); }
  [[nodiscard]] const std::vector<TaskKeyframe>& keyframes() const { return kept_; }
  [[nodiscard]] const TaskKeyframeOptions& options() const { return options_; }

 private:
  TaskKeyframeOptions options_;
  std::vector<std::string> categories_;
  std::vector<TaskKeyframe> kept_;
  double first_join_s_ = 0.0;
};

}  // namespace airhunt::perception
