#pragma once
/// @file
/// The reasoning pathway (paper §IV): camera frames → detections and keyframes → VLM queries
/// through the dispatcher → the value map (Task 1), the object map and the verified target
/// (Task 2). It never blocks: requests are submitted and answers applied when Poll() delivers
/// them. The value map is the only thing it writes that the planning pathway reads; the
/// verified target is handed over as a value (mission state), never as shared mutable state.
///
/// INTERIM pieces until feature/perception lands (perception::CoverageKeyframeSet,
/// TaskKeyframeSet, ObjectMap, sim::SimulatedDetector, sim::SimulatedVlm): a detector that reads
/// the camera's instance image (objects of a Task-0 category with enough visible pixels within
/// range; no confusions, no hallucinations), an object map keyed by instance, the coverage and
/// task keyframe sets implemented here after §IV-A, and LabelVlm below.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/map/value_map.hpp"
#include "airhunt/map/visibility.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::mission {

/// Keyframe and detection settings. The paper leaves τ_cov and the capacities out; ours:
struct ReasoningOptions {
  /// τ_cov: a frame becomes a coverage keyframe when its overlap ratio with every kept
  /// keyframe is below this. 0.5: half of what it shows must be new.
  double coverage_overlap_max = 0.5;
  /// Task 1 fires when this many coverage keyframes are kept (then the set resets).
  int coverage_capacity = 3;
  /// ... or when the oldest kept keyframe is this old [s] (a hovering drone still gets values).
  double coverage_timeout_s = 15.0;
  /// Task 2 fires when this many task keyframes are kept.
  int task_capacity = 1;
  int top_k = 5;  ///< Task 0: K categories
  /// Pixel stride when a frame's depth image is turned into its visible-voxel set.
  int visibility_stride_px = 3;
  /// d_max of the value map's confidence (paper §IV-C) [m]. Camera keyframes see farther than
  /// the LiDAR; 30 m weights what the image shows clearly.
  double value_d_max_m = 30.0;
  /// Interim detector: visible pixels and range for a detection.
  int detector_min_pixels = 6;
  double detector_max_range_m = 35.0;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, ReasoningOptions& o);

/// Settings of the in-process simulated VLM (latencies after the paper's measured ones).
struct SimulatedVlmOptions {
  double task0_latency_s = 1.5;
  double task1_latency_s = 3.5;
  double task2_latency_s = 4.5;
  double latency_jitter_s = 0.5;   ///< uniform in [-j, +j]
  double tail_probability = 0.05;  ///< chance of a slow answer
  double tail_latency_s = 9.0;     ///< latency of a slow answer
  double value_noise = 0.08;       ///< Task 1 value noise sigma
  double task2_accuracy = 0.95;    ///< chance that Task 2 answers correctly
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, SimulatedVlmOptions& o);

/// What an image of an instance shows (category and colour): the only scene knowledge LabelVlm
/// has. Built from the scene's objects.
struct Appearance {
  int category = -1;
  std::string colour;
  std::string type;
};
[[nodiscard]] std::map<std::uint32_t, Appearance> AppearanceTable(const world::Scene& scene);

/// INTERIM simulated VLM (until sim::SimulatedVlm): non-blocking; reads only the request's
/// instruction, pixel labels and the appearance table. Task 0: the instruction's category and
/// its look-alikes. Task 1: the share of pixels showing the surfaces the instruction names,
/// plus a bonus when an object of the named category is visible, plus noise. Task 2: the
/// candidate whose pixels show the named category (and colour, when named), right with
/// probability task2_accuracy.
class LabelVlm final : public reasoning::VlmBackend {
 public:
  LabelVlm(const SimulatedVlmOptions& options, std::uint64_t seed, std::map<std::uint32_t, Appearance> appearance);
  [[nodiscard]] std::string Name() const override { return "label-vlm(interim)"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s,
                                 std::stop_token stop) override;

 private:
  double Latency(double base_s);
  SimulatedVlmOptions options_;
  Rng rng_;
  std::map<std::uint32_t, Appearance> appearance_;
};

/// What the instruction names, by keyword (category, colour, surfaces).
struct InstructionKeywords {
  int category = -1;
  std::string colour;
  std::vector<world::Label> surfaces;
};
[[nodiscard]] InstructionKeywords MatchInstruction(const std::string& instruction);

/// An object seen by the detector, fused over frames (interim object map, keyed by instance).
struct MappedObject {
  std::uint32_t id = 0;
  int category = -1;
  Vec3d p_W = Vec3d::Zero();
  int observations = 0;
  double best_range_m = 1e9;
};

/// A VLM verdict handed to the mission.
struct VerifiedTarget {
  std::uint32_t object_id = 0;
  Vec3d p_W = Vec3d::Zero();
  double t_s = 0.0;
};

/// Which frames go to the VLM.
enum class KeyframePolicy {
  kCoverage,     ///< airhunt: coverage-aware keyframes (§IV-A)
  kMostRecent,   ///< rec-task1: the most recent frames
};

struct PathwayTimings {
  std::vector<double> value_map_ms;
};

class ReasoningPathway {
 public:
  ReasoningPathway(const ReasoningOptions& options, KeyframePolicy policy, std::string instruction,
                   reasoning::VlmDispatcher* dispatcher, map::ValueMap* values);

  /// Task 0 (once, at start).
  void Start(double now_s);
  /// A new camera frame (called at the camera rate). `occupancy` gives occlusion for values.
  void OnFrame(const sim::CameraImage& image, double now_s);
  /// rec-task2: one raw frame with its candidates to Task 2, asking whether the target is
  /// visible (and the mission checks the distance). Returns false when nothing was sent.
  bool SubmitRawFrame(const sim::CameraImage& image, double now_s);
  /// Delivers answers due by now_s; applies Task 1 to the value map. Returns the answers.
  std::vector<reasoning::VlmAnswer> Poll(double now_s, const map::OccupancyMap& occupancy, const Clock* wall);

  [[nodiscard]] const std::optional<VerifiedTarget>& verified() const { return verified_; }
  [[nodiscard]] const std::map<std::uint32_t, MappedObject>& objects() const { return objects_; }
  [[nodiscard]] bool task0_done() const { return !categories_.empty(); }
  [[nodiscard]] const PathwayTimings& timings() const { return timings_; }
  /// The last Task-1 answer's keyframes with their values (naive-async acts on them).
  struct ValuedKeyframe {
    Iso3d X_WC = Iso3d::Identity();
    double value = 0.0;
    double t_s = 0.0;
  };
  [[nodiscard]] std::vector<ValuedKeyframe> TakeNewValues() { return std::exchange(new_values_, {}); }
  [[nodiscard]] int task1_sent() const { return task1_sent_; }
  [[nodiscard]] int task2_sent() const { return task2_sent_; }

 private:
  struct StoredFrame {
    std::uint64_t id = 0;
    double t_s = 0.0;
    Iso3d X_WC = Iso3d::Identity();
    sim::CameraIntrinsics intrinsics;
    map::VisibilitySet visible;
    reasoning::Image image;
    std::vector<reasoning::CandidateObject> candidates;
  };
  StoredFrame MakeFrame(const sim::CameraImage& image, bool with_visibility);
  void Detect(const sim::CameraImage& image, StoredFrame* frame);
  void SubmitTask1(double now_s);

  ReasoningOptions options_;
  KeyframePolicy policy_;
  std::string instruction_;
  reasoning::VlmDispatcher* dispatcher_;
  map::ValueMap* values_;
  std::vector<std::string> categories_;
  bool task0_pending_ = false;
  std::uint64_t next_frame_id_ = 1;
  std::vector<StoredFrame> coverage_;
  std::vector<StoredFrame> recent_;
  std::vector<StoredFrame> task_;
  std::map<std::uint64_t, std::vector<StoredFrame>> in_flight_task1_;
  std::map<std::uint64_t, std::vector<StoredFrame>> in_flight_task2_;
  std::map<std::uint32_t, MappedObject> objects_;
  std::set<std::uint32_t> rejected_;  // objects Task 2 was asked about and did not pick
  std::optional<VerifiedTarget> verified_;
  std::vector<ValuedKeyframe> new_values_;
  PathwayTimings timings_;
  int task1_sent_ = 0;
  int task2_sent_ = 0;
  double last_task1_s_ = 0.0;
};

}  // namespace airhunt::mission
