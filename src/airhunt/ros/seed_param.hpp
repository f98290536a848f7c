#pragma once
/// @file
/// Seeds as ROS parameters. An XML-RPC int has 32 bits and a seed 64, so the node and the bridge
/// pass seeds as decimal strings (the bridge's sim/world_seed, ~suite_seed); this reads one back
/// and refuses anything else, naming the parameter and the value.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "airhunt/core/status.hpp"

namespace airhunt::ros1 {

/// `text` as a seed: decimal digits only (no sign, space or suffix) below 2^64. Empty → nullopt
/// (the parameter was not given: the caller's default). kInvalidArgument otherwise, naming
/// `param_name` and quoting `text`.
[[nodiscard]] Result<std::optional<std::uint64_t>> ParseSeedParam(std::string_view param_name, const std::string& text);

}  // namespace airhunt::ros1
