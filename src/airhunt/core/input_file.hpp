#pragma once
/// @file
/// The check every reader of an outside file makes before opening it, with one message format.

#include <cstdint>
#include <string>
#include <string_view>

#include "airhunt/core/status.hpp"

namespace airhunt {

/// Ok when `path` can be opened as a file to read. A directory is refused: on Linux it opens as
/// a stream that reads as empty, so the parser would report a misleading "missing section".
/// Errors: kNotFound "`what` 'path' does not exist", kInvalidArgument "`what` 'path' is a
/// directory, not a file". Pipes and devices (/dev/stdin, process substitution) pass.
[[nodiscard]] Status CheckInputFile(const std::string& path, std::string_view what);

/// CheckInputFile, and a regular file must be at most `max_bytes` long (a pipe or device is not
/// measured). Errors as CheckInputFile, and kInvalidArgument "`what` 'path' is N bytes, more than
/// the M this reader accepts": a cap checked before anything is read or allocated.
[[nodiscard]] Status CheckInputFile(const std::string& path, std::string_view what, std::uint64_t max_bytes);

/// Caps of the readers of outside files (issue 23: unbounded reads). Text configs, prompts and
/// tables are small; a generated scene.json is ~1 MB; OBJ meshes of real scenes reach a few GB.
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t{16} << 20;
inline constexpr std::uint64_t kMaxSceneJsonBytes = std::uint64_t{256} << 20;
inline constexpr std::uint64_t kMaxMeshFileBytes = std::uint64_t{4} << 30;

}  // namespace airhunt
