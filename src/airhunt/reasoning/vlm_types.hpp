#pragma once
/// @file
/// What the reasoning pathway asks a vision-language model (VLM) and what it gets back (paper
/// §IV-A, §IV-B). These types know nothing of the simulator: an image is RGB bytes plus optional
/// per-pixel labels that a simulated back end may read; a real back end ignores them.
///
/// Tasks:
///  - Task 0: the top-K object categories relevant to an instruction (text only).
///  - Task 1: one semantic value v_i in [0, 1] per coverage-aware keyframe.
///  - Task 2: among task-aware keyframes and their candidate objects, the (keyframe, object) that
///    matches the instruction, or none.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "airhunt/core/status.hpp"

namespace airhunt::reasoning {

/// Per-pixel labels that come with an image when its source knows them (the simulator's camera).
/// Both vectors are row-major, width*height long, or empty when unknown. A real back end never
/// reads them; a simulated back end must read only these and the pixels (what the image shows).
struct PixelLabels {
  std::vector<std::uint32_t> class_ids;     ///< semantic class of the surface seen at each pixel
  std::vector<std::uint32_t> instance_ids;  ///< object instance seen at each pixel (0 = none)
};

/// An 8-bit RGB image, row-major, 3 bytes per pixel, no padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;       ///< width*height*3 bytes
  std::optional<PixelLabels> labels;   ///< present only when the image source provides them

  /// "" when the sizes agree, else what is wrong (quoting the sizes).
  [[nodiscard]] std::string Validate() const;
};

/// One image given to the VLM, with the caller's id so answers can be mapped back to it.
struct Keyframe {
  std::uint64_t id = 0;   ///< the caller's keyframe id (echoed in logs; not shown to the VLM)
  double stamp_s = 0.0;   ///< when the image was taken
  Image image;
};

/// Axis-aligned box in image pixels: 0 <= x_min < x_max <= width, same for y.
struct PixelBox {
  double x_min = 0.0;
  double y_min = 0.0;
  double x_max = 0.0;
  double y_max = 0.0;
};

/// A detected object offered to Task 2 as a candidate.
struct CandidateObject {
  std::int64_t id = 0;       ///< object id (e.g. in the 3D object map); unique within a keyframe
  std::string category;      ///< detector label, e.g. "bench"
  PixelBox box;              ///< where it is in the keyframe image
  double score = 0.0;        ///< detector confidence in [0, 1]
};

/// A task-aware keyframe: an image and the candidates detected in it.
struct TaskKeyframe {
  Keyframe keyframe;
  std::vector<CandidateObject> candidates;
};

/// Task 0 (§IV-A): which K object categories matter for this instruction.
struct Task0Request {
  std::string instruction;
  int k = 5;
};

/// Task 1 (§IV-B-1): a semantic value per coverage-aware keyframe.
struct Task1Request {
  std::string instruction;
  std::vector<Keyframe> keyframes;
};

/// Task 2 (§IV-B-2): which candidate, in which keyframe, is the target (or none).
struct Task2Request {
  std::string instruction;
  std::vector<TaskKeyframe> keyframes;
  /// > 0: "found" only for a target within this distance of the camera (the paper's RecTask2
  /// asks whether the target is visible and within the success distance) [m]; 0 = any distance.
  double within_m = 0.0;
};

using VlmRequest = std::variant<Task0Request, Task1Request, Task2Request>;

enum class VlmTask { kTask0 = 0, kTask1 = 1, kTask2 = 2 };

/// "task0", "task1", "task2".
[[nodiscard]] const char* VlmTaskName(VlmTask task);
[[nodiscard]] VlmTask TaskOf(const VlmRequest& request);
[[nodiscard]] const std::string& InstructionOf(const VlmRequest& request);

/// Checks a request before it is sent: non-empty instruction, k >= 1, at least one keyframe,
/// consistent image sizes, candidate ids unique within a keyframe, boxes inside their image,
/// scores in [0, 1]. The message names the offending field, e.g. "keyframes[2].image: ...".
[[nodiscard]] Status ValidateRequest(const VlmRequest& request);

/// Task 0 answer: at most K distinct categories, lower-case, most relevant first.
struct Task0Answer {
  std::vector<std::string> categories;
};

/// Task 1 answer: values[i] in [0, 1] belongs to request.keyframes[i].
struct Task1Answer {
  std::vector<double> values;
};

/// Task 2 answer: the matching candidate, or none (found == false).
struct Task2Answer {
  bool found = false;
  int keyframe_index = -1;     ///< index into request.keyframes when found, else -1
  std::int64_t object_id = 0;  ///< candidate id when found
  std::string reason;          ///< the model's explanation (may be empty)
};

using VlmAnswerValue = std::variant<std::monostate, Task0Answer, Task1Answer, Task2Answer>;

}  // namespace airhunt::reasoning
