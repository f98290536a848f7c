#include "airhunt/bench/replays.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "airhunt/replay/reader.hpp"

namespace airhunt::bench {

namespace fs = std::filesystem;

std::string SweepReplayOptions::Validate() const {
  if (runs < 1) return FieldError("runs", runs, "must be >= 1");
  if (std::string why = recorder.Validate(); !why.empty()) return "recorder." + why;
  return "";
}

void VisitFields(FieldVisitor& v, SweepReplayOptions& o) {
  v.Field("enabled", &o.enabled, "record replays of the sweep's runs");
  v.Field("runs", &o.runs, "record runs whose index is below this");
  v.Section("recorder", &o.recorder, "what a replay keeps");
}

std::string ReplayFileName(const std::string& episode_id, const std::string& method) {
  return episode_id + "-" + method + ".replay.gz";
}

std::string ReplayPath(const std::string& results_dir, const std::string& episode_id, const std::string& method) {
  return (fs::path(results_dir) / kReplayDirName / ReplayFileName(episode_id, method)).string();
}

int RemoveReplayTemporaries(const std::string& results_dir) {
  const fs::path dir = fs::path(results_dir) / kReplayDirName;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  int removed = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.ends_with(kReplayTempSuffix) && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

Result<int> MergeReplays(const std::string& out, const std::vector<std::string>& inputs) {
  const fs::path out_dir = fs::path(out) / kReplayDirName;
  int copied = 0;
  for (const std::string& in : inputs) {
    const fs::path dir = fs::path(in) / kReplayDirName;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      if (e.path().filename().string().ends_with(".replay.gz")) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (!files.empty()) {
      fs::create_directories(out_dir, ec);
      if (ec) return IoError(fmt::format("cannot create '{}': {}", out_dir.string(), ec.message()));
    }
    for (const fs::path& f : files) {
      const fs::path target = out_dir / f.filename();
      if (fs::exists(target, ec) || fs::equivalent(f, target, ec)) continue;
      // Copy under a temporary name, then rename: a killed merge leaves no half replay either.
      const fs::path tmp = target.string() + kReplayTempSuffix;
      fs::copy_file(f, tmp, fs::copy_options::overwrite_existing, ec);
      if (!ec) fs::rename(tmp, target, ec);
      if (ec) return IoError(fmt::format("cannot copy replay '{}' to '{}': {}", f.string(), target.string(), ec.message()));
      ++copied;
    }
  }
  return copied;
}

std::vector<FigureRun> SelectFigureRuns(const std::vector<RunRecord>& rows, const std::vector<std::string>& method_order,
                                        const std::string& results_dir) {
  std::error_code ec;
  auto has_replay = [&](const RunRecord& r) {
    return r.key.run == 0 && fs::exists(ReplayPath(results_dir, r.key.episode_id, r.key.method), ec);
  };
  std::string method;
  for (const std::string& m : method_order) {
    if (std::any_of(rows.begin(), rows.end(), [&](const RunRecord& r) { return r.key.method == m && has_replay(r); })) {
      method = m;
      break;
    }
  }
  if (method.empty()) return {};
  std::vector<const RunRecord*> mine;
  for (const RunRecord& r : rows) {
    if (r.key.method == method && has_replay(r)) mine.push_back(&r);
  }
  std::sort(mine.begin(), mine.end(), [](const RunRecord* a, const RunRecord* b) { return a->key < b->key; });
  std::set<std::string> families;
  for (const RunRecord* r : mine) families.insert(r->family);
  std::vector<FigureRun> out;
  for (const std::string& family : families) {
    for (const bool want_success : {true, false}) {
      for (const RunRecord* r : mine) {
        if (r->family != family || r->metrics.success != want_success) continue;
        FigureRun f;
        f.family = family;
        f.episode_id = r->key.episode_id;
        f.method = method;
        f.success = r->metrics.success;
        f.outcome = sim::FailureReasonName(r->metrics.failure);
        f.dtg_m = r->metrics.dtg_m;
        f.replay_path = ReplayPath(results_dir, r->key.episode_id, method);
        f.png_name = fmt::format("{}-{}.png", r->key.episode_id, method);
        out.push_back(std::move(f));
        break;
      }
    }
  }
  return out;
}

Status WriteReplayFigures(std::vector<FigureRun>* runs, const std::string& figures_dir,
                          const replay::FigureOptions& options) {
  if (runs->empty()) return Status::Ok();
  std::error_code ec;
  fs::create_directories(figures_dir, ec);
  if (ec) return IoError(fmt::format("cannot create '{}': {}", figures_dir, ec.message()));
  replay::ReadOptions read;
  read.skip_frame_bytes = true;  // the figure draws no camera images
  for (FigureRun& r : *runs) {
    Result<replay::ReplayLog> log = replay::ReadReplay(r.replay_path, read);
    Status s = log.ok() ? replay::WriteTopDownFigure(*log, options, (fs::path(figures_dir) / r.png_name).string())
                        : log.status();
    if (!s.ok()) r.error = s.ToString();
  }
  return Status::Ok();
}

std::string FiguresMarkdown(const std::vector<FigureRun>& runs, bool have_replays) {
  std::string md = "\n## Trajectories\n\n";
  if (!have_replays || runs.empty()) {
    md += have_replays ? "The replays/ directory holds no replay of a stored run 0.\n"
                       : "No replays in this results directory. Rerun the sweep with `--replays` (same command and "
                         "`--out`: stored runs are skipped, so delete results.sqlite first or use a new directory) "
                         "to record run 0 of every episode and method into replays/ (a few MB each); this section "
                         "then shows a top-down figure per family.\n";
    return md;
  }
  md += fmt::format("Run 0 of method `{}`, one success and one failure per family where both exist: the world from "
                    "above, the value map (blue low, yellow high), the last planned tour (white), the flown "
                    "trajectory (magenta), the start (cyan) and the target (red ring).\n\n",
                    runs.front().method);
  for (const FigureRun& r : runs) {
    const std::string caption = fmt::format("{} ({}), method {}: {}, DTG {:.1f} m", r.episode_id, r.family, r.method,
                                            r.outcome, r.dtg_m);
    if (!r.error.empty()) {
      md += fmt::format("*{}*: no figure ({})\n\n", caption, r.error);
      continue;
    }
    md += fmt::format("![{}]({}/{})\n\n*{}*\n\n", caption, kFigureDirName, r.png_name, caption);
  }
  return md;
}

}  // namespace airhunt::bench
