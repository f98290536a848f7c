#include "airhunt/core/output_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace airhunt {
namespace {

namespace fs = std::filesystem;

bool WritesInPlace(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  return st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular &&
         st.type() != fs::file_type::none;
}

std::string ErrnoText() { return errno != 0 ? std::strerror(errno) : "write failed"; }

void RemoveQuietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace

std::string TemporaryPathFor(const std::string& path) {
  return WritesInPlace(path) ? path : path + kTemporarySuffix;
}

Status CommitTemporaryFile(const std::string& temp_path, const std::string& final_path) {
  if (temp_path == final_path) return Status::Ok();
  std::error_code ec;
  fs::rename(temp_path, final_path, ec);
  if (ec) {
    RemoveQuietly(temp_path);
    return IoError(fmt::format("cannot rename '{}' to '{}': {}", temp_path, final_path, ec.message()));
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, std::string_view content) {
  Result<std::unique_ptr<OutputFile>> out = OutputFile::Open(path);
  if (!out.ok()) return out.status();
  (*out)->Write(content);
  return (*out)->Commit();
}

OutputFile::OutputFile(std::string path, std::string temp_path)
    : path_(std::move(path)), temp_path_(std::move(temp_path)) {}

Result<std::unique_ptr<OutputFile>> OutputFile::Open(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return InvalidArgument(fmt::format("'{}' is a directory, not a file", path));
  std::unique_ptr<OutputFile> f(new OutputFile(path, TemporaryPathFor(path)));
  errno = 0;
  f->out_.open(f->temp_path_, std::ios::binary | std::ios::trunc);
  if (!f->out_) return IoError(fmt::format("cannot open '{}' for writing: {}", path, ErrnoText()));
  return f;
}

OutputFile::~OutputFile() {
  if (committed_ || temp_path_ == path_) return;
  out_.close();
  RemoveQuietly(temp_path_);
}

bool OutputFile::Write(std::string_view text) {
  if (failed_) return false;
  errno = 0;
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out_) {
    failed_ = true;
    errno_ = errno;
  }
  return !failed_;
}

Status OutputFile::Commit() {
  if (committed_) return Status::Ok();
  errno = 0;
  if (!failed_) out_.flush();
  if (!out_) failed_ = true;
  if (failed_ && errno != 0) errno_ = errno;
  out_.close();
  if (!out_) failed_ = true;
  if (failed_ && errno_ == 0) errno_ = errno;
  if (failed_) {
    const std::string why = errno_ != 0 ? std::strerror(errno_) : "write failed";
    if (temp_path_ != path_) RemoveQuietly(temp_path_);
    committed_ = true;  // nothing left to remove
    return IoError(fmt::format("cannot write '{}': {}", path_, why));
  }
  committed_ = true;
  return CommitTemporaryFile(temp_path_, path_);
}

}  // namespace airhunt
