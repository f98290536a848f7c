#pragma once
/// @file
/// The best-known-value table of the TSPLIB SOP set (shared/data/sop/BEST_KNOWN.tsv): a header
/// line naming the columns, then one tab-separated row per instance. Columns are found by name
/// (`instance`, `n`, `best_known_cost`, `optimal`; others are ignored).

#include <map>
#include <string>

#include "airhunt/core/status.hpp"

namespace airhunt::sop {

struct BestKnown {
  int n = 0;
  double cost = 0.0;
  bool optimal = false;  ///< the best-known cost is a proven optimum
};

/// Parses the table; errors name the source and line (ParseError).
Result<std::map<std::string, BestKnown>> ParseBestKnownTable(const std::string& text, const std::string& source);
Result<std::map<std::string, BestKnown>> ReadBestKnownTable(const std::string& path);

}  // namespace airhunt::sop
