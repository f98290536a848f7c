#pragma once
/// @file
/// Streaming writer of a replay log: gzip'd JSON lines (README.md in this folder). Every record
/// is flushed to the file as a complete deflate block (Z_SYNC_FLUSH) when written, so a run that is
/// killed leaves a file whose records up to the last Write() can be read back (with
/// ReadOptions::allow_truncated).

#include <cstddef>
#include <memory>
#include <string>

#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"

namespace airhunt::replay {

class ReplayWriter {
 public:
  /// Creates (truncates) `path` and writes the header. Errors: kIoError when the file cannot be
  /// created; kInvalidArgument for a header with a non-finite number.
  static Result<ReplayWriter> Open(const std::string& path, const ReplayHeader& header);

  ReplayWriter(ReplayWriter&&) noexcept;
  ReplayWriter& operator=(ReplayWriter&&) noexcept;
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;
  /// Closes the file without an end record if Close() was not called (the file reads as
  /// truncated, which is what it is).
  ~ReplayWriter();

  /// Append one record. Errors: kIoError (disk full, closed writer); kInvalidArgument for a
  /// record with a non-finite number or an empty frame.
  /// The world's geometry (at most once, right after the header).
  Status Write(const WorldRecord& r);
  Status Write(const PoseSample& r);
  Status Write(const TourRecord& r);
  Status Write(const ClusterRecord& r);
  Status Write(const ValueSnapshot& r);
  Status Write(const DetectionRecord& r);
  Status Write(const ObjectRecord& r);
  Status Write(const VlmQueryRecord& r);
  Status Write(const StateTransition& r);
  Status Write(const FrameRecord& r);

  /// Writes the end record and closes the file. A second call is an error (kInvalidArgument).
  Status Close(const EpisodeEnd& end);
  /// Close() with an empty outcome ("unknown") at the last time written.
  Status Close();

  [[nodiscard]] std::size_t records_written() const;
  /// Uncompressed JSON bytes written so far.
  [[nodiscard]] std::size_t uncompressed_bytes() const;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  explicit ReplayWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace airhunt::replay
