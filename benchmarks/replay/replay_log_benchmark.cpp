// Writing and reading a synthetic 300 s episode (tests/replay/synthetic_episode.hpp): time, and
// the file size against the format's 20 MB budget (counter "file_MB").
#include <benchmark/benchmark.h>

#include <filesystem>

#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/writer.hpp"
#include "synthetic_episode.hpp"

namespace airhunt::replay {
namespace {

namespace fs = std::filesystem;

testing::SyntheticSizes Episode300s() {
  testing::SyntheticSizes s;
  s.duration_s = 300.0;
  s.voxels_per_delta = 12000;  // one keyframe frustum of 0.4 m voxels within 10 m, every 2 s
  s.frames = 30;
  s.frame_width = 160;
  s.frame_height = 92;
  return s;
}

const std::string& BenchPath() {
  static const std::string p = (fs::temp_directory_path() / "airhunt_bench_replay.replay.gz").string();
  return p;
}

void BM_WriteEpisode300s(benchmark::State& state) {
  std::size_t records = 0;
  for (auto _ : state) {
    auto w = ReplayWriter::Open(BenchPath(), testing::SyntheticHeader());
    if (!w.ok() || !testing::WriteSyntheticEpisode(&*w, Episode300s()).ok()) {
      state.SkipWithError("write failed");
      return;
    }
    records = w->records_written();
  }
  state.counters["records"] = static_cast<double>(records);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(BenchPath())) / 1e6;
}
BENCHMARK(BM_WriteEpisode300s)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ReadEpisode300s(benchmark::State& state) {
  {
    auto w = ReplayWriter::Open(BenchPath(), testing::SyntheticHeader());
    if (!w.ok() || !testing::WriteSyntheticEpisode(&*w, Episode300s()).ok()) {
      state.SkipWithError("write failed");
      return;
    }
  }
  for (auto _ : state) {
    auto log = ReadReplay(BenchPath());
    if (!log.ok()) {
      state.SkipWithError(log.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(log->values.size());
  }
  fs::remove(BenchPath());
}
BENCHMARK(BM_ReadEpisode300s)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace airhunt::replay

BENCHMARK_MAIN();
