// Writes synthetic replays for the viewer's browser test (web/test/): a complete one over a small
// generated world, a killed run's prefix (no gzip trailer) and a file cut in half.
//   replay_fixture OUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "airhunt/replay/writer.hpp"
#include "synthetic_episode.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace airhunt::replay;
  if (argc != 2) {
    std::fprintf(stderr, "usage: replay_fixture OUT_DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  ReplayHeader h = testing::SyntheticHeader();
  h.world_family = "neighborhood";
  h.world_seed = 3;
  h.world_size_m = 120.0;
  testing::SyntheticSizes sizes;
  sizes.voxels_per_delta = 1500;
  const std::string good = (dir / "good.replay.gz").string();
  {
    auto w = ReplayWriter::Open(good, h);
    if (!w.ok() || !testing::WriteSyntheticEpisode(&*w, sizes).ok()) return 1;
  }
  {
    auto w = ReplayWriter::Open((dir / "live.replay.gz").string(), h);
    if (!w.ok() || !testing::WriteSyntheticEpisode(&*w, sizes, false).ok()) return 1;
    fs::copy_file(dir / "live.replay.gz", dir / "killed.replay.gz", fs::copy_options::overwrite_existing);
  }
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream((dir / "cut.replay.gz").string(), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream((dir / "garbage.replay.gz").string(), std::ios::binary) << "this is not a replay\n";
  std::printf("%s\n", dir.string().c_str());
  return 0;
}
