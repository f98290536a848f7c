// The replay format's size budget (issue 10), end to end through the writer and reader.
// Labelled integration: it writes and reads ~25 MB of JSON (seconds in Release, minutes under ASan).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/writer.hpp"
#include "synthetic_episode.hpp"

namespace airhunt::replay {
namespace {

namespace fs = std::filesystem;

// The format's size budget (issue 10): a 300 s episode, with value deltas as large as a
// keyframe update's frustum (about 12 000 voxels of 0.4 m within 10 m every 2 s), must stay
// under 20 MB.
TEST(ReplaySize, ThreeHundredSecondEpisodeFitsTheSizeBudget) {
  const std::string path = (fs::temp_directory_path() / "airhunt_replay_size_test.replay.gz").string();
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  testing::SyntheticSizes sizes;
  sizes.duration_s = 300.0;
  sizes.voxels_per_delta = 12000;
  sizes.frames = 30;
  sizes.frame_width = 160;
  sizes.frame_height = 92;
  ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, sizes).ok());
  const auto bytes = fs::file_size(path);
  RecordProperty("replay_bytes", std::to_string(bytes));
  std::printf("300 s synthetic episode: %zu records, %zu bytes uncompressed, %ju bytes on disk\n", w->records_written(),
              w->uncompressed_bytes(), static_cast<std::uintmax_t>(bytes));
  EXPECT_LT(bytes, 20u * 1000u * 1000u);
  auto log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->values.size(), 150u);
  fs::remove(path);
}

}  // namespace
}  // namespace airhunt::replay
