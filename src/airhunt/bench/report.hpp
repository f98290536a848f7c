#pragma once
/// @file
/// Summaries and reports of a results store (paper §VI): per method and per (method, family) the
/// means of SR, OSR, SPL, DTG and FT with 95 % confidence intervals (Wilson for the rates SR/OSR,
/// Student t clipped to the metric's range for the others), run
/// counts and the failure breakdown; the per-component computation times. `WriteReport` writes
/// report.md (overall, ablation, computation-time, per-family and failure tables, the paper's
/// numbers alongside), summary.json and failure_breakdown.png (stacked bars, drawn here).

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/bench/store.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/sim/metrics.hpp"

namespace airhunt::bench {

/// A mean and its 95 % confidence interval [lo, hi]. The interval is kept inside the metric's
/// range (SR in [0, 1], DTG >= 0, ...), so it need not be symmetric about the mean; `ci95` is its
/// half width (hi - lo) / 2, the figure summary.json and the tables report as "±".
struct MeanCi {
  double mean = 0.0;
  double ci95 = 0.0;  ///< (hi - lo) / 2; 0 with fewer than two runs
  double lo = 0.0;
  double hi = 0.0;
  int n = 0;          ///< how many values (runs) it was computed from
};

/// Mean and Student-t 95 % interval mean ± t_{0.975, n-1} · s / sqrt(n), clipped to
/// [lower_bound, upper_bound] (the range the metric can take).
[[nodiscard]] MeanCi MeanWithCi(const std::vector<double>& values,
                                double lower_bound = -std::numeric_limits<double>::infinity(),
                                double upper_bound = std::numeric_limits<double>::infinity());

/// A success rate with the Wilson score 95 % interval (z = 1.96): inside [0, 1] by construction
/// and still informative at 0 or n successes, where the normal/t interval collapses to a point.
[[nodiscard]] MeanCi ProportionWithCi(int successes, int trials);

struct GroupSummary {
  std::string method;
  std::string family;  ///< "" for all families
  int n_runs = 0;
  MeanCi sr, osr, spl, dtg_m, ft_s;  ///< sr/osr/spl as fractions in [0, 1]
  std::array<int, sim::kFailureReasonCount> failures{};
  std::map<std::string, MeanCi> timings_ms;
  /// The runs' value-signal figures (RunRecord::value_signal), each over the runs that define it.
  std::map<std::string, MeanCi> value_signal;
  double mean_vlm_queries = 0.0;
  double wall_s = 0.0;  ///< total wall time of the runs
};

/// Success of two methods paired per (episode, run), with McNemar's exact test: of the pairs
/// where they differ, `only_first` were solved by the first method alone, `only_second` by the
/// second; p is the two-sided binomial probability of a split at least this uneven under
/// H0 "either method equally likely to be the one that succeeds".
struct PairedSuccess {
  std::string first, second;
  int pairs = 0;
  int only_first = 0;
  int only_second = 0;
  double p_value = 1.0;
};
/// McNemar's exact two-sided p for b and c discordant pairs.
[[nodiscard]] double McNemarExactP(int b, int c);

struct BenchSummary {
  StoreIdentity identity;
  std::vector<GroupSummary> methods;     ///< one per method, in KnownMethods() order
  std::vector<GroupSummary> per_family;  ///< one per (method, family)
  /// airhunt against every other method present (when airhunt is), then each ablation against the
  /// next lower rung of the paper's Table II ladder.
  std::vector<PairedSuccess> paired;
};

[[nodiscard]] BenchSummary Summarize(const StoreIdentity& identity, const std::vector<RunRecord>& rows);

/// summary.json: {"suite", ..., "methods": {"airhunt": {"sr", "sr_ci95", ..., "n_runs", "failures": {...}}}}.
[[nodiscard]] nlohmann::json SummaryToJson(const BenchSummary& summary);
[[nodiscard]] std::string ReportMarkdown(const BenchSummary& summary);

/// RGB image of the failure breakdown: one horizontal bar per method (in summary order), split
/// into failure reasons in FailureReason order, widths proportional to counts.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  [[nodiscard]] std::array<std::uint8_t, 3> At(int x, int y) const;
};
inline constexpr int kChartWidth = 640;
inline constexpr int kChartBarHeight = 24;
inline constexpr int kChartMargin = 12;
[[nodiscard]] Image FailureChart(const BenchSummary& summary);
/// Colour of each failure reason in the chart.
[[nodiscard]] std::array<std::uint8_t, 3> FailureColour(sim::FailureReason reason);

/// Reads the store in `dir` and writes report.md, summary.json and failure_breakdown.png there
/// (or in `out_dir` when not empty). When `dir` has replays (sweep run with --replays), also the
/// top-down figures of replays.hpp's SelectFigureRuns into figures/*.png, embedded in report.md
/// with captions; without, report.md says how to get them. Returns the summary.
[[nodiscard]] Result<BenchSummary> WriteReport(const std::string& dir, const std::string& out_dir = "");

}  // namespace airhunt::bench
