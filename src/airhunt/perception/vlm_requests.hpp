#pragma once
/// @file
/// Turns keyframe batches into VLM requests (reasoning/vlm_types.hpp). Keyframe ids are the
/// caller's frame ids; candidate ids are object-map ids, so a Task-2 answer names a MapObject.

#include <span>
#include <string>

#include "airhunt/perception/keyframes.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::perception {

[[nodiscard]] reasoning::Task1Request MakeTask1Request(const std::string& instruction,
                                                       std::span<const CoverageKeyframe> batch);

/// One candidate per distinct object id in each keyframe (the best-scoring detection of it).
[[nodiscard]] reasoning::Task2Request MakeTask2Request(const std::string& instruction,
                                                       std::span<const TaskKeyframe> batch);

}  // namespace airhunt::perception
