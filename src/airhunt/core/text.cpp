#include "airhunt/core/text.hpp"

#include <algorithm>
#include <cstdint>

namespace airhunt {
namespace {

// Length of the valid UTF-8 sequence starting at text[i], or 0 when the bytes there are not one.
// Also sets *invalid_length to the maximal invalid subpart (>= 1) when it returns 0.
std::size_t ValidSequenceLength(std::string_view text, std::size_t i, std::size_t* invalid_length) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  const std::uint8_t b0 = byte(i);
  *invalid_length = 1;
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  std::uint8_t lo = 0x80;
  std::uint8_t hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong
    if (b0 == 0xED) hi = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong
    if (b0 == 0xF4) hi = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (i + k >= text.size()) return 0;
    const std::uint8_t b = byte(i + k);
    const std::uint8_t min = k == 1 ? lo : std::uint8_t{0x80};
    const std::uint8_t max = k == 1 ? hi : std::uint8_t{0xBF};
    if (b < min || b > max) return 0;
    *invalid_length = k + 1;
  }
  return n;
}

}  // namespace

std::optional<std::size_t> FindInvalidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t bad = 0;
    const std::size_t n = ValidSequenceLength(text, i, &bad);
    if (n == 0) return i;
    i += n;
  }
  return std::nullopt;
}

std::string RepairUtf8(std::string_view text) {
  if (!FindInvalidUtf8(text)) return std::string(text);
  std::string out;
  out.reserve(text.size() + 8);
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t bad = 0;
    const std::size_t n = ValidSequenceLength(text, i, &bad);
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      i += std::min(bad, text.size() - i);
    }
  }
  return out;
}

std::string Utf8Error(std::string_view text) {
  const std::optional<std::size_t> at = FindInvalidUtf8(text);
  if (!at) return "";
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(*at), '\n');
  return "invalid UTF-8 at byte " + std::to_string(*at) + " (line " + std::to_string(line) + ")";
}

}  // namespace airhunt
