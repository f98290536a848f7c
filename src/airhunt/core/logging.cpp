#include "airhunt/core/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace airhunt {

spdlog::logger& Logger() {
  // Function-local static: thread-safe initialisation; the logger is the one process-wide
  // resource we allow, as spdlog itself is process-wide.
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto existing = spdlog::get("airhunt");
    if (existing) return existing;
    auto created = spdlog::stderr_color_mt("airhunt");
    created->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    created->set_level(spdlog::level::info);
    return created;
  }();
  return *logger;
}

Status SetupLogging(const std::string& level_name) {
  const auto level = spdlog::level::from_str(level_name);
  if (level == spdlog::level::off && level_name != "off") {
    return InvalidArgument("unknown log level '" + level_name + "'; expected trace, debug, info, warn, error or off");
  }
  Logger().set_level(level);
  return Status::Ok();
}

}  // namespace airhunt
