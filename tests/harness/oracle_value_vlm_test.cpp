// The oracle-value diagnostic: Task 1 from the target's true bearing, everything else the wrapped
// back end's.
#include "airhunt/harness/oracle_value_vlm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "airhunt/harness/episode_config.hpp"
#include "airhunt/map/camera.hpp"
#include "airhunt/reasoning/answer_parser.hpp"

namespace airhunt::harness {
namespace {

// Answers every request with a fixed text after 2 s, or fails.
class CannedVlm final : public reasoning::VlmBackend {
 public:
  explicit CannedVlm(Status status = Status()) : status_(std::move(status)) {}
  [[nodiscard]] std::string Name() const override { return "canned"; }
  [[nodiscard]] bool IsBlocking() const override { return false; }
  reasoning::BackendReply Answer(const reasoning::VlmRequest&, double send_time_s, std::stop_token) override {
    reasoning::BackendReply r;
    r.status = status_;
    r.raw_text = R"({"values": [{"image": 1, "value": 0.5}, {"image": 2, "value": 0.5}]})";
    r.usage.attempts = 1;
    r.receive_time_s = send_time_s + 2.0;
    ++calls;
    return r;
  }
  int calls = 0;

 private:
  Status status_;
};

const Vec3d kTarget(20.0, 0.0, 1.0);

std::vector<std::uint8_t> Pixels(std::uint8_t v) { return std::vector<std::uint8_t>(4 * 3 * 3, v); }

reasoning::Keyframe Frame(std::uint64_t id, double stamp_s, std::uint8_t fill) {
  reasoning::Keyframe k;
  k.id = id;
  k.stamp_s = stamp_s;
  k.image.width = 4;
  k.image.height = 3;
  k.image.rgb = Pixels(fill);
  return k;
}

TEST(OracleScoreTest, FacingTheTargetScoresTheCeilingAndAwayTheFloor) {
  const DiagnosticsOptions o;  // exponent 2, floor 0.05, ceiling 0.95
  EXPECT_NEAR(OracleScore(o, map::CameraPoseLookingAlong(Vec3d(0, 0, 2), 0.0), kTarget), 0.95, 1e-12);
  EXPECT_NEAR(OracleScore(o, map::CameraPoseLookingAlong(Vec3d(0, 0, 2), std::numbers::pi), kTarget), 0.05, 1e-12);
  // 90 degrees off: ((1 + 0) / 2)^2 = 0.25 of the way up.
  EXPECT_NEAR(OracleScore(o, map::CameraPoseLookingAlong(Vec3d(0, 0, 2), std::numbers::pi / 2), kTarget),
              0.05 + 0.9 * 0.25, 1e-12);
  // The bearing is the camera's own: a camera past the target looking along +x faces away.
  EXPECT_NEAR(OracleScore(o, map::CameraPoseLookingAlong(Vec3d(40, 0, 2), 0.0), kTarget), 0.05, 1e-12);
}

TEST(OracleValueVlmTest, ReplacesTask1ValuesByTheFacingOfEachKeyframesCamera) {
  auto inner = std::make_unique<CannedVlm>();
  CannedVlm* canned = inner.get();
  OracleValueVlm dut(std::move(inner), DiagnosticsOptions{}, kTarget);
  // Two cameras at the same stamp (told apart by their pixels): one facing the target, one away.
  dut.RecordFrame(3.0, Pixels(10), map::CameraPoseLookingAlong(Vec3d(0, 0, 2), std::numbers::pi));
  dut.RecordFrame(3.0, Pixels(20), map::CameraPoseLookingAlong(Vec3d(0, 0, 2), 0.0));
  reasoning::Task1Request request;
  request.instruction = "the tent";
  request.keyframes = {Frame(7, 3.0, 20), Frame(8, 3.0, 10)};
  const reasoning::BackendReply reply = dut.Answer(request, 10.0, {});
  ASSERT_TRUE(reply.status.ok()) << reply.status.ToString();
  EXPECT_EQ(canned->calls, 1);
  EXPECT_EQ(reply.receive_time_s, 12.0) << "the inner back end's latency is kept";
  Result<reasoning::Task1Answer> parsed = reasoning::ParseTask1Answer(reply.raw_text, request);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString() << " in " << reply.raw_text;
  ASSERT_EQ(parsed->values.size(), 2u);
  EXPECT_NEAR(parsed->values[0], 0.95, 1e-9);
  EXPECT_NEAR(parsed->values[1], 0.05, 1e-9);
  EXPECT_EQ(dut.answered(), 1);
}

TEST(OracleValueVlmTest, AKeyframeNeverRecordedIsAnInternalErrorNamingIt) {
  OracleValueVlm dut(std::make_unique<CannedVlm>(), DiagnosticsOptions{}, kTarget);
  dut.RecordFrame(3.0, Pixels(10), map::CameraPoseLookingAlong(Vec3d(0, 0, 2), 0.0));
  reasoning::Task1Request request;
  request.instruction = "the tent";
  request.keyframes = {Frame(7, 3.0, 10), Frame(8, 3.0, 99)};  // same stamp, other pixels
  const reasoning::BackendReply reply = dut.Answer(request, 10.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kInternal);
  EXPECT_NE(reply.status.message().find("keyframes[1]"), std::string::npos) << reply.status.ToString();
  EXPECT_EQ(dut.answered(), 0);
}

TEST(OracleValueVlmTest, OtherTasksAndFailuresAreTheInnerBackEndsUnchanged) {
  OracleValueVlm dut(std::make_unique<CannedVlm>(), DiagnosticsOptions{}, kTarget);
  reasoning::Task0Request task0;
  task0.instruction = "the tent";
  task0.k = 3;
  const reasoning::BackendReply reply0 = dut.Answer(task0, 1.0, {});
  EXPECT_TRUE(reply0.status.ok());
  EXPECT_EQ(reply0.raw_text, R"({"values": [{"image": 1, "value": 0.5}, {"image": 2, "value": 0.5}]})");

  OracleValueVlm failing(std::make_unique<CannedVlm>(Unavailable("HTTP 500")), DiagnosticsOptions{}, kTarget);
  reasoning::Task1Request request;
  request.instruction = "the tent";
  request.keyframes = {Frame(7, 3.0, 10)};  // not recorded: the failure comes first
  const reasoning::BackendReply reply1 = failing.Answer(request, 1.0, {});
  EXPECT_EQ(reply1.status.code(), StatusCode::kUnavailable);
  EXPECT_EQ(failing.answered(), 0);
}

TEST(DiagnosticsOptionsTest, OffByDefaultAndBadBoundsNameTheKey) {
  EXPECT_FALSE(EpisodeConfig().diagnostics.oracle_value);
  EpisodeConfig config;
  ASSERT_TRUE(LoadOptionsFromYaml("diagnostics:\n  oracle_value: true\n  oracle_value_exponent: 4\n", "t.yaml", &config).ok());
  EXPECT_TRUE(config.diagnostics.oracle_value);
  EXPECT_EQ(config.diagnostics.oracle_value_exponent, 4.0);
  EXPECT_EQ(config.Validate(), "");
  config.diagnostics.oracle_value_ceiling = 0.01;
  EXPECT_NE(config.Validate().find("diagnostics.oracle_value_ceiling"), std::string::npos) << config.Validate();
  EXPECT_FALSE(LoadOptionsFromYaml("diagnostics:\n  oracle_valu: true\n", "t.yaml", &config).ok());
}

}  // namespace
}  // namespace airhunt::harness
