#include "airhunt/replay/reader.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "airhunt/replay/codec.hpp"

namespace airhunt::replay {
namespace {

// `stream_error` is set when the gzip stream itself ended early or was corrupt.
Result<ReplayLog> Parse(const std::string& text, const std::string& source, const ReadOptions& options,
                        const std::string& stream_error) {
  ReplayLog log;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  auto where = [&](std::size_t line, std::size_t offset) {
    return fmt::format("replay '{}' record {} (line {}, byte {})", source, line, line, offset);
  };
  auto truncated = [&](std::string why) -> Result<ReplayLog> {
    if (!options.allow_truncated) {
      return ParseError(why + (log.record_count > 0 ? fmt::format("; the {} records before it are readable with "
                                                                  "--allow-truncated", log.record_count)
                                                    : std::string()));
    }
    log.complete = false;
    log.truncation = std::move(why);
    return log;
  };
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      return truncated(fmt::format("{}: the file ends inside this record ({} bytes, no line end): truncated",
                                   where(line_no, pos), text.size() - pos));
    }
    const std::string_view line(text.data() + pos, nl - pos);
    if (log.end) {
      return ParseError(fmt::format("{}: a record after the end record", where(line_no, pos)));
    }
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      std::string head(line.substr(0, 40));
      for (char& c : head) {
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
      }
      return ParseError(fmt::format("{}: not a JSON object: \"{}{}\"", where(line_no, pos), head,
                                    line.size() > 40 ? "..." : ""));
    }
    const bool is_header = j.is_object() && j.value("type", "") == "header";
    if (line_no == 1 && !is_header) {
      return ParseError(fmt::format("{}: the first record must be the header (type \"header\"); is this a replay file?",
                                    where(line_no, pos)));
    }
    if (line_no > 1 && is_header) return ParseError(fmt::format("{}: a second header", where(line_no, pos)));
    if (Status s = internal::DecodeInto(j, options.skip_frame_bytes, &log); !s.ok()) {
      return Status(s.code(), fmt::format("{}: {}", where(line_no, pos), s.message()));
    }
    ++log.record_count;
    pos = nl + 1;
  }
  if (log.record_count == 0) return ParseError(fmt::format("replay '{}' is empty (no header record)", source));
  if (!stream_error.empty()) {
    return truncated(fmt::format("replay '{}' after record {} (byte {}): {}", source, log.record_count, pos, stream_error));
  }
  if (!log.end) {
    return truncated(fmt::format("replay '{}' stops after record {} (byte {}) without its end record: truncated "
                                 "(was the run killed?)", source, log.record_count, pos));
  }
  log.complete = true;
  return log;
}

}  // namespace

Result<ReplayLog> ParseReplayText(const std::string& text, const std::string& source, const ReadOptions& options) {
  return Parse(text, source, options, "");
}

Result<ReplayLog> ReadReplay(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound(fmt::format("replay '{}' does not exist or is not a file", path));
  }
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) return IoError(fmt::format("cannot open replay '{}': {}", path, std::strerror(errno)));
  std::string text;
  std::string stream_error;
  char buf[1 << 16];
  while (true) {
    const int n = gzread(f, buf, sizeof(buf));
    if (n > 0) text.append(buf, static_cast<std::size_t>(n));
    if (n < static_cast<int>(sizeof(buf))) {
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      if (err != Z_OK && err != Z_STREAM_END) {
        stream_error = fmt::format("gzip stream broken ({}){}", msg,
                                   err == Z_BUF_ERROR ? ": the file is truncated" : "");
      }
      break;
    }
  }
  gzclose(f);
  return Parse(text, path, options, stream_error);
}

}  // namespace airhunt::replay
