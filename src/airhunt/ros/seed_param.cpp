#include "airhunt/ros/seed_param.hpp"

#include <fmt/format.h>

#include <charconv>
#include <system_error>

namespace airhunt::ros1 {

Result<std::optional<std::uint64_t>> ParseSeedParam(std::string_view param_name, const std::string& text) {
  if (text.empty()) return std::optional<std::uint64_t>{};
  // from_chars takes no sign, space or base prefix for an unsigned type; it stops at the first
  // non-digit ("12abc" reads 12), hence the check that it read the whole text.
  std::uint64_t seed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (ec != std::errc() || end != text.data() + text.size()) {
    return InvalidArgument(fmt::format("{} '{}': not a seed (decimal digits, below 2^64)", param_name, text));
  }
  return std::optional<std::uint64_t>{seed};
}

}  // namespace airhunt::ros1
