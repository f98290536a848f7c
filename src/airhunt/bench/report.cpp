#include "airhunt/bench/report.hpp"

#define STB_IMAGE_WRITE_STATIC  // keep stb's symbols private to this file
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "airhunt/bench/replays.hpp"
#include "airhunt/core/output_file.hpp"
#include "airhunt/bench/runner.hpp"

namespace airhunt::bench {
namespace {

/// t_{0.975} for 1..30 degrees of freedom; 1.96 beyond.
double TQuantile975(int dof) {
  static constexpr std::array<double, 30> kT = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                                2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                                2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  return dof <= 30 ? kT[static_cast<std::size_t>(dof - 1)] : 1.96;
}

/// The paper's Table I/II numbers (SR, OSR, SPL in %, DTG m, FT s), for comparison in report.md.
struct PaperRow {
  const char* method;
  double sr, osr, spl, dtg, ft;
};
constexpr std::array<PaperRow, 6> kPaper = {{{"airhunt", 73.1, 80.5, 42.0, 11.6, 120.8},
                                             {"rec-task1", 59.3, 68.8, 40.7, 25.6, 128.7},
                                             {"rec-task2", 31.2, 38.4, 12.5, 65.1, 135.6},
                                             {"value-greedy", 16.2, 18.3, 5.5, 105.6, 312.7},
                                             {"scalarization", 33.2, 38.9, 17.5, 54.2, 239.4},
                                             {"two-stage", 58.9, 63.4, 32.5, 21.4, 198.2}}};

const PaperRow* PaperRowOf(const std::string& method) {
  for (const PaperRow& r : kPaper) {
    if (method == r.method) return &r;
  }
  return nullptr;
}

GroupSummary Group(const std::string& method, const std::string& family, const std::vector<const RunRecord*>& rows) {
  GroupSummary g;
  g.method = method;
  g.family = family;
  g.n_runs = static_cast<int>(rows.size());
  std::vector<double> sr, osr, spl, dtg, ft;
  std::map<std::string, std::vector<double>> timings;
  double queries = 0.0;
  for (const RunRecord* r : rows) {
    sr.push_back(r->metrics.success ? 1.0 : 0.0);
    osr.push_back(r->metrics.oracle_success ? 1.0 : 0.0);
    spl.push_back(r->metrics.spl);
    dtg.push_back(r->metrics.dtg_m);
    ft.push_back(r->metrics.ft_s);
    ++g.failures[static_cast<std::size_t>(r->metrics.failure)];
    for (const auto& [k, v] : r->timings_ms) timings[k].push_back(v);
    queries += r->vlm_queries;
    g.wall_s += r->wall_s;
  }
  const auto count = [](const std::vector<double>& v) { return static_cast<int>(std::count(v.begin(), v.end(), 1.0)); };
  g.sr = ProportionWithCi(count(sr), g.n_runs);
  g.osr = ProportionWithCi(count(osr), g.n_runs);
  g.spl = MeanWithCi(spl, 0.0, 1.0);
  g.dtg_m = MeanWithCi(dtg, 0.0);
  g.ft_s = MeanWithCi(ft, 0.0);
  for (const auto& [k, v] : timings) g.timings_ms[k] = MeanWithCi(v, 0.0);
  std::map<std::string, std::vector<double>> signal;
  for (const RunRecord* r : rows) {
    for (const auto& [k, v] : r->value_signal) signal[k].push_back(v);
  }
  for (const auto& [k, v] : signal) g.value_signal[k] = MeanWithCi(v);
  g.mean_vlm_queries = rows.empty() ? 0.0 : queries / static_cast<double>(rows.size());
  return g;
}

// "mean [lo, hi]": the interval is clipped to the metric's range and so may be asymmetric.
std::string Pct(const MeanCi& m) {
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", 100.0 * m.mean, 100.0 * m.lo, 100.0 * m.hi);
}
std::string Num(const MeanCi& m) { return fmt::format("{:.1f} [{:.1f}, {:.1f}]", m.mean, m.lo, m.hi); }

std::string MetricsRow(const GroupSummary& g, const std::string& label) {
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", label, g.n_runs, Pct(g.sr), Pct(g.osr), Pct(g.spl),
                     Num(g.dtg_m), Num(g.ft_s));
}

constexpr const char* kMetricsHeader =
    "| method | runs | SR % | OSR % | SPL % | DTG m | FT s |\n|---|---:|---:|---:|---:|---:|---:|\n";

std::string PaperColumns(const std::string& method) {
  const PaperRow* p = PaperRowOf(method);
  if (p == nullptr) return "";
  return fmt::format("| {} (paper) | — | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", method, p->sr, p->osr, p->spl,
                     p->dtg, p->ft);
}

}  // namespace

MeanCi MeanWithCi(const std::vector<double>& v, double lower_bound, double upper_bound) {
  MeanCi out;
  out.n = static_cast<int>(v.size());
  if (v.empty()) return out;
  double sum = 0.0;
  for (double x : v) sum += x;
  out.mean = sum / static_cast<double>(v.size());
  out.lo = out.hi = out.mean;
  if (v.size() < 2) return out;
  double ss = 0.0;
  for (double x : v) ss += (x - out.mean) * (x - out.mean);
  const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  const double half = TQuantile975(static_cast<int>(v.size()) - 1) * sd / std::sqrt(static_cast<double>(v.size()));
  out.lo = std::max(lower_bound, out.mean - half);
  out.hi = std::min(upper_bound, out.mean + half);
  out.ci95 = 0.5 * (out.hi - out.lo);
  return out;
}

MeanCi ProportionWithCi(int successes, int trials) {
  MeanCi out;
  out.n = std::max(0, trials);
  if (trials <= 0) return out;
  constexpr double kZ = 1.959964;
  const double n = trials;
  const double p = successes / n;
  const double denom = 1.0 + kZ * kZ / n;
  const double centre = (p + kZ * kZ / (2.0 * n)) / denom;
  const double half = kZ * std::sqrt(p * (1.0 - p) / n + kZ * kZ / (4.0 * n * n)) / denom;
  out.mean = p;
  out.lo = std::max(0.0, centre - half);
  out.hi = std::min(1.0, centre + half);
  out.ci95 = 0.5 * (out.hi - out.lo);
  return out;
}

double McNemarExactP(int b, int c) {
  const int n = b + c;
  if (n == 0) return 1.0;
  // 2 * P(X <= min(b, c)) for X ~ Binomial(n, 1/2), summed in logs (n may be in the hundreds).
  const int k_max = std::min(b, c);
  double tail = 0.0;
  for (int k = 0; k <= k_max; ++k) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) - n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

namespace {
PairedSuccess Pair(const std::string& first, const std::string& second, const std::vector<RunRecord>& rows) {
  PairedSuccess p;
  p.first = first;
  p.second = second;
  std::map<std::pair<std::string, int>, bool> of_first;
  for (const RunRecord& r : rows) {
    if (r.key.method == first) of_first[{r.key.episode_id, r.key.run}] = r.metrics.success;
  }
  for (const RunRecord& r : rows) {
    if (r.key.method != second) continue;
    const auto it = of_first.find({r.key.episode_id, r.key.run});
    if (it == of_first.end()) continue;
    ++p.pairs;
    if (it->second && !r.metrics.success) ++p.only_first;
    if (!it->second && r.metrics.success) ++p.only_second;
  }
  p.p_value = McNemarExactP(p.only_first, p.only_second);
  return p;
}
}  // namespace

BenchSummary Summarize(const StoreIdentity& identity, const std::vector<RunRecord>& rows) {
  BenchSummary s;
  s.identity = identity;
  std::vector<std::string> methods;
  for (const std::string& m : KnownMethods()) {
    if (std::any_of(rows.begin(), rows.end(), [&](const RunRecord& r) { return r.key.method == m; })) methods.push_back(m);
  }
  for (const RunRecord& r : rows) {  // methods a newer airhunt knows, kept after the known ones
    if (std::find(methods.begin(), methods.end(), r.key.method) == methods.end()) methods.push_back(r.key.method);
  }
  std::set<std::string> families;
  for (const RunRecord& r : rows) families.insert(r.family);
  for (const std::string& m : methods) {
    std::vector<const RunRecord*> mine;
    for (const RunRecord& r : rows) {
      if (r.key.method == m) mine.push_back(&r);
    }
    s.methods.push_back(Group(m, "", mine));
    for (const std::string& f : families) {
      std::vector<const RunRecord*> fam;
      for (const RunRecord* r : mine) {
        if (r->family == f) fam.push_back(r);
      }
      if (!fam.empty()) s.per_family.push_back(Group(m, f, fam));
    }
  }
  const auto present = [&](const std::string& m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  if (present("airhunt")) {
    for (const std::string& m : methods) {
      if (m != "airhunt") s.paired.push_back(Pair("airhunt", m, rows));
    }
  }
  // Table II's ladder: each rung against the one below it.
  const std::vector<std::string> ladder = {"two-stage", "scalarization", "value-greedy"};
  for (std::size_t i = 0; i + 1 < ladder.size(); ++i) {
    if (present(ladder[i]) && present(ladder[i + 1])) s.paired.push_back(Pair(ladder[i], ladder[i + 1], rows));
  }
  return s;
}

nlohmann::json SummaryToJson(const BenchSummary& s) {
  nlohmann::json methods = nlohmann::json::object();
  auto group_json = [](const GroupSummary& g) {
    nlohmann::json failures = nlohmann::json::object();
    for (int i = 0; i < sim::kFailureReasonCount; ++i) {
      failures[sim::FailureReasonName(static_cast<sim::FailureReason>(i))] = g.failures[static_cast<std::size_t>(i)];
    }
    nlohmann::json timings = nlohmann::json::object();
    for (const auto& [k, v] : g.timings_ms) timings[k] = {{"mean", v.mean}, {"ci95", v.ci95}};
    nlohmann::json signal = nlohmann::json::object();
    for (const auto& [k, v] : g.value_signal) signal[k] = {{"mean", v.mean}, {"ci95", v.ci95}, {"n", v.n}};
    nlohmann::json j{{"n_runs", g.n_runs},
                     {"failures", failures},
                     {"timings_ms", timings},
                     {"value_signal", signal},
                     {"mean_vlm_queries", g.mean_vlm_queries},
                     {"wall_s", g.wall_s}};
    // "<metric>", "<metric>_ci95" (half width) and the interval itself, "<metric>_ci95_lo/_hi".
    for (const auto& [name, m] : {std::pair{"sr", &g.sr}, std::pair{"osr", &g.osr}, std::pair{"spl", &g.spl},
                                  std::pair{"dtg_m", &g.dtg_m}, std::pair{"ft_s", &g.ft_s}}) {
      const std::string key = name;
      j[key] = m->mean;
      j[key + "_ci95"] = m->ci95;
      j[key + "_ci95_lo"] = m->lo;
      j[key + "_ci95_hi"] = m->hi;
    }
    return j;
  };
  for (const GroupSummary& g : s.methods) methods[g.method] = group_json(g);
  nlohmann::json families = nlohmann::json::object();
  for (const GroupSummary& g : s.per_family) families[g.family][g.method] = group_json(g);
  nlohmann::json paired = nlohmann::json::array();
  for (const PairedSuccess& p : s.paired) {
    paired.push_back({{"first", p.first},
                      {"second", p.second},
                      {"pairs", p.pairs},
                      {"only_first", p.only_first},
                      {"only_second", p.only_second},
                      {"mcnemar_p", p.p_value}});
  }
  return {{"suite", s.identity.suite},
          {"suite_seed", s.identity.suite_seed},
          {"suite_hash", s.identity.suite_hash},
          {"config_hash", s.identity.config_hash},
          {"methods", methods},
          {"families", families},
          {"paired_success", paired}};
}

std::string ReportMarkdown(const BenchSummary& s) {
  std::string md = fmt::format("# AirHunt benchmark report\n\nSuite `{}`, seed {}, suite hash `{}`, config hash `{}`.\n"
                               "Means with 95 % confidence intervals [lo, hi] over runs: Wilson score for SR and OSR, Student t "
                               "clipped to the metric's range for SPL, DTG and FT. SR, OSR and SPL in %.\n\n",
                               s.identity.suite, s.identity.suite_seed, s.identity.suite_hash, s.identity.config_hash);
  // diagnostics.oracle_value (harness/oracle_value_vlm.hpp): Task 1 from ground truth. Say so first.
  for (const GroupSummary& g : s.methods) {
    if (const auto it = g.value_signal.find("oracle_value_answers"); it != g.value_signal.end() && it->second.mean > 0.0) {
      md += fmt::format("**GROUND TRUTH: `{}` ran with `diagnostics.oracle_value`** — its Task 1 answers came from the "
                        "target's true bearing (a diagnostic upper bound on the value signal, not a method result).\n\n",
                        g.method);
    }
  }
  md += "## Overall\n\n";
  md += kMetricsHeader;
  for (const GroupSummary& g : s.methods) md += MetricsRow(g, g.method);
  for (const GroupSummary& g : s.methods) md += PaperColumns(g.method);

  md += "\n## Ablation (paper Table II)\n\n";
  md += kMetricsHeader;
  bool any = false;
  for (const std::string& m : AblationMethods()) {
    for (const GroupSummary& g : s.methods) {
      if (g.method != m) continue;
      md += MetricsRow(g, g.method) + PaperColumns(g.method);
      any = true;
    }
  }
  if (!any) md += "| (no ablation method in this store) | | | | | | |\n";

  md += "\n## Paired success (McNemar, exact, two-sided)\n\n"
        "Runs paired by (episode, run). A claim that one method beats another needs p < 0.01 here, "
        "not non-overlapping intervals above.\n\n";
  if (s.paired.empty()) {
    md += "No two methods share episodes in this store.\n";
  } else {
    md += "| first | second | pairs | only first | only second | p |\n|---|---|---:|---:|---:|---:|\n";
    for (const PairedSuccess& p : s.paired) {
      md += fmt::format("| {} | {} | {} | {} | {} | {:.3g} |\n", p.first, p.second, p.pairs, p.only_first,
                        p.only_second, p.p_value);
    }
  }

  md += "\n## Value signal (means over the runs that define each figure, n in brackets)\n\n"
        "AUROC of the value map at the target's surroundings (voxels within 10 m of its box) against every "
        "other observed voxel: after the first Task-1 answer and at the end (0.5 = no signal). Bearing: the "
        "same AUROC for the voxels within 30 degrees of the start-to-target bearing, 30 s in (does the map "
        "point the right way before the target's surroundings are seen?) and at the end. Precedence: "
        "share of plans whose cluster values differ by more than rho (SGCP then orders by value). Spread: "
        "median over plans of max - min cluster value.\n\n"
        "| method | AUROC first | AUROC end | bearing AUROC 30 s | bearing AUROC end | precedence share | "
        "value spread | value std |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const GroupSummary& g : s.methods) {
    const auto cell = [&](const char* key) {
      const auto it = g.value_signal.find(key);
      return it == g.value_signal.end() ? std::string("—") : fmt::format("{:.3f} ({})", it->second.mean, it->second.n);
    };
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", g.method, cell("auroc_first"), cell("auroc_end"),
                      cell("bearing_auroc_init"), cell("bearing_auroc_end"), cell("precedence_share"),
                      cell("value_spread_median"), cell("value_std_median"));
  }

  md += "\n## Computation time (mean ms per update / planning iteration)\n\n";
  std::set<std::string> keys;
  for (const GroupSummary& g : s.per_family) {
    for (const auto& [k, v] : g.timings_ms) keys.insert(k);
  }
  if (keys.empty()) {
    md += "No component timings were recorded.\n";
  } else {
    md += "| method | family |";
    for (const auto& k : keys) md += " " + k + " |";
    md += "\n|---|---|";
    for (std::size_t i = 0; i < keys.size(); ++i) md += "---:|";
    md += "\n";
    for (const GroupSummary& g : s.per_family) {
      md += fmt::format("| {} | {} |", g.method, g.family);
      for (const auto& k : keys) {
        const auto it = g.timings_ms.find(k);
        md += it == g.timings_ms.end() ? " — |" : fmt::format(" {:.2f} |", it->second.mean);
      }
      md += "\n";
    }
  }

  md += "\n## Per family\n\n| family | method | runs | SR % | OSR % | SPL % | DTG m | FT s |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const GroupSummary& g : s.per_family) md += "| " + g.family + " " + MetricsRow(g, g.method);

  md += "\n## Failure breakdown\n\n![failure breakdown](failure_breakdown.png)\n\n"
        "Bars top to bottom follow the table; segments left to right: success (green), collision (red), "
        "max_steps (orange), wrong_object (purple), timeout (grey).\n\n| method |";
  for (int i = 0; i < sim::kFailureReasonCount; ++i) md += fmt::format(" {} |", sim::FailureReasonName(static_cast<sim::FailureReason>(i)));
  md += "\n|---|---:|---:|---:|---:|---:|\n";
  for (const GroupSummary& g : s.methods) {
    md += "| " + g.method + " |";
    for (int c : g.failures) md += fmt::format(" {} |", c);
    md += "\n";
  }
  return md;
}

std::array<std::uint8_t, 3> Image::At(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

std::array<std::uint8_t, 3> FailureColour(sim::FailureReason reason) {
  switch (reason) {
    case sim::FailureReason::kSuccess: return {46, 160, 67};
    case sim::FailureReason::kCollision: return {214, 39, 40};
    case sim::FailureReason::kMaxSteps: return {255, 127, 14};
    case sim::FailureReason::kWrongObject: return {148, 103, 189};
    case sim::FailureReason::kTimeout: return {127, 127, 127};
  }
  return {0, 0, 0};
}

Image FailureChart(const BenchSummary& s) {
  Image img;
  img.width = kChartWidth;
  const int rows = std::max<int>(1, static_cast<int>(s.methods.size()));
  img.height = kChartMargin + rows * (kChartBarHeight + kChartMargin);
  img.rgb.assign(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3, 255);
  auto fill = [&](int x0, int x1, int y0, int y1, const std::array<std::uint8_t, 3>& c) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x));
        img.rgb[i] = c[0];
        img.rgb[i + 1] = c[1];
        img.rgb[i + 2] = c[2];
      }
    }
  };
  const int bar_width = img.width - 2 * kChartMargin;
  for (std::size_t m = 0; m < s.methods.size(); ++m) {
    const GroupSummary& g = s.methods[m];
    const int y0 = kChartMargin + static_cast<int>(m) * (kChartBarHeight + kChartMargin);
    if (g.n_runs == 0) continue;
    // Cumulative rounding: segment edges are round(cumulative fraction), so the widths add up.
    int cumulative = 0;
    for (int r = 0; r < sim::kFailureReasonCount; ++r) {
      const int x0 = kChartMargin + static_cast<int>(std::lround(static_cast<double>(cumulative) * bar_width / g.n_runs));
      cumulative += g.failures[static_cast<std::size_t>(r)];
      const int x1 = kChartMargin + static_cast<int>(std::lround(static_cast<double>(cumulative) * bar_width / g.n_runs));
      fill(x0, x1, y0, y0 + kChartBarHeight, FailureColour(static_cast<sim::FailureReason>(r)));
    }
  }
  return img;
}

Result<BenchSummary> WriteReport(const std::string& dir, const std::string& out_dir) {
  auto store = Store::OpenExisting(dir);
  if (!store.ok()) return store.status();
  auto rows = (*store)->ReadAll();
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return InvalidArgument(fmt::format("results store in '{}' has no runs to report", dir));
  BenchSummary summary = Summarize((*store)->identity(), *rows);
  const std::filesystem::path out = out_dir.empty() ? std::filesystem::path(dir) : std::filesystem::path(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return IoError(fmt::format("cannot create '{}': {}", out.string(), ec.message()));
  auto write = [](const std::filesystem::path& p, const std::string& text) {
    return WriteFileAtomically(p.string(), text);
  };
  // Trajectory figures from the sweep's replays (--replays), when it recorded any.
  std::error_code replay_ec;
  const bool have_replays = std::filesystem::is_directory(std::filesystem::path(dir) / kReplayDirName, replay_ec);
  std::vector<FigureRun> figures;
  if (have_replays) {
    std::vector<std::string> order;
    for (const GroupSummary& g : summary.methods) order.push_back(g.method);
    figures = SelectFigureRuns(*rows, order, dir);
    AIRHUNT_RETURN_IF_ERROR(WriteReplayFigures(&figures, (out / kFigureDirName).string()));
  }
  AIRHUNT_RETURN_IF_ERROR(write(out / "report.md", ReportMarkdown(summary) + FiguresMarkdown(figures, have_replays)));
  const std::string summary_json = SummaryToJson(summary).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  AIRHUNT_RETURN_IF_ERROR(write(out / "summary.json", summary_json + "\n"));
  const Image chart = FailureChart(summary);
  const std::string png = (out / "failure_breakdown.png").string();
  // Encoded in memory: stbi_write_png's own file output ignores write errors.
  std::string png_bytes;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png_bytes, chart.width, chart.height, 3, chart.rgb.data(), chart.width * 3) ==
      0) {
    return Internal(fmt::format("cannot encode PNG '{}'", png));
  }
  AIRHUNT_RETURN_IF_ERROR(WriteFileAtomically(png, png_bytes));
  return summary;
}

}  // namespace airhunt::bench
