#pragma once
/// @file
/// Reading a replay log back (format: README.md in this folder).

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay {

struct ReadOptions {
  /// Accept a file that ends before its end record or in the middle of the gzip stream (a killed
  /// run): the records read so far come back with ReplayLog::complete = false. When false such a
  /// file is a kParseError naming the record number and byte offset where it stopped.
  bool allow_truncated = false;
  /// Skip camera frame images (keeps their metadata, drops the bytes) to save memory.
  bool skip_frame_bytes = false;
};

/// Reads a replay file. Errors: kNotFound (no such file), kParseError (not gzip, a line that is not
/// JSON, an unknown record type, a missing or mistyped field, a header that is not first, a newer
/// format version, or truncation unless allowed) with "replay 'PATH' record N (line N, byte B)" in
/// the message.
[[nodiscard]] Result<ReplayLog> ReadReplay(const std::string& path, const ReadOptions& options = {});

/// The same from the decompressed JSON-lines text (`source` names it in messages).
[[nodiscard]] Result<ReplayLog> ParseReplayText(const std::string& text, const std::string& source,
                                                const ReadOptions& options = {});

}  // namespace airhunt::replay
