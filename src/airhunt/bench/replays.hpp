#pragma once
/// @file
/// Replays of a benchmark sweep (`airhunt bench --replays`): run 0 of every (episode, method) is
/// recorded by replay::EpisodeRecorder into DIR/replays/<episode>-<method>.replay.gz. A replay is
/// written under a temporary name and renamed once its end record is on disk, so a killed sweep
/// leaves no half file under the final name and a resumed sweep records the run again (its row
/// was not stored either). `bench merge` copies the shards' replays (MergeReplays), and the
/// report draws top-down figures from them (SelectFigureRuns, WriteReplayFigures).
///
/// Size: a paper-suite episode's replay is a few MB (docs/bench.md has measured figures), so
/// replays are off by default.

#include <string>
#include <vector>

#include "airhunt/bench/store.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/core/output_file.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/replay/episode_recorder.hpp"
#include "airhunt/replay/figure.hpp"

namespace airhunt::bench {

inline constexpr const char* kReplayDirName = "replays";
inline constexpr const char* kFigureDirName = "figures";
/// Suffix of a replay being written (renamed away when complete): the one of core/output_file.hpp.
inline constexpr const char* kReplayTempSuffix = kTemporarySuffix;

struct SweepReplayOptions {
  bool enabled = false;  ///< record replays (off by default: a few MB per run)
  /// Record runs whose index is below this (1: run 0 only, the brief's choice: one replay per
  /// episode and method is enough to look at, and all runs would triple the size).
  int runs = 1;
  replay::RecorderOptions recorder;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, SweepReplayOptions& o);

/// "<episode>-<method>.replay.gz".
[[nodiscard]] std::string ReplayFileName(const std::string& episode_id, const std::string& method);
/// results_dir/replays/<episode>-<method>.replay.gz.
[[nodiscard]] std::string ReplayPath(const std::string& results_dir, const std::string& episode_id,
                                     const std::string& method);

/// Removes temporaries a killed sweep left in results_dir/replays (their runs are rerun).
/// Returns how many were removed.
int RemoveReplayTemporaries(const std::string& results_dir);

/// Copies every complete replay of the input directories' replays/ into out/replays/ (a replay
/// already there is kept: the shards of one sweep record disjoint runs). Returns the number
/// copied. Errors: kIoError naming the file.
[[nodiscard]] Result<int> MergeReplays(const std::string& out, const std::vector<std::string>& inputs);

/// One figure of the report: a stored run whose replay exists.
struct FigureRun {
  std::string family;
  std::string episode_id;
  std::string method;
  bool success = false;
  std::string outcome;   ///< failure reason name
  double dtg_m = 0.0;
  std::string replay_path;
  std::string png_name;  ///< file name inside the figures directory
  std::string error;     ///< set by WriteReplayFigures when this figure failed
};

/// Per family (in name order), for the first method of `method_order` that has replays: the
/// first successful and the first failed run 0 (episode id order) whose replay exists in
/// results_dir/replays, or whatever of the two exists.
[[nodiscard]] std::vector<FigureRun> SelectFigureRuns(const std::vector<RunRecord>& rows,
                                                      const std::vector<std::string>& method_order,
                                                      const std::string& results_dir);

/// Renders each run's top-down figure (replay::WriteTopDownFigure) into figures_dir/png_name.
/// A replay that does not read or a figure that cannot be written does not stop the others:
/// its FigureRun::error says why (and the markdown shows it instead of the image).
/// Errors: figures_dir cannot be created.
[[nodiscard]] Status WriteReplayFigures(std::vector<FigureRun>* runs, const std::string& figures_dir,
                                        const replay::FigureOptions& options = {});

/// The report's "Trajectories" section: the figures with captions (episode, method, outcome,
/// DTG), or, without replays, how to get them.
[[nodiscard]] std::string FiguresMarkdown(const std::vector<FigureRun>& runs, bool have_replays);

}  // namespace airhunt::bench
