#include "airhunt/perception/detection.hpp"

#include <algorithm>
#include <limits>

namespace airhunt::perception {

PixelBox BoxOfMask(std::span<const std::uint32_t> mask, int width) {
  if (mask.empty() || width <= 0) return PixelBox{};
  std::uint32_t u_min = std::numeric_limits<std::uint32_t>::max(), v_min = u_min, u_max = 0, v_max = 0;
  const auto w = static_cast<std::uint32_t>(width);
  for (std::uint32_t i : mask) {
    const std::uint32_t u = i % w, v = i / w;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  return PixelBox{static_cast<double>(u_min), static_cast<double>(v_min), static_cast<double>(u_max + 1),
                  static_cast<double>(v_max + 1)};
}

}  // namespace airhunt::perception
