#include "airhunt/mission/reasoning_pathway.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/map/camera.hpp"
#include "airhunt/world/semantic.hpp"

namespace airhunt::mission {
namespace {

// What the scripted VLM does with Task 2 and how often it was asked (shared with the test).
struct Task2Script {
  bool found = true;
  std::vector<std::string> categories{"tent"};  // the Task-0 answer
  int task1_asked = 0;
  int task2_asked = 0;
  bool task0_fails = false;  // Task 0 comes back as a server error
  int task0_asked = 0;
};

// Answers at once with a fixed latency: Task 0 "tent", Task 1 0.8 everywhere, Task 2 the first
// candidate of the first keyframe (or "none" when the script says so).
class ScriptedVlm final : public reasoning::VlmBackend {
 public:
  explicit ScriptedVlm(std::shared_ptr<Task2Script> script = std::make_shared<Task2Script>())
      : script_(std::move(script)) {}
  [[nodiscard]] std::string Name() const override { return "scripted"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest& request, double send_time_s, std::stop_token) override {
    nlohmann::json j;
    if (std::holds_alternative<reasoning::Task0Request>(request)) {
      ++script_->task0_asked;
      if (script_->task0_fails) {
        reasoning::BackendReply failed;
        failed.status = Unavailable("HTTP 500 from the scripted server");
        failed.usage.attempts = 1;
        failed.receive_time_s = send_time_s + kLatency;
        return failed;
      }
      j["categories"] = script_->categories;
    } else if (const auto* t1 = std::get_if<reasoning::Task1Request>(&request)) {
      ++script_->task1_asked;
      j["values"] = std::vector<double>(t1->keyframes.size(), 0.8);
    } else {
      const auto& t2 = std::get<reasoning::Task2Request>(request);
      ++script_->task2_asked;
      if (script_->found) {
        j = {{"found", true}, {"image", 1}, {"object_id", t2.keyframes[0].candidates[0].id}};
      } else {
        j = {{"found", false}, {"reason", "no"}};
      }
    }
    reasoning::BackendReply r;
    r.raw_text = j.dump();
    r.usage.attempts = 1;
    r.receive_time_s = send_time_s + kLatency;
    return r;
  }
  static constexpr double kLatency = 2.0;

 private:
  std::shared_ptr<Task2Script> script_;
};

// Detects a "tent" in the image centre whenever asked for tents.
class CentreDetector final : public perception::Detector {
 public:
  bool enabled = true;
  std::string category = "tent";  // what it reports (when the categories asked for include it)
  int u_offset_px = 0;            // shifts the detection sideways (0 = the image centre)
  double score = 0.9;             // the detection's confidence
  Result<std::vector<perception::Detection>> Detect(const perception::CameraFrame& frame,
                                                    std::span<const std::string> categories) override {
    std::vector<perception::Detection> out;
    if (!enabled) return out;
    if (std::find(categories.begin(), categories.end(), category) == categories.end()) return out;
    perception::Detection d;
    d.category = category;
    d.score = score;
    d.camera = frame.camera;
    d.stamp_s = frame.t_s;
    for (int v = 8; v < 12; ++v)
      for (int u = 14 + u_offset_px; u < 18 + u_offset_px; ++u) d.mask.push_back(static_cast<std::uint32_t>(frame.Index(u, v)));
    d.box = perception::BoxOfMask(d.mask, frame.width());
    out.push_back(d);
    return out;
  }
};

// A 32 x 20 frame looking along yaw (default +x) from (0, y, 3) at a wall 10 m away.
perception::CameraFrame Frame(double t_s, double y_m, double yaw_rad = 0.0) {
  perception::CameraFrame f;
  f.camera = "front";
  f.t_s = t_s;
  f.intrinsics = map::PinholeCamera::FromFov(32, 20, kPi / 2, kPi / 3);
  f.X_WC = map::CameraPoseLookingAlong(Vec3d(0.0, y_m, 3.0), yaw_rad);
  const std::size_t n = 32 * 20;
  f.depth_m.assign(n, 10.0f);
  f.rgb.assign(3 * n, 120);
  f.labels = perception::FrameLabels{std::vector<std::uint32_t>(n, world::LabelOf(world::SurfaceClass::kBeach)),
                                     std::vector<std::uint32_t>(n, 0)};
  return f;
}

class ReasoningPathwayTest : public ::testing::Test {
 protected:
  ReasoningPathwayTest()
      : occupancy_(map::OccupancyOptions{}),
        values_(map::ValueMapOptions{}, occupancy_.resolution_m()),
        dispatcher_(std::make_unique<ScriptedVlm>(script_), clock_, reasoning::DispatcherOptions{}) {
    options_.coverage.capacity = 2;
    options_.coverage.min_visible_voxels = 1;
    options_.task.capacity = 1;
  }
  // Task 0 answered, one frame that shows the object at t = 2 s, then 10 s of frames without it.
  void ShowOnceThenNothingFor10s(ReasoningPathway& dut) {
    dut.Start(0.0);
    (void)dut.Poll(2.0, occupancy_, nullptr);
    dut.OnFrame(Frame(2.0, 0.0), 2.0);
    detector_.enabled = false;
    for (int i = 1; i <= 20; ++i) {
      dut.OnFrame(Frame(2.0 + 0.5 * i, 0.0), 2.0 + 0.5 * i);
      (void)dut.Poll(2.0 + 0.5 * i, occupancy_, nullptr);
    }
  }
  std::shared_ptr<Task2Script> script_ = std::make_shared<Task2Script>();
  SimClock clock_;
  map::OccupancyMap occupancy_;
  map::ValueMap values_;
  reasoning::VlmDispatcher dispatcher_;
  CentreDetector detector_;
  ReasoningOptions options_;
};

TEST_F(ReasoningPathwayTest, Task0AnswerArrivesAfterItsLatencyAndNeverEarlier) {
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  EXPECT_TRUE(dut.Poll(1.0, occupancy_, nullptr).empty());
  EXPECT_FALSE(dut.task0_done());
  EXPECT_EQ(dut.Poll(2.0, occupancy_, nullptr).size(), 1u);
  EXPECT_TRUE(dut.task0_done());
}

TEST_F(ReasoningPathwayTest, Task1AnswersReachTheValueMapOnlyWhenDelivered) {
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy_, nullptr);
  // Two frames far apart: no overlap, so both join and the set (capacity 2) fires.
  dut.OnFrame(Frame(2.0, 0.0), 2.0);
  dut.OnFrame(Frame(2.5, 40.0), 2.5);
  const Vec3d seen(9.0, 0.0, 3.0);
  EXPECT_EQ(values_.Confidence(seen), 0.0);
  (void)dut.Poll(3.0, occupancy_, nullptr);
  EXPECT_EQ(values_.Confidence(seen), 0.0) << "the answer is not due yet";
  (void)dut.Poll(2.5 + ScriptedVlm::kLatency, occupancy_, nullptr);
  EXPECT_GT(values_.Confidence(seen), 0.0);
  EXPECT_NEAR(values_.Value(seen), 0.8, 1e-6);
}

TEST_F(ReasoningPathwayTest, Task2VerdictVerifiesTheDetectedObject) {
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy_, nullptr);
  dut.OnFrame(Frame(2.0, 0.0), 2.0);
  EXPECT_FALSE(dut.verified());
  ASSERT_EQ(dut.objects().size(), 1u);
  (void)dut.Poll(10.0, occupancy_, nullptr);
  ASSERT_TRUE(dut.verified());
  EXPECT_EQ(dut.verified()->object_id, dut.objects().objects()[0].id);
  EXPECT_NEAR(dut.verified()->p_W.x(), 10.0, 0.5) << "the tent is on the wall 10 m ahead";
  EXPECT_NEAR(dut.verified()->p_W.y(), 0.0, 0.5);
}

TEST_F(ReasoningPathwayTest, NoDetectionsBeforeTask0NamedTheCategories) {
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.OnFrame(Frame(0.0, 0.0), 0.0);  // Task 0 is in flight
  EXPECT_EQ(dut.objects().size(), 0u);
}

TEST_F(ReasoningPathwayTest, RecentFramePolicySendsTheNewestFrames) {
  ReasoningPathway dut(options_, KeyframePolicy::kMostRecent, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy_, nullptr);
  const int before = dispatcher_.queries_used();
  // The same view twice: coverage would keep one, the recent-frame policy sends both.
  dut.OnFrame(Frame(2.0, 0.0), 2.0);
  dut.OnFrame(Frame(2.5, 0.0), 2.5);
  EXPECT_GE(dispatcher_.queries_used() - before, 1);
}

// Verified at t = 2 + latency; returns the pathway with the tent verified.
std::unique_ptr<ReasoningPathway> Verified(const ReasoningOptions& options, reasoning::VlmDispatcher* dispatcher,
                                           map::ValueMap* values, perception::Detector* detector,
                                           const map::OccupancyMap& occupancy) {
  auto dut = std::make_unique<ReasoningPathway>(options, KeyframePolicy::kCoverage, "the tent on the beach", dispatcher,
                                                values, detector);
  dut->Start(0.0);
  (void)dut->Poll(2.0, occupancy, nullptr);
  dut->OnFrame(Frame(2.0, 0.0), 2.0);
  (void)dut->Poll(10.0, occupancy, nullptr);
  return dut;
}

TEST_F(ReasoningPathwayTest, ConfirmationOnACloseViewThatAgrees) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  EXPECT_EQ(dut->confirmation(), Confirmation::kNone);
  const int asked = script_->task2_asked;
  dut->RequestConfirmation(10.0);
  EXPECT_EQ(dut->confirmation(), Confirmation::kWaiting);
  dut->OnFrame(Frame(10.5, 0.0), 10.5);  // shows the tent again
  EXPECT_EQ(dut->confirmation(), Confirmation::kInFlight);
  EXPECT_EQ(script_->task2_asked, asked + 1) << "one close-view query, counted like any other";
  (void)dut->Poll(20.0, occupancy_, nullptr);
  EXPECT_EQ(dut->confirmation(), Confirmation::kConfirmed);
  ASSERT_TRUE(dut->verified());
  EXPECT_TRUE(dut->rejected().empty());
}

TEST_F(ReasoningPathwayTest, ConfirmationThatDisagreesRejectsTheObjectForGood) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  const std::int64_t id = dut->verified()->object_id;
  script_->found = false;
  dut->RequestConfirmation(10.0);
  dut->OnFrame(Frame(10.5, 0.0), 10.5);
  (void)dut->Poll(20.0, occupancy_, nullptr);
  EXPECT_FALSE(dut->verified());
  ASSERT_EQ(dut->rejected().size(), 1u);
  EXPECT_EQ(dut->rejected()[0], id);
  EXPECT_EQ(dut->confirmation(), Confirmation::kNone);
  // Even a VLM that would now say "yes" is never asked about it again.
  script_->found = true;
  const int asked = script_->task2_asked;
  for (int i = 0; i < 10; ++i) dut->OnFrame(Frame(21.0 + 5.0 * i, 0.0), 21.0 + 5.0 * i);
  (void)dut->Poll(100.0, occupancy_, nullptr);
  EXPECT_EQ(script_->task2_asked, asked);
  EXPECT_FALSE(dut->verified());
}

TEST_F(ReasoningPathwayTest, ConfirmationWithoutAViewKeepsTheVerdictAfterTheTimeout) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  const int asked = script_->task2_asked;
  detector_.enabled = false;  // from where the drone stopped, the object is not in view:
  dut->RequestConfirmation(10.0);   // the camera looks the other way
  for (int i = 0; i < 2 * options_.clear_views_to_reject; ++i) dut->OnFrame(Frame(11.0 + 0.2 * i, 0.0, kPi), 11.0 + 0.2 * i);
  EXPECT_EQ(dut->confirmation(), Confirmation::kWaiting);
  dut->OnFrame(Frame(10.0 + options_.confirm_view_timeout_s, 0.0, kPi), 10.0 + options_.confirm_view_timeout_s);
  EXPECT_EQ(dut->confirmation(), Confirmation::kConfirmed);
  EXPECT_TRUE(dut->confirmed_without_view());
  EXPECT_TRUE(dut->verified());
  EXPECT_TRUE(dut->rejected().empty());
  EXPECT_EQ(script_->task2_asked, asked) << "nothing to ask about";
}

// A verified object that clear views keep not showing is not there (a detector false positive):
// clear_views_to_reject views in a row reject it, before or during the confirmation.
TEST_F(ReasoningPathwayTest, ClearViewsThatDoNotShowTheVerifiedObjectRejectIt) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  const std::int64_t id = dut->verified()->object_id;
  detector_.enabled = false;  // the camera looks straight at the estimate: it would be seen
  const int n = options_.clear_views_to_reject;
  ASSERT_GT(n, 1);
  for (int i = 0; i < n - 1; ++i) dut->OnFrame(Frame(10.0 + 0.5 * i, 0.0), 10.0 + 0.5 * i);
  EXPECT_TRUE(dut->verified()) << "one view short of the count";
  dut->OnFrame(Frame(20.0, 0.0), 20.0);
  EXPECT_FALSE(dut->verified());
  ASSERT_EQ(dut->rejected().size(), 1u);
  EXPECT_EQ(dut->rejected()[0], id);
}

TEST_F(ReasoningPathwayTest, ADetectionResetsTheClearViewCount) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  const int n = options_.clear_views_to_reject;
  double t = 10.0;
  for (int round = 0; round < 3; ++round) {
    detector_.enabled = false;
    for (int i = 0; i < n - 1; ++i, t += 0.5) dut->OnFrame(Frame(t, 0.0), t);
    detector_.enabled = true;  // seen again
    dut->OnFrame(Frame(t, 0.0), t);
    t += 0.5;
  }
  EXPECT_TRUE(dut->verified());
  EXPECT_TRUE(dut->rejected().empty());
}

// The same category seen elsewhere in the frame is most likely the object itself, its estimate
// off: such views do not count against it.
TEST_F(ReasoningPathwayTest, ItsCategoryElsewhereInTheFrameIsNoClearMiss) {
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  detector_.u_offset_px = -12;  // ~7.5 m to the side of the estimate at 10 m: another map object
  for (int i = 0; i < 3 * options_.clear_views_to_reject; ++i) dut->OnFrame(Frame(10.0 + 0.5 * i, 0.0), 10.0 + 0.5 * i);
  EXPECT_TRUE(dut->verified());
  EXPECT_TRUE(dut->rejected().empty());
}

TEST_F(ReasoningPathwayTest, ClearViewRejectionCanBeTurnedOff) {
  options_.clear_views_to_reject = 0;  // the paper's pipeline: a verification stands
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  detector_.enabled = false;
  for (int i = 0; i < 20; ++i) dut->OnFrame(Frame(10.0 + 0.5 * i, 0.0), 10.0 + 0.5 * i);
  EXPECT_TRUE(dut->verified());
}

// Views from farther than clear_view_max_distance_m do not count: small objects are missed there.
TEST_F(ReasoningPathwayTest, FarViewsDoNotCountAsClear) {
  options_.clear_view_max_distance_m = 5.0;  // the estimate is ~10 m in front of the camera
  auto dut = Verified(options_, &dispatcher_, &values_, &detector_, occupancy_);
  ASSERT_TRUE(dut->verified());
  detector_.enabled = false;
  for (int i = 0; i < 20; ++i) dut->OnFrame(Frame(10.0 + 0.5 * i, 0.0), 10.0 + 0.5 * i);
  EXPECT_TRUE(dut->verified());
}

TEST_F(ReasoningPathwayTest, AnObjectAlreadyJudgedIsNotAskedAboutAgainFromASimilarView) {
  script_->found = false;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy_, nullptr);
  dut.OnFrame(Frame(2.0, 0.0), 2.0);
  (void)dut.Poll(10.0, occupancy_, nullptr);
  EXPECT_EQ(script_->task2_asked, 1);
  for (int i = 0; i < 10; ++i) dut.OnFrame(Frame(11.0 + 5.0 * i, 0.0), 11.0 + 5.0 * i);
  (void)dut.Poll(100.0, occupancy_, nullptr);
  EXPECT_EQ(script_->task2_asked, 1) << "the same box of the same tent: the answer is known";
}

// Batches that show only a look-alike category (a bicycle when the tent is wanted) are asked
// about at most every secondary_task2_interval_s; the instruction's own category every
// min_task2_interval_s. Each frame shows a new object (20 m apart), so nothing is "already judged".
int Task2QueriesOverAMinute(const std::string& detected, ReasoningOptions options) {
  auto script = std::make_shared<Task2Script>();
  script->found = false;
  script->categories = {"tent", "bicycle"};
  SimClock clock;
  map::OccupancyMap occupancy{map::OccupancyOptions{}};
  map::ValueMap values(map::ValueMapOptions{}, occupancy.resolution_m());
  reasoning::VlmDispatcher dispatcher(std::make_unique<ScriptedVlm>(script), clock, reasoning::DispatcherOptions{});
  CentreDetector detector;
  detector.category = detected;
  ReasoningPathway dut(options, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher, &values, &detector);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy, nullptr);
  for (int i = 0; i < 30; ++i) {
    const double t = 2.0 + 2.0 * i;
    dut.OnFrame(Frame(t, 20.0 * i), t);
    (void)dut.Poll(t + 1.9, occupancy, nullptr);
  }
  return script->task2_asked;
}

TEST_F(ReasoningPathwayTest, LookAlikeOnlyBatchesWaitLongerThanTheTargetsCategory) {
  options_.min_task2_interval_s = 4.0;
  options_.secondary_task2_interval_s = 15.0;
  const int tents = Task2QueriesOverAMinute("tent", options_);
  const int bicycles = Task2QueriesOverAMinute("bicycle", options_);
  EXPECT_GE(tents, 10) << "60 s at one query per 4 s (+ latency)";
  EXPECT_GE(bicycles, 2) << "look-alikes are still asked about";
  EXPECT_LE(bicycles, 5) << "60 s at one query per 15 s";
  options_.secondary_task2_interval_s = 0.0;
  EXPECT_EQ(Task2QueriesOverAMinute("bicycle", options_), tents) << "0 treats them like any batch";
}

TEST_F(ReasoningPathwayTest, Task1LeavesTheReserveToTask2) {
  reasoning::DispatcherOptions small;
  small.query_budget = 10;
  reasoning::VlmDispatcher dispatcher(std::make_unique<ScriptedVlm>(script_), clock_, small);
  options_.task2_reserve_queries = 8;
  options_.min_task1_interval_s = 0.0;
  detector_.enabled = false;  // no Task 2 in this test
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher, &values_, &detector_);
  dut.Start(0.0);  // Task 0: 1 query
  (void)dut.Poll(2.0, occupancy_, nullptr);
  for (int i = 0; i < 20; ++i) {
    dut.OnFrame(Frame(2.0 + i, 40.0 * i), 2.0 + i);
    (void)dut.Poll(2.0 + i, occupancy_, nullptr);
  }
  EXPECT_EQ(script_->task1_asked, 1) << "10 - 1 (Task 0) - 8 reserved";
}

// task2_min_views: a detection seen in one frame only (the detector's one-off false positive)
// never reaches Task 2; the same object in a second frame does.
TEST_F(ReasoningPathwayTest, AnObjectSeenInOneFrameWaitsForASecondViewBeforeTask2) {
  options_.task2_min_views = 2;
  options_.task.timeout_s = 1.0;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  ShowOnceThenNothingFor10s(dut);
  ASSERT_EQ(dut.objects().size(), 1u);
  EXPECT_EQ(script_->task2_asked, 0) << "one frame saw it: not asked about";
  EXPECT_FALSE(dut.verified());
  detector_.enabled = true;
  dut.OnFrame(Frame(13.0, 0.0), 13.0);
  (void)dut.Poll(20.0, occupancy_, nullptr);
  EXPECT_EQ(script_->task2_asked, 1) << "the second frame that saw it sends it";
  EXPECT_TRUE(dut.verified());
}

// task2_single_view_score: with two views required, a confident detection (0.9 > 0.6) is asked
// about after its first frame; an unsure one (0.5) is not.
class SingleViewScoreTest : public ReasoningPathwayTest {
 protected:
  // Shows the object in one frame only; returns the Task-2 queries sent.
  int AskedAfterOneView(double score) {
    options_.task2_min_views = 2;
    options_.task2_single_view_score = 0.6;
    options_.task.timeout_s = 1.0;
    detector_.score = score;
    ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
    ShowOnceThenNothingFor10s(dut);
    EXPECT_EQ(dut.objects().size(), 1u);
    return script_->task2_asked;
  }
};

TEST_F(SingleViewScoreTest, AConfidentDetectionNeedsNoSecondView) { EXPECT_EQ(AskedAfterOneView(0.9), 1); }

TEST_F(SingleViewScoreTest, AnUnsureDetectionStillWaitsForASecondView) { EXPECT_EQ(AskedAfterOneView(0.5), 0); }

TEST_F(ReasoningPathwayTest, OneViewIsEnoughWithTheDefault) {
  ASSERT_EQ(ReasoningOptions{}.task2_min_views, 1);
  options_.task.timeout_s = 1.0;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  dut.Start(0.0);
  (void)dut.Poll(2.0, occupancy_, nullptr);
  dut.OnFrame(Frame(2.0, 0.0), 2.0);
  (void)dut.Poll(10.0, occupancy_, nullptr);
  EXPECT_EQ(script_->task2_asked, 1);
}

// The fallback of issue 23: a Task 0 that keeps failing left the detector without categories for
// the whole episode (nothing could be found); after vlm_failures_to_fall_back failures in a row
// the instruction's own words are the categories.
TEST_F(ReasoningPathwayTest, FailingTask0FallsBackToTheInstructionsOwnWords) {
  script_->task0_fails = true;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  double t = 0.0;
  for (; t < 200.0 && !dut.task0_done(); t += 0.5) {
    dut.OnFrame(Frame(t, 0.0), t);
    (void)dut.Poll(t, occupancy_, nullptr);
  }
  ASSERT_TRUE(dut.task0_done());
  ASSERT_TRUE(dut.task0_fallback_s().has_value());
  EXPECT_EQ(script_->task0_asked, options_.vlm_failures_to_fall_back);
  EXPECT_EQ(dispatcher_.error_counts().total(), 3);
  EXPECT_EQ(dut.categories(), (std::vector<std::string>{"tent", "beach"}));
  // The detector looks for the tent now, and Task 2 may be asked about it.
  dut.OnFrame(Frame(t, 0.0), t);
  EXPECT_EQ(dut.objects().size(), 1u);
}

TEST_F(ReasoningPathwayTest, Task0FallbackCanBeTurnedOff) {
  script_->task0_fails = true;
  options_.vlm_failures_to_fall_back = 0;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  for (double t = 0.0; t < 200.0; t += 0.5) {
    dut.OnFrame(Frame(t, 0.0), t);
    (void)dut.Poll(t, occupancy_, nullptr);
  }
  EXPECT_FALSE(dut.task0_done());
  EXPECT_FALSE(dut.task0_fallback_s().has_value());
  EXPECT_GT(script_->task0_asked, 3);
  EXPECT_EQ(dut.objects().size(), 0u);
}

TEST_F(ReasoningPathwayTest, VlmFailingAfterThatManyFailuresInARow) {
  script_->task0_fails = true;
  ReasoningPathway dut(options_, KeyframePolicy::kCoverage, "the tent on the beach", &dispatcher_, &values_, &detector_);
  EXPECT_FALSE(dut.vlm_failing());
  double t = 0.0;
  for (; t < 200.0 && dispatcher_.consecutive_failures() < 2; t += 0.5) {
    dut.Start(t);
    (void)dut.Poll(t, occupancy_, nullptr);
  }
  EXPECT_FALSE(dut.vlm_failing()) << "two failures in a row are not yet a failing VLM";
  for (; t < 200.0 && dispatcher_.consecutive_failures() < 3; t += 0.5) {
    dut.Start(t);
    (void)dut.Poll(t, occupancy_, nullptr);
  }
  EXPECT_TRUE(dut.vlm_failing());
}

TEST(InstructionCategories, TheHeadNounFirstThenEveryWordPairAndWord) {
  const std::vector<std::string> c = InstructionCategories("look for a white picnic table on the lawn");
  ASSERT_GE(c.size(), 2u);
  EXPECT_EQ(c[0], "picnic_table");
  EXPECT_EQ(c[1], "table");
  for (const char* w : {"white", "picnic", "lawn", "white_picnic"}) {
    EXPECT_NE(std::find(c.begin(), c.end(), w), c.end()) << w;
  }
  for (const char* w : {"look", "for", "a", "on", "the", "table_on", "on_the"}) {
    EXPECT_EQ(std::find(c.begin(), c.end(), w), c.end()) << w;
  }
  EXPECT_EQ(InstructionCategories("Find the RED car, near the bus!").front(), "red_car");
  EXPECT_EQ(InstructionCategories("the orange traffic cone")[0], "traffic_cone");
  EXPECT_TRUE(InstructionCategories("on the").empty());
  EXPECT_TRUE(InstructionCategories("").empty());
}

TEST(ReasoningOptions, ValidateNamesTheBadField) {
  ReasoningOptions o;
  o.value_d_max_m = -3.0;
  EXPECT_NE(o.Validate().find("value_d_max_m = -3"), std::string::npos);
  o = ReasoningOptions{};
  o.coverage.tau_cov = 7.0;
  EXPECT_EQ(o.Validate().rfind("coverage.", 0), 0u) << o.Validate();
  o = ReasoningOptions{};
  o.task2_min_views = 0;
  EXPECT_NE(o.Validate().find("task2_min_views = 0"), std::string::npos) << o.Validate();
  o.task2_min_views = o.objects.max_keyframes_per_object + 1;
  EXPECT_NE(o.Validate().find("task2_min_views"), std::string::npos) << "an object keeps at most that many frame ids";
  o = ReasoningOptions{};
  o.task2_single_view_score = 1.5;
  EXPECT_NE(o.Validate().find("task2_single_view_score = 1.5"), std::string::npos) << o.Validate();
}

}  // namespace
}  // namespace airhunt::mission
