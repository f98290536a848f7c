#include "airhunt/mission/timings.hpp"

#include <algorithm>
#include <numeric>

namespace airhunt::mission {

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

EpisodeTimings::EpisodeTimings() {
  for (const char* k : kComponents) component_s[k] = 0.0;
}

std::map<std::string, double> EpisodeTimings::MediansMs(const std::vector<double>& value_map_ms) const {
  std::map<std::string, double> out;
  out["value_map"] = Median(value_map_ms);
  out["frontier_viewpoint"] = Median(frontier_viewpoint_ms);
  out["frontier_detection"] = Median(frontier_detection_ms);
  out["frontier_viewpoint_per_scan"] =
      frontier_detection_ms.empty()
          ? 0.0
          : std::accumulate(frontier_viewpoint_ms.begin(), frontier_viewpoint_ms.end(), 0.0) /
                static_cast<double>(frontier_detection_ms.size());
  out["global_tour"] = Median(global_tour_ms);
  out["local_refinement"] = Median(local_refinement_ms);
  out["trajectory"] = Median(trajectory_ms);
  return out;
}

}  // namespace airhunt::mission
