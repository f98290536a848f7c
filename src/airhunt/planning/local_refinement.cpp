#include "airhunt/planning/local_refinement.hpp"

#include <fmt/format.h>

#include <limits>

#include "airhunt/planning/tour_costs.hpp"

namespace airhunt::planning {

std::string RefinementOptions::Validate() const {
  if (num_clusters < 1 || num_clusters > 20) return fmt::format("num_clusters = {}: must be in [1, 20]", num_clusters);
  return "";
}

void VisitFields(FieldVisitor& v, RefinementOptions& o) {
  v.Field("num_clusters", &o.num_clusters, "leading clusters of the tour whose viewpoints are refined");
  v.Field("enabled", &o.enabled, "refine (false: the route is the prime viewpoints)");
}

RefinementResult RefineViewpoints(const PoseYaw& start, const std::vector<std::vector<PoseYaw>>& layers,
                                  const PoseYaw* next, double v_max_m_s, double omega_max_rad_s) {
  RefinementResult out;
  if (layers.empty()) return out;
  for (const auto& layer : layers) {
    if (layer.empty()) return out;
  }
  const double kInf = std::numeric_limits<double>::infinity();
  // best[k][j]: least time from start to candidate j of layer k; from[k][j]: its predecessor.
  std::vector<std::vector<double>> best(layers.size());
  std::vector<std::vector<int>> from(layers.size());
  for (std::size_t k = 0; k < layers.size(); ++k) {
    best[k].assign(layers[k].size(), kInf);
    from[k].assign(layers[k].size(), -1);
    for (std::size_t j = 0; j < layers[k].size(); ++j) {
      if (k == 0) {
        best[0][j] = StraightLineCost(start, layers[0][j], v_max_m_s, omega_max_rad_s);
        continue;
      }
      for (std::size_t i = 0; i < layers[k - 1].size(); ++i) {
        const double c = best[k - 1][i] + StraightLineCost(layers[k - 1][i], layers[k][j], v_max_m_s, omega_max_rad_s);
        if (c < best[k][j]) {
          best[k][j] = c;
          from[k][j] = static_cast<int>(i);
        }
      }
    }
  }
  const std::size_t last = layers.size() - 1;
  int arg = 0;
  double total = kInf;
  for (std::size_t j = 0; j < layers[last].size(); ++j) {
    const double c = best[last][j] + (next != nullptr ? StraightLineCost(layers[last][j], *next, v_max_m_s, omega_max_rad_s) : 0.0);
    if (c < total) {
      total = c;
      arg = static_cast<int>(j);
    }
  }
  out.cost_s = total;
  out.choice.assign(layers.size(), 0);
  for (std::size_t k = last + 1; k-- > 0;) {
    out.choice[k] = arg;
    arg = from[k][arg];
  }
  return out;
}

}  // namespace airhunt::planning
