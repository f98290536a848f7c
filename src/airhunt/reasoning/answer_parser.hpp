#pragma once
/// @file
/// Turns a VLM's reply text into a validated task answer. Models wrap JSON in ```json fences or
/// prose even when asked not to, so the parser looks for the first JSON object in the text.
/// Every error is kParseError and names the field at fault, e.g.
/// "task1 answer: field 'values[2].value': 1.4 is outside [0, 1]".
///
/// Schemas (images are numbered from 1, as in the prompts):
///   Task 0: {"categories": ["tent", "canopy"]}                 1..K distinct non-empty strings
///   Task 1: {"values": [{"image": 1, "value": 0.7}, ...]}       one entry per image, each once
///           or {"values": [0.7, 0.1]}                           in image order
///   Task 2: {"found": true, "image": 2, "object_id": 17, "reason": "..."}  a candidate of that image
///           {"found": false, "reason": "..."}

#include <string>

#include <nlohmann/json.hpp>

#include "airhunt/core/status.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning {

/// The first JSON object in `text`: the content of a ```json (or ```) fence when there is one,
/// else the first balanced {...} that parses. kParseError quoting the start of the text otherwise.
Result<nlohmann::json> ExtractJsonObject(const std::string& text);

/// Categories are trimmed and lower-cased; duplicates after that are dropped (order kept).
Result<Task0Answer> ParseTask0Answer(const std::string& text, const Task0Request& request);
Result<Task1Answer> ParseTask1Answer(const std::string& text, const Task1Request& request);
Result<Task2Answer> ParseTask2Answer(const std::string& text, const Task2Request& request);

/// Dispatches on the request's task; the variant holds the matching answer type.
Result<VlmAnswerValue> ParseAnswer(const std::string& text, const VlmRequest& request);

}  // namespace airhunt::reasoning
