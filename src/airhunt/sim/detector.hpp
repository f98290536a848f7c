#pragma once
/// @file
/// A simulated open-vocabulary detector (standing in for Grounding-DINO + SAM2, paper §VI-A)
/// driven by the camera's class and instance images, plus the converter from a rendered
/// sim::CameraImage to the perception pathway's perception::CameraFrame.
///
/// Per visible object instance of a requested category the detector fires with probability
///   p = p_max * g_dist(d) * g_area(pixels) * g_vis(visible fraction),
/// each factor a linear ramp clamped to [0, 1]; the visible fraction is the instance's pixel
/// count over the pixel area its bounding box would cover unoccluded at that distance (so image
/// borders and occluders both lower it). The score is a base score scaled by the same quality
/// plus Gaussian noise. Failure modes from the paper's failure analysis, each at its own rate:
///  - an object reported as one of its catalogue look-alikes (CategoryInfo::confusable_with);
///  - a surface look-alike (SurfaceClassInfo::confusable_with: fence -> bridge, dark patch ->
///    pool, stairs -> bench) reported as that category, per connected region of that surface;
///  - a hallucination: a box of a requested category over random ground pixels.
/// Deterministic for a seed and a sequence of Detect() calls.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/options.hpp"
#include "airhunt/core/rng.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/perception/detection.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::sim {

/// The frame the perception pathway consumes, with the class/instance labels attached.
[[nodiscard]] perception::CameraFrame ToCameraFrame(const CameraImage& image);

/// Rates and ramps; none is given by the paper, the defaults are ours (a decent detector at
/// 10-40 m that misses small, far or half-hidden objects and errs a few percent of the time).
struct SimulatedDetectorOptions {
  double max_detection_probability = 0.95;  ///< p_max: best case (near, large, unoccluded)
  double full_range_m = 25.0;               ///< g_dist = 1 up to here ...
  double max_range_m = 70.0;                ///< ... falling linearly to 0 here
  int min_pixels = 6;                       ///< g_area = 0 below this many instance pixels ...
  int full_pixels = 60;                     ///< ... 1 from here on
  /// Width [px] of the camera the pixel thresholds describe. The simulator renders small frames
  /// (160 px wide by default) to stay fast; a real detector sees a 640 px (or larger) image, where
  /// an object covers (640 / 160)² = 16× as many pixels. Pixel counts of a frame of width w are
  /// scaled by (reference_width_px / w)² before the area ramp, so the detection range does not
  /// shrink with the render resolution. 0: use the frame's own pixels.
  int reference_width_px = 640;
  double min_visible_fraction = 0.15;       ///< g_vis = 0 below this visible fraction ...
  double full_visible_fraction = 0.6;       ///< ... 1 from here on
  double base_score = 0.85;                 ///< score of a best-case detection before noise
  double score_noise_stddev = 0.06;         ///< Gaussian noise added to every score
  double min_score = 0.05;                  ///< reported scores are clamped to [min_score, 1]
  /// Probability that a detected object is reported as one of its look-alike categories.
  double lookalike_rate = 0.05;
  /// Probability, per connected region of a confusable surface (fence, dark patch, stairs) of at
  /// least min_pixels, that it is reported as its look-alike category.
  double surface_confusion_rate = 0.04;
  /// Expected hallucinated detections per frame (Bernoulli per frame, at most one).
  double hallucination_rate = 0.01;
  /// Score of confusions and hallucinations before noise (they look less sure).
  double false_positive_score = 0.45;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, SimulatedDetectorOptions& o);

class SimulatedDetector final : public perception::Detector {
 public:
  /// Reads the category and size of every scene object (not their positions beyond what is
  /// needed for the range and unoccluded-area model). Throws std::invalid_argument when
  /// options.Validate() fails.
  SimulatedDetector(const world::Scene& scene, SimulatedDetectorOptions options, std::uint64_t seed);

  /// kInvalidArgument when the frame fails Validate() or has no labels.
  Result<std::vector<perception::Detection>> Detect(const perception::CameraFrame& frame,
                                                    std::span<const std::string> categories) override;
  /// Detect(), and the ground truth of each detection in `*instance_ids` (same order): the scene
  /// instance it came from, 0 for a hallucination or a surface look-alike. Simulator bookkeeping
  /// for logs, metrics and tests; it never reaches the mission (harness::GroundTruthDetector).
  Result<std::vector<perception::Detection>> DetectWithInstances(const perception::CameraFrame& frame,
                                                                 std::span<const std::string> categories,
                                                                 std::vector<std::uint32_t>* instance_ids);

  [[nodiscard]] const SimulatedDetectorOptions& options() const { return options_; }

  /// The detection probability the model gives an instance (for tests and docs).
  [[nodiscard]] double DetectionProbability(double range_m, int pixels, double visible_fraction) const;

  /// The probability with which Detect() would fire on object `instance` in `frame` (before the
  /// look-alike and category filters), from the same range, pixel-area and visible-fraction
  /// model; 0 when the instance covers no pixel or is unknown. Draws nothing. The benchmark uses
  /// it to keep starts from which the target is detectable out of the paper regime.
  [[nodiscard]] double InstanceProbability(const perception::CameraFrame& frame, std::uint32_t instance) const;

 private:
  struct InstanceInfo {
    int category = -1;
    Vec3d center_W = Vec3d::Zero();
    Vec3d size_m = Vec3d::Zero();
  };
  // Detection probability of `info` covering `pixel_count` pixels of `frame`.
  [[nodiscard]] double ProbabilityOf(const InstanceInfo& info, std::size_t pixel_count,
                                     const perception::CameraFrame& frame) const;
  SimulatedDetectorOptions options_;
  std::vector<InstanceInfo> instances_;  // indexed by instance id
  Rng rng_;
};

}  // namespace airhunt::sim
