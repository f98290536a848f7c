#pragma once
// Internal: records <-> JSON objects of the line format (README.md). Not installed API.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay::internal {

nlohmann::json Encode(const ReplayHeader& r);
nlohmann::json Encode(const WorldRecord& r);
nlohmann::json Encode(const PoseSample& r);
nlohmann::json Encode(const TourRecord& r);
nlohmann::json Encode(const ClusterRecord& r);
nlohmann::json Encode(const ValueSnapshot& r);
/// The same record as one line of JSON text (no newline), printed without building json values.
std::string EncodeValuesLine(const ValueSnapshot& r);
nlohmann::json Encode(const DetectionRecord& r);
nlohmann::json Encode(const ObjectRecord& r);
nlohmann::json Encode(const VlmQueryRecord& r);
nlohmann::json Encode(const StateTransition& r);
nlohmann::json Encode(const FrameRecord& r);
nlohmann::json Encode(const EpisodeEnd& r);

/// Adds one decoded line to `log` (the header included). Error messages name the field only;
/// the reader prefixes the record position.
Status DecodeInto(const nlohmann::json& j, bool skip_frame_bytes, ReplayLog* log);

/// "" when every number in `j` is finite (nlohmann writes NaN/inf as null), else the JSON path.
std::string FindNonFinite(const nlohmann::json& j);

std::string Base64Encode(const std::vector<std::uint8_t>& bytes);
Result<std::vector<std::uint8_t>> Base64Decode(const std::string& text);

}  // namespace airhunt::replay::internal
