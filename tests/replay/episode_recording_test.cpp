// A real episode on a small world recorded with EpisodeRecorder (RunHooks::observer): the replay
// reads back with every kind of record the brief of issue 10 lists, and its figure shows the
// value map. Integration: one ~60 s simulated episode (a few seconds in Release).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include <unistd.h>

#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/replay/episode_recorder.hpp"
#include "airhunt/replay/figure.hpp"
#include "airhunt/replay/reader.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::replay {
namespace {

namespace fs = std::filesystem;

// The mission tests' small world (tests/mission/episode_runner_test.cpp): a 150 m neighborhood
// with the drone spawned 20-35 m from the target.
harness::EpisodeConfig SmallWorldConfig(double time_limit_s) {
  harness::EpisodeConfig config;
  config.world.family = "neighborhood";
  config.world.seed = 3;
  config.world.size_m = 150.0;
  config.mission.sim_time_limit_s = time_limit_s;
  config.sim.spawn.min_distance_to_target_m = 20.0;
  config.sim.spawn.max_distance_to_target_m = 35.0;
  return config;
}

harness::EpisodeSpec SmallWorldSpec(mission::Method method) {
  harness::EpisodeSpec spec;
  spec.family = "neighborhood";
  spec.world_seed = 3;
  spec.run_seed = 3;
  spec.method = method;
  return spec;
}

// The mission tests' small world (tests/mission/episode_runner_test.cpp), recorded once.
class EpisodeRecordingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const harness::EpisodeConfig config = SmallWorldConfig(90.0);
    const harness::EpisodeSpec spec = SmallWorldSpec(mission::Method::kAirHunt);
    // One file per process: ctest runs each test of this suite as its own process, in parallel,
    // and with one shared name one process's TearDownTestSuite removed the file another was
    // reading, which failed the set-up and reported the tests as skipped.
    path_ = (fs::temp_directory_path() /
             ("airhunt_episode_recording_test." + std::to_string(::getpid()) + ".replay.gz")).string();
    EpisodeRecorder recorder(path_);
    harness::RunHooks hooks;
    hooks.observer = &recorder;
    Result<harness::EpisodeResult> r = harness::RunEpisode(spec, config, hooks);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    result_ = std::make_unique<harness::EpisodeResult>(std::move(*r));
    recorder_status_ = recorder.status();
    Result<ReplayLog> log = ReadReplay(path_);
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    log_ = std::make_unique<ReplayLog>(std::move(*log));
  }
  static void TearDownTestSuite() {
    fs::remove(path_);
    log_.reset();
    result_.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(log_ && result_) << "the recorded episode failed (see the suite's set-up)";
  }
  static inline std::string path_;
  static inline Status recorder_status_;
  static inline std::unique_ptr<harness::EpisodeResult> result_;
  static inline std::unique_ptr<ReplayLog> log_;
};

TEST_F(EpisodeRecordingTest, TheRecordingIsCompleteAndMatchesTheResult) {
  EXPECT_TRUE(recorder_status_.ok()) << recorder_status_.ToString();
  EXPECT_TRUE(log_->complete);
  EXPECT_EQ(log_->header.format_version, kFormatVersion);
  EXPECT_EQ(log_->header.world_family, "neighborhood");
  EXPECT_EQ(log_->header.instruction, result_->instruction);
  EXPECT_EQ(log_->header.target_instance_id, result_->target_id);
  EXPECT_FALSE(log_->header.target_box.IsEmpty());
  EXPECT_LT((log_->header.start_pose.p_W - result_->start_W.p_W).norm(), 1e-3);
  EXPECT_FALSE(log_->header.config_hash.empty());
  ASSERT_TRUE(log_->end.has_value());
  EXPECT_EQ(log_->end->outcome, harness::FailureReasonName(result_->failure));
  EXPECT_NEAR(log_->end->t_s, result_->sim_time_s, 1e-3);
  EXPECT_EQ(log_->end->metrics.value("vlm_queries", -1), result_->vlm_queries);
}

TEST_F(EpisodeRecordingTest, PosesAreTenPerSecondAndFollowTheTrajectory) {
  const double duration = result_->sim_time_s;
  EXPECT_NEAR(static_cast<double>(log_->poses.size()), 10.0 * duration, 3.0);
  // The last recorded pose is where the drone stopped (the result's last trajectory sample is
  // at most one sampling period earlier).
  ASSERT_FALSE(result_->trajectory.empty());
  EXPECT_LT((log_->poses.back().pose.p_W - result_->trajectory.back().pose_W.p_W).norm(), 2.0);
  for (std::size_t i = 1; i < log_->poses.size(); ++i) ASSERT_GT(log_->poses[i].t_s, log_->poses[i - 1].t_s);
}

TEST_F(EpisodeRecordingTest, ToursClustersAndValueSnapshotsAreThere) {
  ASSERT_FALSE(log_->tours.empty());
  for (const TourRecord& t : log_->tours) {
    EXPECT_GE(t.waypoints.size(), 2u);
    EXPECT_EQ(t.cluster_ids.size() + 1, t.waypoints.size());
    EXPECT_FALSE(t.strategy.empty());
  }
  ASSERT_FALSE(log_->clusters.empty());
  std::size_t clusters_with_viewpoint = 0;
  for (const ClusterRecord& set : log_->clusters) {
    for (const FrontierCluster& c : set.clusters) clusters_with_viewpoint += c.viewpoint.has_value() ? 1 : 0;
  }
  EXPECT_GT(clusters_with_viewpoint, 0u);
  ASSERT_FALSE(log_->values.empty());
  EXPECT_TRUE(log_->values.front().full);
  EXPECT_GT(log_->ValuesAt(1e9).size(), 100u);
}

TEST_F(EpisodeRecordingTest, VlmQueriesAreAnsweredAfterTheyAreSent) {
  ASSERT_EQ(static_cast<int>(log_->vlm_queries.size()), result_->vlm_queries);
  ASSERT_FALSE(log_->vlm_queries.empty());
  std::set<std::string> tasks;
  for (const VlmQueryRecord& q : log_->vlm_queries) {
    EXPECT_LT(q.send_time_s, q.receive_time_s) << q.detail.dump();
    tasks.insert(q.task);
  }
  EXPECT_TRUE(tasks.count("task0") == 1 && tasks.count("task1") == 1) << "tasks seen: " << tasks.size();
}

TEST_F(EpisodeRecordingTest, TransitionsFramesObjectsAndTheWorldAreThere) {
  ASSERT_FALSE(log_->transitions.empty());
  EXPECT_EQ(log_->transitions.front().from, "initialise");
  EXPECT_EQ(log_->transitions.front().to, "search");
  EXPECT_EQ(log_->transitions.front().reason, "initial rotation done");
  ASSERT_FALSE(log_->frames.empty());
  EXPECT_EQ(log_->frames.front().format, "jpeg");
  EXPECT_GT(log_->frames.front().bytes.size(), 500u);
  EXPECT_FALSE(log_->objects.empty());
  EXPECT_FALSE(log_->detections.empty());
  if (result_->verified_object_id) {
    const bool any_verified = std::any_of(log_->objects.begin(), log_->objects.end(),
                                          [](const ObjectRecord& o) { return o.status == "verified"; });
    EXPECT_TRUE(any_verified);
  }
  ASSERT_TRUE(log_->world.has_value());
  EXPECT_EQ(log_->world->nx, 150);
  EXPECT_GT(log_->world->primitives.size(), 20u);
}

TEST_F(EpisodeRecordingTest, TheFigureOfTheRecordingShowsTheValueMap) {
  FigureOptions o;
  o.draw_world = false;
  o.value_alpha = 1.0;
  Result<world::RgbImage> img = RenderTopDownFigure(*log_, o, nullptr);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  std::set<world::Rgb> ramp;
  for (int q = 0; q < 256; ++q) ramp.insert(ValueColour(q / 255.0));
  std::size_t value_pixels = 0;
  for (std::size_t i = 0; i < img->pixels.size(); i += 3) {
    value_pixels += ramp.count({img->pixels[i], img->pixels[i + 1], img->pixels[i + 2]});
  }
  EXPECT_GT(value_pixels, 200u);

  // With the world record underneath: ground colours fill the frame (no dark background left).
  FigureOptions w;
  Result<world::RgbImage> with_world = RenderTopDownFigure(*log_, w, nullptr);
  ASSERT_TRUE(with_world.ok()) << with_world.status().ToString();
  EXPECT_EQ(with_world->width, 150);
  std::size_t background = 0;
  for (std::size_t i = 0; i < with_world->pixels.size(); i += 3) {
    background += with_world->pixels[i] == 40 && with_world->pixels[i + 1] == 40 && with_world->pixels[i + 2] == 40;
  }
  EXPECT_LT(background, with_world->pixels.size() / 3 / 100);
}

// Issue 10 completeness: the frames are the images of the batches sent to the VLM (each taken at
// or before its query was sent, by one of the three cameras), and object records have a size.
TEST_F(EpisodeRecordingTest, FramesAreTheImagesOfTheSentBatchesAndObjectsHaveASize) {
  ASSERT_FALSE(log_->frames.empty());
  std::set<double> send_times;
  for (const VlmQueryRecord& q : log_->vlm_queries) send_times.insert(q.send_time_s);
  int older_than_send = 0;
  for (const FrameRecord& f : log_->frames) {
    ASSERT_TRUE(f.taken_t_s.has_value()) << f.note;
    EXPECT_LE(*f.taken_t_s, f.t_s + 1e-9) << f.note;
    EXPECT_TRUE(f.camera == "front" || f.camera == "left" || f.camera == "right") << f.camera;
    EXPECT_EQ(send_times.count(f.t_s), 1u) << "frame at " << f.t_s << " is at no query's send time";
    older_than_send += *f.taken_t_s < f.t_s - 0.25;
  }
  // A coverage batch holds frames from before the one that filled it.
  EXPECT_GT(older_than_send, 0);
  const bool any_sized = std::any_of(log_->objects.begin(), log_->objects.end(),
                                     [](const ObjectRecord& o) { return o.size_m.maxCoeff() > 0.1; });
  EXPECT_TRUE(any_sized);
}

// rec-task2 (raw frames to Task 2): its frames, its objects and its yes/no answers are recorded.
TEST(RecTask2RecordingTest, RawFramesObjectsAndAnswersAreRecorded) {
  const harness::EpisodeConfig config = SmallWorldConfig(45.0);
  const harness::EpisodeSpec spec = SmallWorldSpec(mission::Method::kRecTask2);
  const std::string path = (fs::temp_directory_path() / "airhunt_rec_task2_recording_test.replay.gz").string();
  {
    EpisodeRecorder recorder(path);
    harness::RunHooks hooks;
    hooks.observer = &recorder;
    Result<harness::EpisodeResult> r = harness::RunEpisode(spec, config, hooks);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_TRUE(recorder.status().ok()) << recorder.status().ToString();
  }
  Result<ReplayLog> log = ReadReplay(path);
  fs::remove(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->header.method, "rec-task2");
  int task2 = 0;
  for (const VlmQueryRecord& q : log->vlm_queries) {
    if (q.task != "task2" || q.status != "ok") continue;
    ++task2;
    EXPECT_TRUE(q.detail.contains("answer") && q.detail["answer"].contains("found")) << q.detail.dump();
  }
  ASSERT_GT(task2, 0) << "no Task-2 query in 45 s";
  ASSERT_FALSE(log->frames.empty());
  for (const FrameRecord& f : log->frames) {
    EXPECT_THAT(f.note, ::testing::HasSubstr("task2"));
    EXPECT_EQ(f.camera, "front");  // rec-task2 sends the front camera's raw frames
  }
  EXPECT_FALSE(log->objects.empty());
}

}  // namespace
}  // namespace airhunt::replay
