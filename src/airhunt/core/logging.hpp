#pragma once
/// @file
/// Logging for people (STYLE.md habit 12): spdlog to stderr. Library code logs through
/// `airhunt::Logger()`; only apps call SetupLogging.

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "airhunt/core/status.hpp"

namespace airhunt {

/// The project's logger (name "airhunt"), writing to stderr. Created on first use.
spdlog::logger& Logger();

/// Sets the level from a name: trace, debug, info, warn, error, off.
Status SetupLogging(const std::string& level_name);

}  // namespace airhunt
