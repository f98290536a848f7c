#pragma once
/// @file
/// Local viewpoint refinement (paper §V-D, after FUEL): for the first few clusters of the global
/// tour, choose one of each cluster's best viewpoints so that the flight through them (and on to
/// the next cluster's prime viewpoint) takes least time. A layered graph (layer k = the k-th
/// cluster's candidates) solved exactly by dynamic programming over the layers.
///
/// Edge costs are the straight-line travel times max(d/v_max, |dyaw|/omega_max): the candidates of
/// one cluster lie a few metres apart, so the path differences between them are small, and the
/// global tour already paid for collision-aware costs between the clusters.

#include <string>
#include <vector>

#include "airhunt/core/geometry.hpp"
#include "airhunt/core/options.hpp"

namespace airhunt::planning {

struct RefinementOptions {
  /// Clusters of the tour whose viewpoints are refined (FUEL: 3).
  int num_clusters = 3;
  /// Off: the route is the prime viewpoints.
  bool enabled = true;

  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, RefinementOptions& o);

struct RefinementResult {
  std::vector<int> choice;  ///< per layer, the index of the chosen candidate
  double cost_s = 0.0;      ///< travel time start -> chosen... -> next (if given)
};

/// Chooses one candidate per layer minimising the travel time start -> layer 0 -> ... -> last
/// layer -> `next` (when not null). Empty layers are not allowed (returns an empty choice).
[[nodiscard]] RefinementResult RefineViewpoints(const PoseYaw& start, const std::vector<std::vector<PoseYaw>>& layers,
                                                const PoseYaw* next, double v_max_m_s, double omega_max_rad_s);

}  // namespace airhunt::planning
