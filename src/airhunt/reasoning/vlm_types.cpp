#include "airhunt/reasoning/vlm_types.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "airhunt/core/options.hpp"

namespace airhunt::reasoning {
namespace {

Status CheckInstruction(const std::string& instruction) {
  if (instruction.find_first_not_of(" \t\r\n") == std::string::npos) {
    return InvalidArgument("instruction: must not be empty");
  }
  return Status::Ok();
}

Status CheckKeyframe(const Keyframe& keyframe, const std::string& field) {
  if (const std::string why = keyframe.image.Validate(); !why.empty()) {
    return InvalidArgument(field + ".image: " + why);
  }
  return Status::Ok();
}

Status CheckTaskKeyframe(const TaskKeyframe& tk, const std::string& field) {
  AIRHUNT_RETURN_IF_ERROR(CheckKeyframe(tk.keyframe, field + ".keyframe"));
  std::set<std::int64_t> ids;
  const double w = tk.keyframe.image.width;
  const double h = tk.keyframe.image.height;
  for (std::size_t j = 0; j < tk.candidates.size(); ++j) {
    const CandidateObject& c = tk.candidates[j];
    const std::string cf = field + ".candidates[" + std::to_string(j) + "]";
    if (!ids.insert(c.id).second) {
      return InvalidArgument(cf + ".id: " + std::to_string(c.id) + " appears twice in the same keyframe");
    }
    if (c.category.find_first_not_of(" \t") == std::string::npos) {
      return InvalidArgument(cf + ".category: must not be empty");
    }
    const PixelBox& b = c.box;
    const bool finite = std::isfinite(b.x_min) && std::isfinite(b.y_min) && std::isfinite(b.x_max) &&
                        std::isfinite(b.y_max);
    if (!finite || b.x_min < 0 || b.y_min < 0 || b.x_max > w || b.y_max > h || b.x_min >= b.x_max ||
        b.y_min >= b.y_max) {
      return InvalidArgument(cf + ".box: (" + FormatValue(b.x_min) + ", " + FormatValue(b.y_min) + ")-(" + FormatValue(b.x_max) + ", " +
                             FormatValue(b.y_max) + ") is empty or outside the " + FormatValue(w) + "x" + FormatValue(h) + " image");
    }
    if (!(c.score >= 0.0 && c.score <= 1.0)) {
      return InvalidArgument(cf + ".score: " + FormatValue(c.score) + " is outside [0, 1]");
    }
  }
  return Status::Ok();
}

}  // namespace

std::string Image::Validate() const {
  if (width <= 0 || height <= 0) {
    return "size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive";
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (rgb.size() != pixels * 3) {
    return "rgb holds " + std::to_string(rgb.size()) + " bytes, expected " + std::to_string(pixels * 3) + " for " +
           std::to_string(width) + "x" + std::to_string(height) + " RGB8";
  }
  if (labels) {
    if (!labels->class_ids.empty() && labels->class_ids.size() != pixels) {
      return "labels.class_ids holds " + std::to_string(labels->class_ids.size()) + " entries, expected " +
             std::to_string(pixels);
    }
    if (!labels->instance_ids.empty() && labels->instance_ids.size() != pixels) {
      return "labels.instance_ids holds " + std::to_string(labels->instance_ids.size()) + " entries, expected " +
             std::to_string(pixels);
    }
  }
  return "";
}

const char* VlmTaskName(VlmTask task) {
  switch (task) {
    case VlmTask::kTask0: return "task0";
    case VlmTask::kTask1: return "task1";
    case VlmTask::kTask2: return "task2";
  }
  return "unknown";
}

VlmTask TaskOf(const VlmRequest& request) { return static_cast<VlmTask>(request.index()); }

const std::string& InstructionOf(const VlmRequest& request) {
  return std::visit([](const auto& r) -> const std::string& { return r.instruction; }, request);
}

Status ValidateRequest(const VlmRequest& request) {
  const std::string task = VlmTaskName(TaskOf(request));
  Status status;
  if (const auto* r0 = std::get_if<Task0Request>(&request)) {
    status = CheckInstruction(r0->instruction);
    if (status.ok() && r0->k < 1) status = InvalidArgument("k: " + std::to_string(r0->k) + " must be >= 1");
  } else if (const auto* r1 = std::get_if<Task1Request>(&request)) {
    status = CheckInstruction(r1->instruction);
    if (status.ok() && r1->keyframes.empty()) status = InvalidArgument("keyframes: at least one is needed");
    for (std::size_t i = 0; status.ok() && i < r1->keyframes.size(); ++i) {
      status = CheckKeyframe(r1->keyframes[i], "keyframes[" + std::to_string(i) + "]");
    }
  } else if (const auto* r2 = std::get_if<Task2Request>(&request)) {
    status = CheckInstruction(r2->instruction);
    if (status.ok() && r2->keyframes.empty()) status = InvalidArgument("keyframes: at least one is needed");
    for (std::size_t i = 0; status.ok() && i < r2->keyframes.size(); ++i) {
      status = CheckTaskKeyframe(r2->keyframes[i], "keyframes[" + std::to_string(i) + "]");
    }
    std::size_t candidates = 0;
    for (const TaskKeyframe& tk : r2->keyframes) candidates += tk.candidates.size();
    if (status.ok() && candidates == 0) status = InvalidArgument("keyframes: no candidate objects in any keyframe");
    if (status.ok() && !(r2->within_m >= 0.0 && std::isfinite(r2->within_m))) {
      status = InvalidArgument("within_m: " + std::to_string(r2->within_m) + " must be finite and >= 0 (0 = any distance)");
    }
  }
  return status.ok() ? status : status.WithContext(task + " request");
}

}  // namespace airhunt::reasoning
