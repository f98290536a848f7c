// EpisodeRecorder (episode_recorder.hpp) driven by hand: decimation, what each callback writes,
// and what a write error does.
#include "airhunt/replay/episode_recorder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "airhunt/harness/episode_runner.hpp"
#include "airhunt/reasoning/image_codec.hpp"
#include "airhunt/replay/reader.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/map/camera.hpp"

namespace airhunt::replay {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class EpisodeRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airhunt_recorder_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static harness::EpisodeStartInfo Start() {
    harness::EpisodeStartInfo s;
    s.family = "neighborhood";
    s.world_seed = 7;
    s.instruction = "find the red car";
    s.method = "airhunt";
    s.run_seed = 9;
    s.target_id = 12;
    s.target_description = "red sedan car on road";
    s.target_box = Aabb(Vec3d(10, 0, 0), Vec3d(14, 2, 1.5));
    s.start_W = PoseYaw{Vec3d(1, 2, 3), 0.5};
    s.value_resolution_m = 0.5;
    s.config_hash = "abc";
    return s;
  }
  static reasoning::QueryLogRecord Task2(double send, double recv, bool found, std::int64_t picked) {
    reasoning::QueryLogRecord r;
    r.answer.task = reasoning::VlmTask::kTask2;
    r.answer.send_time_s = send;
    r.answer.receive_time_s = recv;
    r.answer.value = reasoning::Task2Answer{found, found ? 0 : -1, picked, ""};
    r.request_summary = {{"task", "task2"}, {"candidates", {{{{"id", 4}, {"category", "car"}}, {{"id", 5}, {"category", "car"}}}}}};
    return r;
  }
  fs::path dir_;
};

TEST_F(EpisodeRecorderTest, InvalidOptionsThrowWithTheField) {
  RecorderOptions o;
  o.pose_rate_hz = 0.0;
  EXPECT_THAT(o.Validate(), HasSubstr("pose_rate_hz = 0"));
  EXPECT_THROW(EpisodeRecorder(Path("x.replay.gz"), o), std::invalid_argument);
}

TEST_F(EpisodeRecorderTest, WritesTheHeaderPosesAtTheRecordingRateAndTheEnd) {
  const std::string path = Path("e.replay.gz");
  {
    EpisodeRecorder dut(path, {}, {{"suite", "unit"}});
    dut.OnStart(Start());
    // 3 s of 100 Hz physics steps.
    for (int i = 1; i <= 300; ++i) {
      const double t = 0.01 * i;
      dut.OnPose(t, PoseYaw{Vec3d(t, 0, 3), 0.0}, Vec3d(1, 0, 0));
    }
    dut.OnTransition(0.5, "initialise", "search", "initial rotation done");
    harness::EpisodeResult result;
    result.sim_time_s = 3.005;
    result.failure = harness::FailureReason::kTimeout;
    result.trajectory.push_back({});
    dut.OnEnd(result);
    EXPECT_TRUE(dut.status().ok()) << dut.status().ToString();
    EXPECT_TRUE(dut.finished());
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_TRUE(log->complete);
  EXPECT_EQ(log->header.world_family, "neighborhood");
  EXPECT_EQ(log->header.world_seed, 7u);
  EXPECT_EQ(log->header.target_instance_id, 12u);
  EXPECT_EQ(log->header.target_box.max, Vec3d(14, 2, 1.5));
  EXPECT_EQ(log->header.metadata.value("suite", ""), "unit");
  EXPECT_EQ(log->header.metadata.value("run_seed", 0), 9);
  EXPECT_FALSE(log->world.has_value()) << "no scene given: no world record";
  // 10 Hz over 3 s: 30 samples (t = 0.01, 0.11, ..., 2.91) spaced 0.1 s apart, plus the last
  // pose (t = 3.00), written at the end.
  ASSERT_EQ(log->poses.size(), 31u);
  EXPECT_DOUBLE_EQ(log->poses.back().t_s, 3.0);
  for (std::size_t i = 1; i + 1 < log->poses.size(); ++i) {
    EXPECT_NEAR(log->poses[i].t_s - log->poses[i - 1].t_s, 0.1, 0.011);
  }
  ASSERT_EQ(log->transitions.size(), 1u);
  EXPECT_EQ(log->transitions[0].reason, "initial rotation done");
  ASSERT_TRUE(log->end.has_value());
  EXPECT_EQ(log->end->outcome, "timeout");
  EXPECT_FALSE(log->end->metrics.contains("trajectory"));
  EXPECT_TRUE(log->end->metrics.contains("spl"));
}

TEST_F(EpisodeRecorderTest, TheLastPoseIsWrittenAtTheEnd) {
  const std::string path = Path("last.replay.gz");
  {
    EpisodeRecorder dut(path);
    dut.OnStart(Start());
    dut.OnPose(0.01, PoseYaw{Vec3d(0, 0, 3), 0.0}, Vec3d::Zero());
    dut.OnPose(0.02, PoseYaw{Vec3d(5, 0, 3), 0.0}, Vec3d::Zero());
    dut.OnEnd(harness::EpisodeResult{});
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->poses.size(), 2u);
  EXPECT_EQ(log->poses.back().pose.p_W, Vec3d(5, 0, 3));
}

TEST_F(EpisodeRecorderTest, ClusterSetsAreDecimatedAndFlushedWithATour) {
  const std::string path = Path("c.replay.gz");
  {
    RecorderOptions o;
    o.clusters_period_s = 1.0;
    EpisodeRecorder dut(path, o);
    dut.OnStart(Start());
    std::vector<planning::FrontierCluster> clusters(2);
    clusters[0].id = 3;
    clusters[0].centroid_W = Vec3d(1, 2, 3);
    clusters[0].mean_value = 0.75;
    clusters[0].cells.resize(17);
    clusters[0].viewpoints.push_back({PoseYaw{Vec3d(4, 5, 6), 1.0}, 2.0, {}});
    clusters[1].id = 8;
    for (int i = 0; i < 10; ++i) dut.OnClusters(0.1 * i, clusters);  // 0.0 written, 0.1-0.9 held
    mission::TourInfo tour{0.95, {PoseYaw{Vec3d(0, 0, 3), 0}, PoseYaw{Vec3d(4, 5, 6), 1.0}}, {3}, 12.5, "sgcp"};
    dut.OnTour(tour);  // flushes the set of 0.9 first
    dut.OnEnd(harness::EpisodeResult{});
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->clusters.size(), 2u);
  EXPECT_DOUBLE_EQ(log->clusters[0].t_s, 0.0);
  EXPECT_DOUBLE_EQ(log->clusters[1].t_s, 0.9);
  const FrontierCluster& c = log->clusters[1].clusters[0];
  EXPECT_EQ(c.id, 3);
  EXPECT_EQ(c.voxel_count, 17);
  EXPECT_DOUBLE_EQ(c.value, 0.75);
  ASSERT_TRUE(c.viewpoint.has_value());
  EXPECT_EQ(c.viewpoint->p_W, Vec3d(4, 5, 6));
  EXPECT_FALSE(log->clusters[1].clusters[1].viewpoint.has_value());
  ASSERT_EQ(log->tours.size(), 1u);
  EXPECT_EQ(log->tours[0].cluster_ids, std::vector<int>{3});
  EXPECT_EQ(log->tours[0].strategy, "sgcp");
  EXPECT_DOUBLE_EQ(log->tours[0].cost_s, 12.5);
}

TEST_F(EpisodeRecorderTest, VlmQueriesKeepTheirTimesAndAnswers) {
  const std::string path = Path("v.replay.gz");
  {
    EpisodeRecorder dut(path);
    dut.OnStart(Start());
    dut.OnVlmQuery(Task2(2.0, 3.5, true, 5));
    dut.OnEnd(harness::EpisodeResult{});
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->vlm_queries.size(), 1u);
  EXPECT_EQ(log->vlm_queries[0].task, "task2");
  EXPECT_DOUBLE_EQ(log->vlm_queries[0].send_time_s, 2.0);
  EXPECT_DOUBLE_EQ(log->vlm_queries[0].receive_time_s, 3.5);
  EXPECT_EQ(log->vlm_queries[0].status, "ok");
}

TEST_F(EpisodeRecorderTest, AFileThatCannotBeCreatedIsAStatusNotACrash) {
  EpisodeRecorder dut(Path("no/such/dir/e.replay.gz"));
  dut.OnStart(Start());
  dut.OnPose(0.1, PoseYaw{}, Vec3d::Zero());
  dut.OnEnd(harness::EpisodeResult{});
  EXPECT_EQ(dut.status().code(), StatusCode::kIoError);
  EXPECT_THAT(dut.status().message(), HasSubstr("replay recording stopped"));
  EXPECT_THAT(dut.status().message(), HasSubstr("no/such/dir"));
  EXPECT_FALSE(dut.finished());
}

TEST_F(EpisodeRecorderTest, ADiskFullStopsTheRecordingAndKeepsTheFirstError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  EpisodeRecorder dut("/dev/full");
  dut.OnStart(Start());
  for (int i = 1; i <= 100; ++i) dut.OnPose(0.1 * i, PoseYaw{}, Vec3d::Zero());
  dut.OnEnd(harness::EpisodeResult{});
  EXPECT_EQ(dut.status().code(), StatusCode::kIoError);
  EXPECT_THAT(dut.status().message(), HasSubstr("/dev/full"));
  EXPECT_FALSE(dut.finished());
}

// A camera image whose pixels all hold `grey` (so images of one instant differ), seen by camera
// `name` from (x, 0, 3) looking along +x.
sim::CameraImage Image(const std::string& name, double t_s, std::uint8_t grey, double x) {
  sim::CameraImage img;
  img.name = name;
  img.t_s = t_s;
  img.width = 8;
  img.height = 6;
  img.intrinsics.width = 8;  // what the frame the mission sees takes its size from
  img.intrinsics.height = 6;
  img.rgb.assign(8 * 6 * 3, grey);
  img.X_WC = map::CameraPoseLookingAlong(Vec3d(x, 0, 3), 0.0);
  return img;
}

reasoning::Keyframe AsKeyframe(const sim::CameraImage& img, std::uint64_t id) {
  reasoning::Keyframe k;
  k.id = id;
  k.stamp_s = img.t_s;
  k.image.width = img.width;
  k.image.height = img.height;
  k.image.rgb = img.rgb;
  return k;
}

TEST_F(EpisodeRecorderTest, TheImagesOfARequestAreRecordedOnceWithTheCameraThatTookThem) {
  const std::string path = Path("frames.replay.gz");
  const sim::CameraImage front = Image("front", 1.0, 40, 1.0);
  const sim::CameraImage left = Image("left", 1.0, 120, 1.0);
  const sim::CameraImage later = Image("right", 4.0, 200, 5.0);
  {
    RecorderOptions o;
    o.frame.png = true;  // lossless, so the pixels can be compared
    EpisodeRecorder dut(path, o);
    dut.OnStart(Start());
    for (const auto* img : {&front, &left, &later}) dut.OnCameraImage(img->t_s, sim::ToCameraFrame(*img));
    // Task 1 at t = 6 s sends two older images: the frame at send time is not among them.
    reasoning::Task1Request t1{"find the red car", {AsKeyframe(left, 11), AsKeyframe(later, 12)}};
    dut.OnVlmRequest(6.0, t1);
    dut.OnPose(6.01, PoseYaw{}, Vec3d::Zero());
    // Task 2 at t = 8 s shows `left` again (kept once) and `front` with a candidate.
    reasoning::Task2Request t2;
    t2.instruction = "find the red car";
    reasoning::TaskKeyframe k1{AsKeyframe(left, 11), {}};
    reasoning::TaskKeyframe k2{AsKeyframe(front, 10), {{4, "car", {1, 1, 3, 3}, 0.7}}};
    t2.keyframes = {k1, k2};
    dut.OnVlmRequest(8.0, t2);
    dut.OnEnd(harness::EpisodeResult{});
    EXPECT_TRUE(dut.status().ok()) << dut.status().ToString();
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->frames.size(), 3u);
  const FrameRecord& a = log->frames[0];
  EXPECT_EQ(a.camera, "left");
  EXPECT_DOUBLE_EQ(a.t_s, 6.0);  // the send time keeps frame records in time order
  ASSERT_TRUE(a.taken_t_s.has_value());
  EXPECT_DOUBLE_EQ(*a.taken_t_s, 1.0);
  EXPECT_THAT(a.note, HasSubstr("task1"));
  EXPECT_NEAR(a.camera_pose.p_W.x(), 1.0, 1e-9);
  const FrameRecord& b = log->frames[1];
  EXPECT_EQ(b.camera, "right");
  EXPECT_NEAR(b.camera_pose.p_W.x(), 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(*b.taken_t_s, 4.0);
  const FrameRecord& c = log->frames[2];
  EXPECT_EQ(c.camera, "front");
  EXPECT_DOUBLE_EQ(c.t_s, 8.0);
  EXPECT_THAT(c.note, HasSubstr("task2"));
  EXPECT_THAT(c.note, HasSubstr("car #4"));
  // The pixels are the request's (front is grey 40 everywhere).
  auto png = reasoning::DecodeImage(c.bytes, "frame");
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  EXPECT_EQ(png->rgb, front.rgb);
}

TEST_F(EpisodeRecorderTest, RequestImagesStopAtMaxFramesAndMayComeFromAnotherThread) {
  const std::string path = Path("cap.replay.gz");
  {
    RecorderOptions o;
    o.max_frames = 2;
    EpisodeRecorder dut(path, o);
    dut.OnStart(Start());
    std::vector<reasoning::Keyframe> keyframes;
    for (int i = 0; i < 4; ++i) {
      const sim::CameraImage img = Image("front", 1.0 + i, static_cast<std::uint8_t>(10 * i), 0.0);
      dut.OnCameraImage(img.t_s, sim::ToCameraFrame(img));
      keyframes.push_back(AsKeyframe(img, static_cast<std::uint64_t>(i)));
    }
    // A blocking back end calls OnVlmRequest on a dispatcher worker thread.
    std::thread worker([&] { dut.OnVlmRequest(5.0, reasoning::Task1Request{"x", keyframes}); });
    for (int i = 0; i < 50; ++i) dut.OnPose(5.0 + 0.01 * i, PoseYaw{}, Vec3d::Zero());
    worker.join();
    dut.OnEnd(harness::EpisodeResult{});
    EXPECT_TRUE(dut.status().ok()) << dut.status().ToString();
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->frames.size(), 2u);
  EXPECT_EQ(*log->frames[0].taken_t_s, 1.0);
  EXPECT_EQ(*log->frames[1].taken_t_s, 2.0);
}

}  // namespace
}  // namespace airhunt::replay
