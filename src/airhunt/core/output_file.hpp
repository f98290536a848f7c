#pragma once
/// @file
/// Every write is checked (STYLE.md habit 17): a failed write, flush or rename is a kIoError
/// naming the file, and an output appears under its final name only when it is complete. A
/// regular file (or a new one) is written as `path.tmp` and renamed onto `path` by Commit(); a
/// device, pipe or terminal (/dev/stdout, /dev/full, a FIFO) is written in place, since no
/// temporary can be made beside it. The benchmark's replays and `run --out` use the same rule.

#include <fstream>
#include <memory>
#include <string>
#include <string_view>

#include "airhunt/core/status.hpp"

namespace airhunt {

/// Suffix of a file being written (renamed away when complete).
inline constexpr const char* kTemporarySuffix = ".tmp";

/// Where `path` is written before Commit(): `path` + kTemporarySuffix for a regular or new file,
/// `path` itself for anything else (a device or a pipe).
[[nodiscard]] std::string TemporaryPathFor(const std::string& path);

/// Renames a completed temporary onto `final_path` (nothing to do when they are the same).
/// Errors: kIoError "cannot rename 'temp' to 'final': why".
[[nodiscard]] Status CommitTemporaryFile(const std::string& temp_path, const std::string& final_path);

/// Writes `content` to `path` through a temporary and a rename. Errors: kIoError naming `path`
/// (cannot open, write, flush or rename); no file is left under `path` or its temporary then.
[[nodiscard]] Status WriteFileAtomically(const std::string& path, std::string_view content);

/// A file written piece by piece (JSON lines) that shows up under its final name on Commit().
/// Writes after the first failure are dropped; Commit() reports it. Destroyed without a
/// successful Commit(), it removes its temporary. Non-copyable.
class OutputFile {
 public:
  /// Opens TemporaryPathFor(path). Errors: kInvalidArgument "'path' is a directory, not a file";
  /// kIoError "cannot open 'path' for writing: why".
  static Result<std::unique_ptr<OutputFile>> Open(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Appends `text`; false once any write has failed.
  bool Write(std::string_view text);
  /// Flushes, closes and renames onto the final name. Errors: kIoError naming the final path.
  [[nodiscard]] Status Commit();
  [[nodiscard]] bool ok() const { return !failed_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  OutputFile(std::string path, std::string temp_path);
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool failed_ = false;
  int errno_ = 0;  // of the first failed write, for the message
  bool committed_ = false;
};

}  // namespace airhunt
