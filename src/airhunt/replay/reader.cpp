#include "airhunt/replay/reader.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "airhunt/replay/codec.hpp"

namespace airhunt::replay {
namespace {

// Parses records one line at a time, so a reader never holds more than one record's text.
class RecordParser {
 public:
  RecordParser(std::string source, const ReadOptions& options) : source_(std::move(source)), options_(options) {}

  // One line without its '\n', starting at byte `offset` of the decompressed text.
  Status Line(std::string_view line, std::size_t offset) {
    ++line_no_;
    if (log_.end) return ParseError(fmt::format("{}: a record after the end record", Where(offset)));
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      std::string head(line.substr(0, 40));
      for (char& c : head) {
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
      }
      return ParseError(fmt::format("{}: not a JSON object: \"{}{}\"", Where(offset), head, line.size() > 40 ? "..." : ""));
    }
    // Compared as JSON: j.value("type", "") threw type_error when "type" was not a string (found
    // by fuzzing, issue 23); DecodeInto names that case.
    const bool is_header = j.is_object() && j.contains("type") && j["type"] == "header";
    if (line_no_ == 1 && !is_header) {
      return ParseError(fmt::format("{}: the first record must be the header (type \"header\"); is this a replay file?",
                                    Where(offset)));
    }
    if (line_no_ > 1 && is_header) return ParseError(fmt::format("{}: a second header", Where(offset)));
    if (Status s = internal::DecodeInto(j, options_.skip_frame_bytes, &log_); !s.ok()) {
      return Status(s.code(), fmt::format("{}: {}", Where(offset), s.message()));
    }
    ++log_.record_count;
    return Status::Ok();
  }

  // A line that reached max_record_bytes without its '\n'.
  [[nodiscard]] Status TooLong(std::size_t offset) const {
    return ParseError(fmt::format("{}: the record is longer than {} bytes (ReadOptions::max_record_bytes) without a line "
                                  "end; the file is corrupt or not a replay",
                                  Where(offset, line_no_ + 1), options_.max_record_bytes));
  }

  // After the last byte. `tail` bytes at `tail_offset` had no line end; `stream_error` is set when
  // the gzip stream was cut (`corrupt` false) or failed its checks (`corrupt` true).
  Result<ReplayLog> Finish(std::size_t tail_offset, std::size_t tail, const std::string& stream_error, bool corrupt) {
    // A corrupt stream first: zlib drops the block it could not check, so the text seems to stop
    // inside a record, but the file is damaged, not cut short.
    if (corrupt) {
      return Truncated(fmt::format("replay '{}' after record {} (byte {}): {}", source_, log_.record_count, tail_offset,
                                   stream_error));
    }
    if (tail > 0) {
      return Truncated(fmt::format("{}: the file ends inside this record ({} bytes, no line end): truncated",
                                   Where(tail_offset, line_no_ + 1), tail));
    }
    if (log_.record_count == 0) return ParseError(fmt::format("replay '{}' is empty (no header record)", source_));
    if (!stream_error.empty()) {
      return Truncated(fmt::format("replay '{}' after record {} (byte {}): {}", source_, log_.record_count, tail_offset,
                                   stream_error));
    }
    if (!log_.end) {
      return Truncated(fmt::format("replay '{}' stops after record {} (byte {}) without its end record: truncated "
                                   "(was the run killed?)",
                                   source_, log_.record_count, tail_offset));
    }
    log_.complete = true;
    return std::move(log_);
  }

 private:
  [[nodiscard]] std::string Where(std::size_t offset) const { return Where(offset, line_no_); }
  [[nodiscard]] std::string Where(std::size_t offset, std::size_t line) const {
    return fmt::format("replay '{}' record {} (line {}, byte {})", source_, line, line, offset);
  }
  Result<ReplayLog> Truncated(std::string why) {
    if (!options_.allow_truncated) {
      return ParseError(why + (log_.record_count > 0 ? fmt::format("; the {} records before it are readable with "
                                                                   "--allow-truncated",
                                                                   log_.record_count)
                                                     : std::string()));
    }
    log_.complete = false;
    log_.truncation = std::move(why);
    return std::move(log_);
  }

  std::string source_;
  const ReadOptions& options_;
  ReplayLog log_;
  std::size_t line_no_ = 0;
};

// Splits `pending` (decompressed bytes starting at byte `*offset`) into lines for `parser`,
// keeping the unterminated rest in `pending`.
Status FeedLines(std::string* pending, std::size_t* offset, RecordParser* parser) {
  std::size_t pos = 0;
  while (true) {
    const std::size_t nl = pending->find('\n', pos);
    if (nl == std::string::npos) break;
    AIRHUNT_RETURN_IF_ERROR(parser->Line(std::string_view(pending->data() + pos, nl - pos), *offset + pos));
    pos = nl + 1;
  }
  pending->erase(0, pos);
  *offset += pos;
  return Status::Ok();
}

}  // namespace

Result<ReplayLog> ParseReplayText(const std::string& text, const std::string& source, const ReadOptions& options) {
  RecordParser parser(source, options);
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    if (end - pos > options.max_record_bytes) return parser.TooLong(pos);
    if (nl == std::string::npos) break;
    AIRHUNT_RETURN_IF_ERROR(parser.Line(std::string_view(text.data() + pos, nl - pos), pos));
    pos = nl + 1;
  }
  return parser.Finish(pos, text.size() - pos, "", false);
}

Result<ReplayLog> ReadReplay(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return InvalidArgument(fmt::format("replay '{}' is a directory, not a file", path));
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound(fmt::format("replay '{}' does not exist or is not a file", path));
  }
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) return IoError(fmt::format("cannot open replay '{}': {}", path, std::strerror(errno)));
  RecordParser parser(path, options);
  std::string pending;  // bytes after the last line end
  std::size_t offset = 0;
  std::string stream_error;
  bool corrupt = false;
  char buf[1 << 16];
  while (true) {
    const int n = gzread(f, buf, sizeof(buf));
    if (n > 0) {
      // Scan only the new bytes for a line end: a long line costs one pass, not one per chunk.
      const std::size_t scanned = pending.size();
      pending.append(buf, static_cast<std::size_t>(n));
      if (pending.find('\n', scanned) != std::string::npos) {
        if (Status s = FeedLines(&pending, &offset, &parser); !s.ok()) {
          gzclose(f);
          return s;
        }
      }
      if (pending.size() > options.max_record_bytes) {
        gzclose(f);
        return parser.TooLong(offset);
      }
    }
    if (n < static_cast<int>(sizeof(buf))) {
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      if (err == Z_BUF_ERROR) {
        stream_error = fmt::format("gzip stream broken ({}): the file is truncated", msg);
      } else if (err != Z_OK && err != Z_STREAM_END) {
        corrupt = true;
        const bool crc = std::strstr(msg, "incorrect data check") != nullptr;
        stream_error = crc ? fmt::format("gzip CRC check failed ({}): the file is corrupt", msg)
                           : fmt::format("gzip data is corrupt ({})", msg);
      }
      break;
    }
  }
  gzclose(f);
  return parser.Finish(offset, pending.size(), stream_error, corrupt);
}

}  // namespace airhunt::replay
