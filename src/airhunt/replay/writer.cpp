#include "airhunt/replay/writer.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>

#include "airhunt/core/version.hpp"
#include "airhunt/replay/codec.hpp"

namespace airhunt::replay {

struct ReplayWriter::Impl {
  gzFile file = nullptr;
  std::string path;
  std::size_t records = 0;
  std::size_t bytes = 0;
  double last_t_s = 0.0;
  bool closed = false;

  ~Impl() {
    if (file != nullptr) gzclose(file);
  }

  Status WriteLine(const nlohmann::json& j, double t_s) {
    if (closed || file == nullptr) return InvalidArgument(fmt::format("replay '{}' is already closed", path));
    if (const std::string bad = internal::FindNonFinite(j); !bad.empty()) {
      return InvalidArgument(fmt::format("replay record {} ({}) has a non-finite number at {}", records + 1,
                                         j.value("type", "?"), bad));
    }
    return WriteText(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), t_s);
  }

  Status WriteText(std::string line, double t_s) {
    if (closed || file == nullptr) return InvalidArgument(fmt::format("replay '{}' is already closed", path));
    line.push_back('\n');
    // One sync flush per record: a killed run leaves every record written so far decodable.
    if (gzwrite(file, line.data(), static_cast<unsigned>(line.size())) != static_cast<int>(line.size()) ||
        gzflush(file, Z_SYNC_FLUSH) != Z_OK) {
      int err = 0;
      const char* msg = gzerror(file, &err);
      return IoError(fmt::format("cannot write replay '{}': {}", path, err == Z_ERRNO ? std::strerror(errno) : msg));
    }
    ++records;
    bytes += line.size();
    last_t_s = std::max(last_t_s, t_s);
    return Status::Ok();
  }
};

ReplayWriter::ReplayWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplayWriter::ReplayWriter(ReplayWriter&&) noexcept = default;
ReplayWriter& ReplayWriter::operator=(ReplayWriter&&) noexcept = default;
ReplayWriter::~ReplayWriter() = default;

Result<ReplayWriter> ReplayWriter::Open(const std::string& path, const ReplayHeader& header) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  // Level 1: a recorded 300 s episode compresses 5x faster than at level 6 for 3.8 MB instead of
  // 2.8 MB (measured on a downtown episode), and the recording runs inside the episode loop.
  impl->file = gzopen(path.c_str(), "wb1");
  if (impl->file == nullptr) {
    return IoError(fmt::format("cannot create replay '{}': {}", path, std::strerror(errno)));
  }
  ReplayHeader h = header;
  if (h.airhunt_version.empty()) h.airhunt_version = fmt::format("{}+{}", kVersion, kGitSha);
  if (!(h.value_resolution_m > 0.0)) {
    return InvalidArgument(fmt::format("replay header value_resolution_m = {} must be > 0", h.value_resolution_m));
  }
  AIRHUNT_RETURN_IF_ERROR(impl->WriteLine(internal::Encode(h), 0.0));
  return ReplayWriter(std::move(impl));
}

Status ReplayWriter::Write(const WorldRecord& r) { return impl_->WriteLine(internal::Encode(r), 0.0); }
Status ReplayWriter::Write(const PoseSample& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const TourRecord& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const ClusterRecord& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const ValueSnapshot& r) {
  if (!(r.resolution_m > 0.0)) {
    return InvalidArgument(fmt::format("value snapshot at t = {} s has resolution_m = {}; must be > 0", r.t_s, r.resolution_m));
  }
  if (!std::isfinite(r.t_s) || !std::isfinite(r.resolution_m)) {
    return InvalidArgument(fmt::format("value snapshot has a non-finite time {} or resolution {}", r.t_s, r.resolution_m));
  }
  return impl_->WriteText(internal::EncodeValuesLine(r), r.t_s);
}
Status ReplayWriter::Write(const DetectionRecord& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const ObjectRecord& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const VlmQueryRecord& r) {
  return impl_->WriteLine(internal::Encode(r), std::max(r.send_time_s, r.receive_time_s));
}
Status ReplayWriter::Write(const StateTransition& r) { return impl_->WriteLine(internal::Encode(r), r.t_s); }
Status ReplayWriter::Write(const FrameRecord& r) {
  if (r.bytes.empty() || r.width <= 0 || r.height <= 0) {
    return InvalidArgument(fmt::format("frame at t = {} s from camera '{}' is empty ({}x{} px, {} bytes)", r.t_s,
                                       r.camera, r.width, r.height, r.bytes.size()));
  }
  if (r.format != "jpeg" && r.format != "png") {
    return InvalidArgument(fmt::format("frame format \"{}\" must be \"jpeg\" or \"png\"", r.format));
  }
  return impl_->WriteLine(internal::Encode(r), r.t_s);
}

Status ReplayWriter::Close(const EpisodeEnd& end) {
  if (!impl_ || impl_->closed) return InvalidArgument("replay writer is already closed");
  EpisodeEnd e = end;
  if (e.outcome.empty()) e.outcome = "unknown";
  AIRHUNT_RETURN_IF_ERROR(impl_->WriteLine(internal::Encode(e), e.t_s));
  impl_->closed = true;
  const int rc = gzclose(impl_->file);
  impl_->file = nullptr;
  if (rc != Z_OK) return IoError(fmt::format("cannot close replay '{}' (zlib error {})", impl_->path, rc));
  return Status::Ok();
}

Status ReplayWriter::Close() {
  if (!impl_ || impl_->closed) return InvalidArgument("replay writer is already closed");
  EpisodeEnd e;
  e.t_s = impl_->last_t_s;
  return Close(e);
}

std::size_t ReplayWriter::records_written() const { return impl_->records; }
std::size_t ReplayWriter::uncompressed_bytes() const { return impl_->bytes; }
const std::string& ReplayWriter::path() const { return impl_->path; }

}  // namespace airhunt::replay
