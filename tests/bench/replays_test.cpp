// Sweep replays (replays.hpp): file names, merge, temporaries, and the report's figures on a
// tiny sweep whose episode function writes a small replay for run 0 (no world is simulated: the
// recording of real missions is covered by mission_episode_test).
#include "airhunt/bench/replays.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "airhunt/bench/report.hpp"
#include "airhunt/bench/runner.hpp"
#include "airhunt/replay/writer.hpp"
#include "bench_test_util.hpp"

namespace airhunt::bench {
namespace {

using ::testing::HasSubstr;
using testing::FreshDir;
using testing::TinySuite;
namespace fs = std::filesystem;

/// A 40 s straight flight from the episode's start, ending in `outcome`.
Status WriteTinyReplay(const std::string& path, const EpisodeSpec& e, const std::string& method, bool success) {
  replay::ReplayHeader h;
  h.instruction = e.instruction;
  h.method = method;
  h.target_box = Aabb(e.start.p_W + Vec3d(38, -1, -2.5), e.start.p_W + Vec3d(41, 1, -1));
  h.start_pose = e.start;
  fs::create_directories(fs::path(path).parent_path());
  auto w = replay::ReplayWriter::Open(path, h);
  if (!w.ok()) return w.status();
  for (int i = 0; i <= 40; ++i) {
    AIRHUNT_RETURN_IF_ERROR(w->Write(replay::PoseSample{double(i), PoseYaw{e.start.p_W + Vec3d(i, 0.5 * i, 0), 0.0}, Vec3d(1, 0.5, 0)}));
  }
  replay::EpisodeEnd end;
  end.t_s = 40;
  end.outcome = success ? "success" : "timeout";
  return w->Close(end);
}

/// Run 0 of each (episode, method) writes its replay; episodes 0 and 1 succeed, the others time out.
EpisodeFunction FakeWithReplays(const std::string& dir) {
  return [dir](const EpisodeSpec& e, const RunKey& key, std::uint64_t) -> Result<EpisodeRunOutput> {
    EpisodeRunOutput out;
    const bool success = e.id.back() == '0' || e.id.back() == '1';
    out.metrics.success = success;
    out.metrics.oracle_success = success;
    out.metrics.failure = success ? sim::FailureReason::kSuccess : sim::FailureReason::kTimeout;
    out.metrics.dtg_m = success ? 3.0 : 42.5;
    out.metrics.ft_s = 40;
    if (key.run == 0) {
      out.replay_path = ReplayPath(dir, e.id, key.method);
      AIRHUNT_RETURN_IF_ERROR(WriteTinyReplay(out.replay_path, e, key.method, success));
    }
    return out;
  };
}

TEST(SweepReplaysTest, NamesArePerEpisodeAndMethodUnderReplays) {
  EXPECT_EQ(ReplayFileName("venice-07", "rec-task2"), "venice-07-rec-task2.replay.gz");
  EXPECT_EQ(ReplayPath("/r", "venice-07", "airhunt"), "/r/replays/venice-07-airhunt.replay.gz");
  SweepReplayOptions o;
  EXPECT_FALSE(o.enabled);  // off by default: a paper sweep would hold hundreds of MB
  o.runs = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("runs = 0"));
}

TEST(SweepReplaysTest, TemporariesOfAKilledSweepAreRemovedAndCompleteReplaysKept) {
  const std::string dir = FreshDir("out");
  fs::create_directories(fs::path(dir) / kReplayDirName);
  std::ofstream(ReplayPath(dir, "a", "airhunt")) << "x";
  std::ofstream(ReplayPath(dir, "b", "airhunt") + kReplayTempSuffix) << "half";
  EXPECT_EQ(RemoveReplayTemporaries(dir), 1);
  EXPECT_TRUE(fs::exists(ReplayPath(dir, "a", "airhunt")));
  EXPECT_FALSE(fs::exists(ReplayPath(dir, "b", "airhunt") + kReplayTempSuffix));
  EXPECT_EQ(RemoveReplayTemporaries(FreshDir("none")), 0);
}

TEST(SweepReplaysTest, MergeCopiesTheShardsReplaysButNoTemporaries) {
  const std::string a = FreshDir("a");
  const std::string b = FreshDir("b");
  const std::string out = FreshDir("merged");
  fs::create_directories(fs::path(a) / kReplayDirName);
  fs::create_directories(fs::path(b) / kReplayDirName);
  std::ofstream(ReplayPath(a, "e1", "airhunt")) << "one";
  std::ofstream(ReplayPath(b, "e2", "airhunt")) << "two";
  std::ofstream(ReplayPath(b, "e3", "airhunt") + kReplayTempSuffix) << "half";
  auto copied = MergeReplays(out, {a, b});
  ASSERT_TRUE(copied.ok()) << copied.status().ToString();
  EXPECT_EQ(*copied, 2);
  std::ifstream f(ReplayPath(out, "e2", "airhunt"));
  std::string text;
  f >> text;
  EXPECT_EQ(text, "two");
  EXPECT_FALSE(fs::exists(ReplayPath(out, "e3", "airhunt")));
  EXPECT_FALSE(fs::exists(ReplayPath(out, "e3", "airhunt") + kReplayTempSuffix));
  auto again = MergeReplays(out, {a, b});  // merging twice copies nothing more
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);
}

TEST(SweepReplaysTest, FigureRunsAreOneSuccessAndOneFailurePerFamilyOfTheFirstMethod) {
  const std::string dir = FreshDir("out");
  const Suite suite = TinySuite(6);  // downtown-0,2,4 and venice-1,3,5
  auto store = Store::Open(dir, {"tiny", 11, "h", "c"});
  ASSERT_TRUE(store.ok());
  RunnerOptions o;
  o.methods = {"airhunt", "geometric"};
  o.runs = 2;
  SteadyClock clock;
  auto summary = RunSweep(suite, o, FakeWithReplays(dir), store->get(), clock, "test");
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_EQ(summary->replays, 12);  // run 0 of 6 episodes x 2 methods
  auto rows = (*store)->ReadAll();
  ASSERT_TRUE(rows.ok());
  const std::vector<FigureRun> dut = SelectFigureRuns(*rows, {"geometric", "airhunt"}, dir);
  ASSERT_EQ(dut.size(), 4u);
  for (const FigureRun& f : dut) EXPECT_EQ(f.method, "geometric");
  EXPECT_EQ(dut[0].episode_id, "downtown-0");
  EXPECT_TRUE(dut[0].success);
  EXPECT_EQ(dut[1].episode_id, "downtown-2");
  EXPECT_FALSE(dut[1].success);
  EXPECT_EQ(dut[1].outcome, "timeout");
  EXPECT_EQ(dut[2].episode_id, "venice-1");
  EXPECT_EQ(dut[3].episode_id, "venice-3");
  // A method without replays is passed over.
  fs::remove_all(fs::path(dir) / kReplayDirName);
  EXPECT_TRUE(SelectFigureRuns(*rows, {"geometric"}, dir).empty());
}

/// The PNGs report.md links to, read back as RGB.
struct Png {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

TEST(SweepReplaysTest, TheReportEmbedsFiguresThatShowTheTrajectory) {
  const std::string dir = FreshDir("out");
  const Suite suite = TinySuite(4);
  auto store = Store::Open(dir, {"tiny", 11, "h", "c"});
  ASSERT_TRUE(store.ok());
  RunnerOptions o;
  o.methods = {"airhunt"};
  o.runs = 1;
  SteadyClock clock;
  ASSERT_TRUE(RunSweep(suite, o, FakeWithReplays(dir), store->get(), clock, "test").ok());
  store->reset();
  auto summary = WriteReport(dir);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  std::ifstream f(fs::path(dir) / "report.md");
  std::stringstream md;
  md << f.rdbuf();
  const std::string text = md.str();
  EXPECT_THAT(text, HasSubstr("## Trajectories"));
  EXPECT_THAT(text, HasSubstr("downtown-0 (downtown), method airhunt: success, DTG 3.0 m"));
  EXPECT_THAT(text, HasSubstr("downtown-2 (downtown), method airhunt: timeout, DTG 42.5 m"));
  const std::regex link(R"(!\[[^\]]*\]\((figures/[^)]+\.png)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
    ++links;
    const std::string png = (fs::path(dir) / (*it)[1].str()).string();
    ASSERT_TRUE(fs::exists(png)) << png;
    Png img;
    int channels = 0;
    std::uint8_t* data = stbi_load(png.c_str(), &img.width, &img.height, &channels, 3);
    ASSERT_NE(data, nullptr) << png;
    img.rgb.assign(data, data + static_cast<std::size_t>(img.width) * img.height * 3);
    stbi_image_free(data);
    // Not all background: the corner's colour is the background; the trajectory is magenta.
    std::size_t differing = 0;
    std::size_t magenta = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
      differing += img.rgb[i] != img.rgb[0] || img.rgb[i + 1] != img.rgb[1] || img.rgb[i + 2] != img.rgb[2];
      magenta += img.rgb[i] == replay::kTrajectoryColour[0] && img.rgb[i + 1] == replay::kTrajectoryColour[1] &&
                 img.rgb[i + 2] == replay::kTrajectoryColour[2];
    }
    EXPECT_GT(differing, 50u) << png;
    EXPECT_GT(magenta, 20u) << png;
  }
  EXPECT_EQ(links, 4);  // two families, one success and one failure each
}

TEST(SweepReplaysTest, WithoutReplaysTheReportSaysHowToGetThem) {
  const std::string dir = FreshDir("out");
  auto store = Store::Open(dir, {"tiny", 11, "h", "c"});
  ASSERT_TRUE(store.ok());
  RunnerOptions o;
  o.runs = 1;
  SteadyClock clock;
  const EpisodeFunction no_replays = [](const EpisodeSpec&, const RunKey&, std::uint64_t) -> Result<EpisodeRunOutput> {
    return EpisodeRunOutput{};
  };
  ASSERT_TRUE(RunSweep(TinySuite(2), o, no_replays, store->get(), clock, "test").ok());
  store->reset();
  ASSERT_TRUE(WriteReport(dir).ok());
  std::ifstream f(fs::path(dir) / "report.md");
  std::stringstream md;
  md << f.rdbuf();
  EXPECT_THAT(md.str(), HasSubstr("--replays"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / kFigureDirName));
}

}  // namespace
}  // namespace airhunt::bench
