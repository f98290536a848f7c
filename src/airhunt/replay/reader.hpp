#pragma once
/// @file
/// Reading a replay log back (format: README.md in this folder).

#include <cstddef>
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
  /// Longest record (one line of decompressed JSON) accepted; a longer one is a kParseError naming
  /// the line, read no further. The largest records written (a format-2 world, a full value
  /// snapshot) are a few MB; a 306 KB file holding one 300 MB line took 1.25 GB to read.
  std::size_t max_record_bytes = std::size_t{32} << 20;
};

/// Reads a replay file one record at a time. Errors: kNotFound (no such file), kInvalidArgument (a
/// directory), kParseError (not gzip, a line that is not JSON or longer than max_record_bytes, an
/// unknown record type, a missing or mistyped field, a header that is not first, a newer format
/// version, a gzip stream that fails its CRC or is corrupt, or truncation unless allowed) with
/// "replay 'PATH' record N (line N, byte B)" in the message. A corrupt stream is reported as
/// corrupt, never as truncated; allow_truncated returns the records before it.
[[nodiscard]] Result<ReplayLog> ReadReplay(const std::string& path, const ReadOptions& options = {});

/// The same from the decompressed JSON-lines text (`source` names it in messages).
[[nodiscard]] Result<ReplayLog> ParseReplayText(const std::string& text, const std::string& source,
                                                const ReadOptions& options = {});

}  // namespace airhunt::replay
