#pragma once
/// @file
/// 2D detections and the detector interface (paper §IV-A: Grounding-DINO boxes + SAM2 masks).
/// A detector is open-vocabulary: it is asked for a list of categories (the Task-0 answer) and
/// returns boxes with masks, category and confidence.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/perception/camera_frame.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::perception {

/// Axis-aligned box in pixels (shared with the VLM request types).
using PixelBox = reasoning::PixelBox;

/// One detected object in one frame.
struct Detection {
  std::string category;                 ///< catalogue name, e.g. "trash_bin"
  PixelBox box;                         ///< tight box around the mask
  std::vector<std::uint32_t> mask;      ///< pixel indices (v * width + u) of the segmentation mask, sorted
  double score = 0.0;                   ///< confidence in [0, 1]
  std::string camera;                   ///< the frame's camera name
  double stamp_s = 0.0;                 ///< the frame's time
  /// The detector's id for this detection, unique within a run (0 = none). The reasoning pathway
  /// only carries it into its verdict (mission::VerifiedTarget), so that whoever knows where the
  /// detector's output came from (a tracker, the simulator's ground truth) can tie the two.
  std::uint64_t detection_id = 0;
};

/// An open-vocabulary detector.
class Detector {
 public:
  virtual ~Detector() = default;
  /// Detections of the requested categories in `frame` (an empty list asks for every category
  /// the detector knows). Errors: kInvalidArgument for a frame that fails Validate() or lacks
  /// what the detector needs.
  virtual Result<std::vector<Detection>> Detect(const CameraFrame& frame, std::span<const std::string> categories) = 0;
};

/// Box around a set of pixel indices of an image `width` pixels wide (x_max/y_max exclusive);
/// an empty box for an empty mask.
[[nodiscard]] PixelBox BoxOfMask(std::span<const std::uint32_t> mask, int width);

}  // namespace airhunt::perception
