#pragma once
/// @file
/// Text from outside (prompt files, VLM replies, command-line words) is checked or repaired as
/// UTF-8 where it enters, so no JSON writer meets a byte sequence it cannot encode (issue 23: a
/// prompt file with a \xff byte ended in std::terminate from a worker thread).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace airhunt {

/// The byte offset of the first byte that does not start a valid UTF-8 sequence (overlong
/// forms, surrogates and code points past U+10FFFF are invalid, as in RFC 3629); empty when
/// `text` is valid UTF-8.
[[nodiscard]] std::optional<std::size_t> FindInvalidUtf8(std::string_view text);

/// `text` with every invalid sequence replaced by U+FFFD (the replacement character), one per
/// maximal invalid subpart as the Unicode standard recommends; valid text is returned unchanged.
[[nodiscard]] std::string RepairUtf8(std::string_view text);

/// "" when `text` is valid UTF-8, else where it is not: "invalid UTF-8 at byte N (line L)".
[[nodiscard]] std::string Utf8Error(std::string_view text);

}  // namespace airhunt
