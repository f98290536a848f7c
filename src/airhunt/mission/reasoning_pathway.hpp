#pragma once
/// @file
/// The reasoning pathway (paper §IV): camera frames → detections (object map, task-aware
/// keyframes) and coverage-aware keyframes → VLM queries through the dispatcher → the value map
/// (Task 1) and the verified target (Task 2). It never blocks: requests are submitted and their
/// answers applied when Poll() delivers them. The value map is the only thing it writes that the
/// planning pathway reads; the verified target is handed over as a value.

#include <cstdint>
#include <functional>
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
#include "airhunt/mission/pathway_outputs.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/perception/keyframes.hpp"
#include "airhunt/perception/object_map.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/perception/camera_frame.hpp"

namespace airhunt::mission {

/// Fields a caller adds to a section of the mission's config (the simulator harness adds its
/// detector and VLM), visited at a fixed place so the YAML layout stays one section.
using ExtraFields = std::function<void(FieldVisitor&)>;

/// Keyframes, objects and the detector. Values the paper leaves out are chosen in the
/// perception options; the mission adds:
struct ReasoningOptions {
  perception::CoverageKeyframeOptions coverage;
  perception::TaskKeyframeOptions task;
  perception::ObjectMapOptions objects;
  /// Task 0: K categories (the paper leaves K out). 3: the target and its look-alikes, the
  /// detector's synonyms. With 5 the list reached context objects (a bench for "the scooter on
  /// the pavement") whose every sighting made a task-aware keyframe: 9 of 40 Task-2 queries of a
  /// paper-suite episode (downtown-00) asked about benches, and the budget ran out at 432 s.
  int top_k = 3;
  /// Pixel stride when a frame's depth image becomes its visible-voxel set V(I).
  int visibility_stride_px = 3;
  /// d_max of the value map's confidence (paper §IV-C) [m]. Camera keyframes see farther than the
  /// 10 m LiDAR; 20 m weights what the image shows clearly, and the update's cost grows with d^3
  /// (30 m measured 33 ms per keyframe, 20 m about a third of it).
  double value_d_max_m = 20.0;
  /// At most this many Task-1 queries in flight (the dispatcher runs two workers).
  int max_task1_in_flight = 2;
  /// Query pacing: the paper's budget is 50 queries per episode (§VI) and a 600 s episode must
  /// not spend it in the first minute (a 360° turn makes every frame a new keyframe). A batch
  /// that fires sooner waits, replaced by any newer batch, until the interval has passed.
  double min_task1_interval_s = 10.0;
  double min_task2_interval_s = 4.0;
  /// A Task-2 batch with no detection of the instruction's own category (only look-alikes: a
  /// bicycle when the scooter is wanted) waits at least this long after the previous Task-2 query,
  /// replaced by any newer batch meanwhile; the detector names the target correctly in most
  /// frames, so look-alike-only batches are seldom the target and were half of the queries
  /// (downtown-00: 20 of 40). Ours; 0 = treat them like any batch.
  double secondary_task2_interval_s = 15.0;
  /// Confirmation on arrival (see ReasoningPathway::RequestConfirmation): how long to wait for a
  /// frame in which the detector finds the verified object before keeping it unconfirmed [s].
  /// 6 s is 12 frames of each camera at 2 Hz while the drone holds its pose beside the object.
  double confirm_view_timeout_s = 6.0;
  /// From the verification until the confirmation: frames in which the verified object's
  /// estimated position lies well inside the image, unoccluded (the depth there reaches it) and
  /// within clear_view_max_distance_m, but the detector finds nothing of its category near it.
  /// This many such clear views in a row (a detection resets the count) reject it: a detector
  /// false positive is never seen again, and was otherwise kept as verified when no close frame
  /// could be had (measured: a one-off detection on the forest floor ended a paper-suite episode
  /// as wrong_object). 0 = never. 6: the detector finds an object this near with p ≥ 0.7 even
  /// half occluded, so six misses in a row (p ≤ 0.3^6 ≈ 0.07 %) are no accident.
  /// 12 m: a 0.5 m object still covers ~100 px of the 640 px reference camera (full_pixels 60).
  int clear_views_to_reject = 6;
  double clear_view_max_distance_m = 20.0;
  /// Task 2 asks about an object again only when it is seen clearly better than at any earlier
  /// query: its box at least this many times the largest box it was asked about with. Without
  /// this the task-aware keyframes offer the same parked cars every few seconds and the 50-query
  /// budget goes on answers already given (measured: 31 of 50 queries on one episode, all "none").
  /// 2: twice the pixels, about 0.7 times the distance.
  double rejudge_area_factor = 2.0;
  /// An object goes to Task 2 only once this many distinct camera frames have detected it
  /// (multi-view consistency, as object maps in the field require before acting on a detection).
  /// The open-vocabulary detector's one-off false positives — a box of a requested category on
  /// empty ground — are never seen again, and were most Task-2 queries of the failed episodes
  /// (measured, paper suite downtown-06 with a 10 m exploration ceiling: 25 of 33, all "none").
  /// A real object in view is detected in consecutive frames (2 Hz per camera), so waiting for a
  /// second frame costs about half a second. 1 = every detection may go (the paper's pipeline).
  int task2_min_views = 1;
  /// An object one of whose detections scored above this goes to Task 2 after its first view,
  /// whatever task2_min_views says: a confident detection is worth a query at once (a far single
  /// sighting of the target is not lost), an unsure one waits for a second frame. An
  /// open-vocabulary detector's false positives score low (Grounding DINO's box threshold is
  /// 0.35); 1 = never (scores are at most 1), so task2_min_views holds for every object.
  double task2_single_view_score = 1.0;
  /// Task 1 never takes the last this-many queries of the budget: they stay for Task 2 and the
  /// confirmation (a search that found its target but cannot ask about it is lost). 8: two
  /// verifications with a confirmation each, twice over.
  int task2_reserve_queries = 8;
  /// Task 1 spreads the rest of its share over the time left (SetQueryHorizon): at least
  /// (time left) / (queries left - reserve) between Task-1 queries, never less than
  /// min_task1_interval_s. At a fixed 10 s a 600 s episode would need 60 Task-1 queries of 50.
  bool pace_task1_to_horizon = true;
  /// Fallback when the VLM fails (issue 23), ours: after this many failed Task-0 answers in a
  /// row the search goes on with the instruction's own words as the detector's categories
  /// (InstructionCategories), and while this many answers in a row have failed the methods
  /// that hover while a query is pending keep flying (the search goes on on geometry, frontier
  /// exploration). 0 = never (Task 0 is asked again until the budget is gone). The simulated VLM
  /// does not fail, so this changes nothing there.
  int vlm_failures_to_fall_back = 3;
  [[nodiscard]] std::string Validate() const;
};

/// The instruction's own words as detector categories, for when Task 0 cannot be had: the head
/// of its first noun phrase (the words before the first preposition, without an opening verb
/// or article) as its last two words in snake_case ("picnic_table") and its last word
/// ("table"), then every other pair of adjacent words and every word, lower-case, without
/// function words. A heuristic: an open-vocabulary detector finds nothing for the words that
/// name no object.
[[nodiscard]] std::vector<std::string> InstructionCategories(const std::string& instruction);
/// `after_objects` visits the fields a caller adds to the section (the harness: `detector`).
void VisitFields(FieldVisitor& v, ReasoningOptions& o, const ExtraFields& after_objects);
inline void VisitFields(FieldVisitor& v, ReasoningOptions& o) { VisitFields(v, o, {}); }

/// A VLM verdict handed to the mission.
struct VerifiedTarget {
  std::int64_t object_id = 0;  ///< object-map id
  Vec3d p_W = Vec3d::Zero();
  /// The detector's id of the detection Task 2 picked (Detection::detection_id; 0 = none): a
  /// caller that knows where the detector's detections came from (the simulator harness's ground
  /// truth) can tie the verdict to it. The pathway never reads it.
  std::uint64_t detection_id = 0;
  double t_s = 0.0;
};

class ReasoningPathway {
 public:
  /// `dispatcher`, `values` and `detector` must outlive the pathway.
  ReasoningPathway(const ReasoningOptions& options, KeyframePolicy policy, std::string instruction,
                   reasoning::VlmDispatcher* dispatcher, map::ValueMap* values, perception::Detector* detector);

  /// The time by which the episode ends (its limit) [s], for Task-1 pacing; none = no pacing.
  void SetQueryHorizon(double end_s) { horizon_s_ = end_s; }

  /// Task 0 (once; again after a failed answer).
  void Start(double now_s);
  /// A new camera frame (called at the camera rate).
  void OnFrame(const perception::CameraFrame& frame, double now_s);
  /// rec-task2: one raw frame and its detections to Task 2 ("is the target visible here, within
  /// `within_m` of the camera?"; 0 = at any distance). Returns false when nothing was sent (no
  /// detection, a query in flight, no budget).
  bool SubmitRawFrame(const perception::CameraFrame& frame, double now_s, double within_m = 0.0);
  /// Delivers the answers due by now_s; applies Task 1 to the value map (occlusion from
  /// `occupancy`; `wall` times it) and Task 2 to the verified target. Returns the answers.
  std::vector<reasoning::VlmAnswer> Poll(double now_s, const map::OccupancyMap& occupancy, const Clock* wall);

  [[nodiscard]] const std::optional<VerifiedTarget>& verified() const { return verified_; }

  /// Confirmation on arrival, our addition to the paper's pipeline (the paper stops at the first
  /// "found"): the mission calls this when the drone holds at the viewpoint beside the verified
  /// object. The next frame whose detections include that object goes to Task 2 alone (a close
  /// view, counted against the query budget). "Found, this object" confirms it; "none" rejects
  /// it (never verified again: its detections are left out of every later Task-2 request) and
  /// clears the verified target, so the mission resumes the search; "found, another object"
  /// rejects it and verifies the other one. No query left, or no frame showing it within
  /// confirm_view_timeout_s: it stays verified (the paper's behaviour).
  void RequestConfirmation(double now_s);
  [[nodiscard]] Confirmation confirmation() const { return confirmation_; }
  /// kConfirmed because no close frame showed the object within confirm_view_timeout_s (kept as
  /// verified: not seeing it from a poor viewpoint is no evidence against it).
  [[nodiscard]] bool confirmed_without_view() const { return confirmed_without_view_; }
  /// Object-map ids the confirmation rejected, in order.
  [[nodiscard]] const std::vector<std::int64_t>& rejected() const { return rejected_; }
  [[nodiscard]] const perception::ObjectMap& objects() const { return objects_; }
  [[nodiscard]] bool task0_done() const { return task0_done_; }
  /// Set when Task 0 failed vlm_failures_to_fall_back times in a row and the instruction's own
  /// words became the categories (the time of the fallback).
  [[nodiscard]] std::optional<double> task0_fallback_s() const { return task0_fallback_s_; }
  /// The categories the detector looks for (Task 0's answer or the fallback's words).
  [[nodiscard]] const std::vector<std::string>& categories() const { return categories_; }
  /// The last vlm_failures_to_fall_back answers (of any task) all failed: the VLM is down for now.
  [[nodiscard]] bool vlm_failing() const {
    return options_.vlm_failures_to_fall_back > 0 &&
           dispatcher_->consecutive_failures() >= options_.vlm_failures_to_fall_back;
  }
  [[nodiscard]] const std::vector<double>& value_map_ms() const { return value_map_ms_; }

  /// Task-1 results not yet taken (naive-async turns them into motions).
  using ValuedKeyframe = mission::ValuedKeyframe;
  [[nodiscard]] std::vector<ValuedKeyframe> TakeNewValues() { return std::exchange(new_values_, {}); }

 private:
  void SubmitTask1(std::vector<perception::CoverageKeyframe> batch, double now_s);
  /// `skip_judged`: leave out what was already asked about (DropJudged); rec-task2's raw frames
  /// are sent as they are.
  void SubmitTask2(std::vector<perception::TaskKeyframe> batch, double now_s, bool skip_judged = true,
                   double within_m = 0.0);
  [[nodiscard]] bool IsRejected(std::int64_t object_id) const;
  /// Drops detections of rejected objects (and keyframes left without any).
  void DropRejected(std::vector<perception::TaskKeyframe>* batch) const;
  void OfferConfirmationFrame(std::uint64_t id, const perception::CameraFrame& frame,
                              const std::vector<perception::Detection>& detections,
                              const std::vector<std::int64_t>& object_ids, double now_s);
  void SubmitConfirmation(perception::TaskKeyframe keyframe, double now_s);
  // The detection's map object is the verified one, or one of its category at its place.
  [[nodiscard]] bool ShowsVerified(std::int64_t object_id) const;
  // Until the confirmation: counts frames in a row that clearly show where the verified object
  // should be without its detection, and rejects it after clear_views_to_reject of them.
  void CountClearMiss(const perception::CameraFrame& frame, const std::vector<perception::Detection>& detections,
                      const std::vector<std::int64_t>& object_ids, double now_s);
  void RejectVerified(double now_s);
  /// Keeps the keyframes that show an object not yet asked about, or seen clearly better than at
  /// its last query, and records the boxes of what is sent.
  void DropJudged(std::vector<perception::TaskKeyframe>* batch);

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
  std::vector<perception::CoverageKeyframe> waiting_task1_;
  std::vector<perception::TaskKeyframe> waiting_task2_;
  double last_task1_s_ = -1e9;
  std::optional<double> horizon_s_;
  double last_task2_s_ = -1e9;
  double last_recent_query_s_ = -1e9;
  std::vector<std::string> categories_;
  bool task0_pending_ = false;
  bool task0_done_ = false;
  int task0_failures_ = 0;  // failed Task-0 answers in a row
  std::optional<double> task0_fallback_s_;
  std::uint64_t next_frame_id_ = 1;
  std::map<std::uint64_t, std::vector<perception::CoverageKeyframe>> task1_in_flight_;
  std::map<std::uint64_t, std::vector<perception::TaskKeyframe>> task2_in_flight_;
  std::optional<VerifiedTarget> verified_;
  Confirmation confirmation_ = Confirmation::kNone;
  bool confirmed_without_view_ = false;
  double confirm_since_s_ = 0.0;
  int confirm_clear_misses_ = 0;  // clear views in a row of the verified object without its detection
  std::uint64_t confirm_ticket_ = 0;
  std::map<std::int64_t, std::uint64_t> confirm_detection_ids_;  // object id -> detection id (log)
  std::vector<std::int64_t> rejected_;
  std::map<std::int64_t, double> judged_area_px_;  // object id -> largest box area Task 2 was asked with
  std::vector<ValuedKeyframe> new_values_;
  std::vector<double> value_map_ms_;
};

}  // namespace airhunt::mission
