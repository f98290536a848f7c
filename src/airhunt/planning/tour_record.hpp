#pragma once
/// @file
/// Recorded tour problems: what the exploration planner gave the tour strategy in flight (the
/// cluster values, the travel-time matrix with the drone's pose as node 0, the warm start), one
/// JSON object per line. `airhunt run --record-tours FILE` writes them and `airhunt sop tours
/// FILE...` solves them again under other SOP settings, so the solver can be tuned on the
/// instances it actually meets (DESIGN.md §6: the tour is ~half of a plan's time).

#include <string>
#include <string_view>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/planning/tour_strategies.hpp"

namespace airhunt::planning {

struct TourRecord {
  double t_s = 0.0;  ///< simulated time of the plan [s]
  TourStrategy strategy = TourStrategy::kSgcp;
  double two_stage_value_threshold = 0.5;  ///< PlanTour's argument (used by two-stage only)
  TourProblem problem;
};

/// One line, without the newline: {"t_s", "strategy", "two_stage_value_threshold", "values",
/// "costs_s" (row-major, (n+1)^2), "initial_order"}. Doubles read back bit for bit.
[[nodiscard]] std::string FormatTourRecord(const TourRecord& record);

/// Parses one line. kParseError for text that is not a JSON object; kInvalidArgument naming the
/// field for a missing or mistyped field, a matrix of the wrong size, an unknown strategy or a
/// warm-start index out of range.
[[nodiscard]] Result<TourRecord> ParseTourRecord(std::string_view line);

/// Every non-empty line of `path`; an error names "path:line" and what is wrong there (kNotFound
/// when the file cannot be opened).
[[nodiscard]] Result<std::vector<TourRecord>> ReadTourRecords(const std::string& path);

}  // namespace airhunt::planning
