#pragma once
/// @file
/// A simulated vision-language model (reasoning::VlmBackend, non-blocking): Answer() returns at
/// once with receive_time_s = send time + a drawn latency and a raw JSON reply in the
/// answer_parser schema, so the dispatcher treats it exactly like a real model.
///
/// What it may know: the instruction text, and for each request image only what the image
/// shows — its per-pixel class and instance labels, and for an instance seen in the image its
/// appearance (category, colour, type) from an AppearanceTable. It never sees positions, the
/// episode's target id, or anything outside the request.
///
///  - Task 0: the instruction's category, then its catalogue look-alikes, then the affinity
///    table's related categories, truncated to K.
///  - Task 1: per keyframe, v = surface term + object term + noise, clamped to [0, 1], then the
///    query's images are ranked against each other and the answers spread
///    (SimulatedVlmOptions::comparative_weight):
///    the surface term is the affinity of the target category with each surface class weighted by
///    that class's share of the labelled non-sky pixels (surfaces the instruction names count at
///    `named_surface_affinity`, the others are scaled by `unnamed_surface_factor`; with
///    `named_surface_presence_share` a small share of a named surface is noticed); the object
///    term adds `related_object_bonus` x affinity for related objects in view, and an instance
///    of the target category in view lifts v to at least `target_in_view_value`.
///  - Task 2: every candidate is judged by what its box shows (the instance with the most pixels
///    in the box): a match (category, the attributes named and, when the instruction names
///    surroundings, standing on one of them), a near-miss (right category, wrong colour/type or
///    surroundings), a look-alike (a catalogue or surface look-alike), or other.
///    A present match is picked with a probability rising with its apparent size; a near-miss or
///    look-alike fools it only if that instance is confusable (drawn once per episode per
///    instance), and then less often the better it is seen; otherwise the answer is "none", with
///    a small false-positive rate. A request with a distance limit (within_m) is answered "found"
///    only for a pick the model judges that close from its apparent size.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/reasoning/vlm_backend.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::sim {

/// How an object instance looks in an image (what a person could tell from the pixels).
struct Appearance {
  std::string category;  ///< catalogue name
  std::string colour;
  std::string type;      ///< "" when the category has no types
  /// What it stands or floats on (visible around it in the image); kUnknown = not judged.
  world::SurfaceClass surface = world::SurfaceClass::kUnknown;
};

/// Appearance per instance id (instances absent from it look like their class label only).
using AppearanceTable = std::map<std::uint32_t, Appearance>;

/// The appearance of every object of a scene, by instance id.
[[nodiscard]] AppearanceTable BuildAppearanceTable(const world::Scene& scene);

/// Written affinity between target categories and their surroundings (data/affinity/affinity.yaml):
/// how likely an image of a surface class, or one showing an object category, is to contain the
/// target. Every catalogue category has an entry.
struct AffinityTable {
  double default_surface_affinity = 0.05;
  /// surface[category][surface class] in [0, 1].
  std::vector<std::vector<double>> surface;
  /// related[category] = (other category name, affinity in [0, 1]), most related first.
  std::vector<std::vector<std::pair<std::string, double>>> related;

  [[nodiscard]] double SurfaceAffinity(int category, world::SurfaceClass surface_class) const;
};

/// Parses the YAML text; errors (kParseError / kInvalidArgument) name the source, the line and
/// the bad key or value, and a catalogue category without an entry is an error.
[[nodiscard]] Result<AffinityTable> ParseAffinityTable(const std::string& yaml_text, const std::string& source_name);
[[nodiscard]] Result<AffinityTable> LoadAffinityTableFile(const std::string& path);

struct LatencyModel {
  double median_s = 3.5;     ///< median of the log-normal body
  double log_sigma = 0.12;   ///< sigma of log(latency)
  double tail_probability = 0.05;  ///< chance of a slow answer (network instability)
  double tail_min_s = 6.0;   ///< a slow answer is uniform in [tail_min_s, tail_max_s]
  double tail_max_s = 10.0;
  double max_s = 10.0;       ///< hard cap (the paper: "sometimes up to 10 s")

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, LatencyModel& o);

/// Defaults are close to the paper's measurements (§VI: Task 1 ≈ 3-4 s, Task 2 ≈ 4-5 s, up to
/// 10 s); Task 0 is text only (~1.5 s). Accuracy rates are ours.
struct SimulatedVlmOptions {
  LatencyModel task0_latency{1.5, 0.2, 0.02, 3.0, 6.0, 10.0};
  LatencyModel task1_latency{3.5, 0.1, 0.05, 6.0, 10.0, 10.0};
  LatencyModel task2_latency{4.5, 0.08, 0.05, 6.5, 10.0, 10.0};

  /// Task 1: standard deviation of the Gaussian noise added to every value.
  double value_noise_stddev = 0.08;
  double named_surface_affinity = 0.95;
  double unnamed_surface_factor = 0.6;
  double related_object_bonus = 0.15;
  double target_in_view_value = 0.9;
  /// Fewer labelled pixels of an instance than this and the model does not notice it.
  int min_object_pixels = 4;
  /// Value of an image without labels or with only sky (nothing to judge).
  double no_evidence_value = 0.2;
  /// A model notices a surface the instruction names even where it covers a small part of the
  /// image (a beach in the distance, a lawn behind a fence): with a named surface covering a share
  /// f of the labelled ground pixels, the image's surface term is at least
  /// named_surface_affinity * min(1, f / named_surface_presence_share). 0 = off (the surface
  /// term is the pixel-share average alone, which what is near the camera dominates).
  double named_surface_presence_share = 0.0;
  /// Task 1 is asked for all images of a query at once, comparatively, with distinct scores
  /// (data/prompts/task1.txt; the authors' release asks for "SCORES: [0.35, 0.72, 0.18]"). A model
  /// asked so ranks the images and spreads its answers: the answer for the image of rank r
  /// (0 = least promising) of n is
  ///   (1 - w) * v_i + w * (low + (high - low) * r / (n - 1)),
  /// v_i the image's own noisy value, w = `comparative_weight`; ties are split by 0.01.
  /// w = 0 scores every image on its own (the model before issue 21). Calibration: with the
  /// defaults a query of five equally promising images spans 0.4 (0.5 with the noise), close to
  /// the 0.54 of the authors' example answer; no real model could be queried here to measure more.
  double comparative_weight = 0.0;
  double comparative_low = 0.1;
  double comparative_high = 0.9;

  /// Task 2 accuracy depends on how well a candidate is seen. Its apparent size is the pixels the
  /// shown instance covers inside the box (occluded parts do not count), rescaled to an image
  /// `reference_width_px` wide with the same field of view: it measures the object's angular size,
  /// not the render resolution the simulator happens to use for speed (96 px cameras would
  /// otherwise make every object "tiny"). The view quality q rises log-linearly from 0 at
  /// `small_apparent_px` to 1 at `large_apparent_px`: a 0.5 m hydrant at 40 m covers ~30 px of a
  /// 640 px, 90° image, at 8 m ~2000 px.
  double reference_width_px = 640.0;
  double small_apparent_px = 30.0;
  double large_apparent_px = 2000.0;
  /// Probability of picking a true match that is among the candidates, seen large (q = 1) and
  /// seen small (q = 0); interpolated linearly in q. Ours: a real VLM rarely misses a target that
  /// fills the view, and often misses one of a few pixels.
  double p_correct = 0.95;
  double p_correct_small = 0.6;
  /// Real VLM errors are correlated per object: a given orange umbrella either looks like the
  /// orange tent to the model or it does not. Whether an instance is confusable is drawn once per
  /// episode from the seed and the instance id (for a surface look-alike: the candidate's id), a
  /// look-alike (catalogue or surface) with `p_confusable_lookalike`, a near-miss (right
  /// category, wrong colour/type) with `p_confusable_near_miss`. Ours.
  double p_confusable_lookalike = 0.35;
  double p_confusable_near_miss = 0.3;
  /// A confusable candidate is taken for the target, per query, with this probability seen small
  /// (q = 0) and seen large (q = 1), interpolated linearly in q: at close range the colour or
  /// shape that tells it apart is plain to see. Non-confusable candidates never fool it.
  double p_fooled_small = 0.5;
  double p_fooled_large = 0.03;
  /// Probability of naming an unrelated candidate when nothing matches.
  double p_false_positive = 0.02;
  /// A Task 2 asked for a target within a distance (reasoning::Task2Request::within_m, the
  /// paper's RecTask2) is answered "found" only when the model judges the object that close. It
  /// judges from apparent size, as a person does from one image: the target category's nominal
  /// height over the box's height in pixels, with the focal length of a camera
  /// `assumed_hfov_deg` wide (the paper's 90 degree cameras), times a log-normal error of
  /// `distance_log_sigma` (ours: the paper finds the VLM "cannot reliably estimate the distance
  /// to the target object from raw image").
  double assumed_hfov_deg = 90.0;
  double distance_log_sigma = 0.35;

  /// View quality q in [0, 1] of `pixels` instance pixels in an image `image_width_px` wide.
  [[nodiscard]] double ViewQuality(double pixels, int image_width_px) const;
  /// The per-query probabilities at view quality q.
  [[nodiscard]] double CorrectProbability(double q) const { return p_correct_small + (p_correct - p_correct_small) * q; }
  [[nodiscard]] double FooledProbability(double q) const { return p_fooled_small + (p_fooled_large - p_fooled_small) * q; }

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, SimulatedVlmOptions& o);

/// Task 1's comparative answers for one query: the images' own values `own` (noise included)
/// ranked and spread as SimulatedVlmOptions::comparative_weight describes. Images that show the
/// target's category (`shows_target`, empty = none) rank above every image that does not, as a
/// model shown the tent itself would rank it above an empty beach. Same order as `own`.
[[nodiscard]] std::vector<double> ComparativeScores(const std::vector<double>& own, const SimulatedVlmOptions& options,
                                                    const std::vector<bool>& shows_target = {});

class SimulatedVlm final : public reasoning::VlmBackend {
 public:
  /// Throws std::invalid_argument when options.Validate() fails or the affinity table does not
  /// cover the catalogue.
  SimulatedVlm(SimulatedVlmOptions options, std::uint64_t seed, AppearanceTable appearance, AffinityTable affinity);

  [[nodiscard]] std::string Name() const override;
  [[nodiscard]] bool IsBlocking() const override { return false; }
  /// Deterministic for the seed and the sequence of requests. An instruction ParseInstruction
  /// cannot read gives kInvalidArgument (as a server's 400 would).
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s,
                                 std::stop_token stop) override;

  /// The noise-free Task-1 value of one image for an instruction (for calibration and tests).
  [[nodiscard]] Result<double> ExpectedValue(const std::string& instruction, const reasoning::Image& image) const;
  /// Whether the image shows an instance of the instruction's category (what lifts its value to
  /// target_in_view_value).
  [[nodiscard]] bool ShowsTargetCategory(const std::string& instruction, const reasoning::Image& image) const;

  [[nodiscard]] const SimulatedVlmOptions& options() const { return options_; }

  /// Whether this instance (or, for a surface look-alike, this candidate id) confuses the model
  /// this episode: fixed by the seed and the key, independent of the request order.
  [[nodiscard]] bool IsConfusable(std::uint64_t key, bool near_miss) const;

 private:
  SimulatedVlmOptions options_;
  std::uint64_t seed_;
  std::uint64_t request_count_ = 0;
  AppearanceTable appearance_;
  AffinityTable affinity_;
};

}  // namespace airhunt::sim
