#pragma once
/// @file
/// The check every reader of an outside file makes before opening it, with one message format.

#include <string>
#include <string_view>

#include "airhunt/core/status.hpp"

namespace airhunt {

/// Ok when `path` can be opened as a file to read. A directory is refused: on Linux it opens as
/// a stream that reads as empty, so the parser would report a misleading "missing section".
/// Errors: kNotFound "`what` 'path' does not exist", kInvalidArgument "`what` 'path' is a
/// directory, not a file". Pipes and devices (/dev/stdin, process substitution) pass.
[[nodiscard]] Status CheckInputFile(const std::string& path, std::string_view what);

}  // namespace airhunt
