// Round trip, streaming and error reporting of the replay log (writer.hpp, reader.hpp, records.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/writer.hpp"
#include "synthetic_episode.hpp"

namespace airhunt::replay {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class ReplayLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("airhunt_replay_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string ReadBytes(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  static void WriteBytes(const std::string& p, const std::string& bytes) {
    std::ofstream f(p, std::ios::binary);
    f << bytes;
  }
  static void WriteGzipText(const std::string& p, const std::string& text) {
    gzFile f = gzopen(p.c_str(), "wb");
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
  }
  fs::path dir_;
};

TEST_F(ReplayLogTest, EveryRecordKindRoundTrips) {
  const std::string path = Path("all.replay.gz");
  ReplayHeader h = testing::SyntheticHeader();
  h.world_family = "cabinlake";
  h.world_size_m = 120.0;
  auto w = ReplayWriter::Open(path, h);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  ASSERT_TRUE(w->Write(PoseSample{1.25, PoseYaw{Vec3d(1.5, -2.25, 3.125), 0.5}, Vec3d(0.5, 0.25, -0.125)}).ok());
  TourRecord tour{2.0, {PoseYaw{Vec3d(0, 0, 5), 0.0}, PoseYaw{Vec3d(10, 5, 5), 1.5}}, {17}, 12.75, "sgcp"};
  ASSERT_TRUE(w->Write(tour).ok());
  ClusterRecord clusters{3.0, {FrontierCluster{5, Vec3d(1, 2, 3), 0.625, 40, PoseYaw{Vec3d(2, 2, 3), -1.0}},
                               FrontierCluster{6, Vec3d(-1, -2, 3), 0.125, 7, std::nullopt}}};
  ASSERT_TRUE(w->Write(clusters).ok());
  ValueSnapshot values{4.0, 0.4, true, {{-3, 7, 2, 200, 100}, {-2, 7, 2, 0, 255}, {100, -50, 9, 17, 1}}};
  ASSERT_TRUE(w->Write(values).ok());
  ASSERT_TRUE(w->Write(DetectionRecord{5.0, "left", "tent", 0.875, Vec3d(9, 8, 0.5), {1, 2, 30, 40}, 42}).ok());
  ASSERT_TRUE(w->Write(ObjectRecord{6.0, 3, "tent", Vec3d(9, 8, 0.5), Vec3d(2, 2, 1), 0.5, 4, "verified"}).ok());
  reasoning::QueryLogRecord q;
  q.answer.task = reasoning::VlmTask::kTask1;
  q.answer.send_time_s = 6.5;
  q.answer.receive_time_s = 9.25;
  q.answer.raw_text = "{\"values\": [0.5]}";
  q.request_summary = {{"keyframes", {1, 2}}};
  const VlmQueryRecord vq = FromQueryLog(q);
  EXPECT_EQ(vq.task, "task1");
  EXPECT_EQ(vq.status, "ok");
  ASSERT_TRUE(w->Write(vq).ok());
  ASSERT_TRUE(w->Write(StateTransition{7.0, "search", "navigate", "target verified"}).ok());
  ASSERT_TRUE(w->Write(FrameRecord{8.0, 6.5, "front", PoseYaw{Vec3d(1, 1, 5), 0.25}, 4, 2, "png",
                                   {0, 1, 2, 253, 254, 255, 10}, "coverage keyframe 1"}).ok());
  ASSERT_TRUE(w->Close(EpisodeEnd{9.5, "success", {{"spl", 0.75}}}).ok());

  auto log_or = ReadReplay(path);
  ASSERT_TRUE(log_or.ok()) << log_or.status().ToString();
  const ReplayLog& log = *log_or;
  EXPECT_TRUE(log.complete);
  EXPECT_EQ(log.record_count, 11u);
  EXPECT_EQ(log.header.format_version, kFormatVersion);
  EXPECT_THAT(log.header.airhunt_version, HasSubstr("0.1.0"));
  EXPECT_EQ(log.header.world_family, "cabinlake");
  EXPECT_EQ(log.header.world_seed, 7u);
  EXPECT_EQ(log.header.world_size_m, 120.0);
  EXPECT_EQ(log.header.instruction, "fly to the red car");
  EXPECT_EQ(log.header.target_instance_id, 42u);
  EXPECT_EQ(log.header.target_box.max, Vec3d(42, 20, 1.5));
  EXPECT_EQ(log.header.start_pose.p_W, Vec3d(-40, -20, 5));
  EXPECT_EQ(log.header.config_hash, "0123456789abcdef");
  EXPECT_EQ(log.header.metadata["run_seed"], 3);

  ASSERT_EQ(log.poses.size(), 1u);
  EXPECT_EQ(log.poses[0].t_s, 1.25);
  EXPECT_EQ(log.poses[0].pose.p_W, Vec3d(1.5, -2.25, 3.125));
  EXPECT_EQ(log.poses[0].velocity_W, Vec3d(0.5, 0.25, -0.125));
  ASSERT_EQ(log.tours.size(), 1u);
  EXPECT_EQ(log.tours[0].waypoints.size(), 2u);
  EXPECT_EQ(log.tours[0].waypoints[1].p_W, Vec3d(10, 5, 5));
  EXPECT_EQ(log.tours[0].waypoints[1].yaw_rad, 1.5);
  EXPECT_EQ(log.tours[0].cluster_ids, std::vector<int>{17});
  EXPECT_EQ(log.tours[0].strategy, "sgcp");
  ASSERT_EQ(log.clusters.size(), 1u);
  ASSERT_EQ(log.clusters[0].clusters.size(), 2u);
  EXPECT_EQ(log.clusters[0].clusters[0].value, 0.625);
  ASSERT_TRUE(log.clusters[0].clusters[0].viewpoint.has_value());
  EXPECT_EQ(log.clusters[0].clusters[0].viewpoint->yaw_rad, -1.0);
  EXPECT_FALSE(log.clusters[0].clusters[1].viewpoint.has_value());
  ASSERT_EQ(log.values.size(), 1u);
  EXPECT_TRUE(log.values[0].full);
  EXPECT_EQ(log.values[0].voxels, values.voxels);
  ASSERT_EQ(log.detections.size(), 1u);
  EXPECT_EQ(log.detections[0].category, "tent");
  EXPECT_EQ(log.detections[0].box_px, (std::array<int, 4>{1, 2, 30, 40}));
  EXPECT_EQ(log.detections[0].instance_id, 42u);
  ASSERT_EQ(log.objects.size(), 1u);
  EXPECT_EQ(log.objects[0].status, "verified");
  EXPECT_EQ(log.objects[0].size_m, Vec3d(2, 2, 1));
  ASSERT_EQ(log.vlm_queries.size(), 1u);
  EXPECT_EQ(log.vlm_queries[0].send_time_s, 6.5);
  EXPECT_EQ(log.vlm_queries[0].receive_time_s, 9.25);
  EXPECT_EQ(log.vlm_queries[0].detail, vq.detail);
  ASSERT_EQ(log.transitions.size(), 1u);
  EXPECT_EQ(log.transitions[0].to, "navigate");
  ASSERT_EQ(log.frames.size(), 1u);
  EXPECT_EQ(log.frames[0].bytes, (std::vector<std::uint8_t>{0, 1, 2, 253, 254, 255, 10}));
  EXPECT_EQ(log.frames[0].format, "png");
  EXPECT_EQ(log.frames[0].note, "coverage keyframe 1");
  ASSERT_TRUE(log.frames[0].taken_t_s.has_value());  // optional `taken_t`: a batch image's own time
  EXPECT_DOUBLE_EQ(*log.frames[0].taken_t_s, 6.5);
  ASSERT_TRUE(log.end.has_value());
  EXPECT_EQ(log.end->outcome, "success");
  EXPECT_EQ(log.end->metrics["spl"], 0.75);
  EXPECT_DOUBLE_EQ(log.Duration(), 9.5);
}

TEST_F(ReplayLogTest, PositionsAreKeptToTheMillimetre) {
  const std::string path = Path("mm.replay.gz");
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w->Write(PoseSample{0.1234567, PoseYaw{Vec3d(1.23456789, 2.0004, -3.0006), 0.0}, Vec3d::Zero()}).ok());
  ASSERT_TRUE(w->Close().ok());
  auto log = ReadReplay(path);
  ASSERT_TRUE(log.ok());
  EXPECT_NEAR(log->poses[0].pose.p_W.x(), 1.23456789, 5e-4);
  EXPECT_NEAR(log->poses[0].pose.p_W.z(), -3.0006, 5e-4);
  EXPECT_NEAR(log->poses[0].t_s, 0.1234567, 5e-4);
  EXPECT_EQ(log->end->outcome, "unknown");
}

TEST_F(ReplayLogTest, NonFiniteNumbersAreRefusedByTheWriter) {
  auto w = ReplayWriter::Open(Path("nan.replay.gz"), testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  const Status s = w->Write(PoseSample{1.0, PoseYaw{Vec3d(0, std::nan(""), 0), 0.0}, Vec3d::Zero()});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("/p/1"));
  EXPECT_EQ(w->Write(FrameRecord{}).code(), StatusCode::kInvalidArgument);
}

TEST_F(ReplayLogTest, CloseTwiceIsAnError) {
  auto w = ReplayWriter::Open(Path("twice.replay.gz"), testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w->Close().ok());
  EXPECT_EQ(w->Close().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(w->Write(StateTransition{}).code(), StatusCode::kInvalidArgument);
}

TEST_F(ReplayLogTest, OpenFailsWithIoErrorInAMissingDirectory) {
  auto w = ReplayWriter::Open(Path("no/such/dir/x.replay.gz"), testing::SyntheticHeader());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), StatusCode::kIoError);
  EXPECT_THAT(w.status().message(), HasSubstr("no/such/dir/x.replay.gz"));
}

TEST_F(ReplayLogTest, AKilledRunLeavesAReadablePrefix) {
  const std::string path = Path("live.replay.gz");
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  testing::SyntheticSizes sizes;
  ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, sizes, /*close=*/false).ok());
  const std::size_t written = w->records_written();
  // Copy while the writer is still open: what a kill -9 leaves on disk (no gzip trailer).
  const std::string killed = Path("killed.replay.gz");
  fs::copy_file(path, killed);

  auto strict = ReadReplay(killed);
  ASSERT_FALSE(strict.ok());
  EXPECT_EQ(strict.status().code(), StatusCode::kParseError);
  EXPECT_THAT(strict.status().message(), HasSubstr("truncated"));
  EXPECT_THAT(strict.status().message(), HasSubstr("after record " + std::to_string(written)));

  ReadOptions lenient;
  lenient.allow_truncated = true;
  auto prefix = ReadReplay(killed, lenient);
  ASSERT_TRUE(prefix.ok()) << prefix.status().ToString();
  EXPECT_FALSE(prefix->complete);
  EXPECT_EQ(prefix->record_count, written);
  EXPECT_EQ(prefix->poses.size(), 301u);  // 30 s at 10 Hz, both ends included
  EXPECT_FALSE(prefix->end.has_value());
  EXPECT_THAT(prefix->truncation, HasSubstr("truncated"));
}

TEST_F(ReplayLogTest, AFileCutInTheMiddleNamesWhereItStops) {
  const std::string path = Path("full.replay.gz");
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, {}).ok());
  const std::string bytes = ReadBytes(path);
  const std::string cut = Path("cut.replay.gz");
  WriteBytes(cut, bytes.substr(0, bytes.size() / 2));
  auto r = ReadReplay(cut);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_THAT(r.status().message(), HasSubstr("cut.replay.gz"));
  EXPECT_THAT(r.status().message(), HasSubstr("record"));
  EXPECT_THAT(r.status().message(), HasSubstr("truncated"));
}

// Regression (issue 23): zlib drops the block whose check fails, so a CRC error looked like a
// file cut inside a record ("truncated").
TEST_F(ReplayLogTest, ACrcErrorIsReportedAsACrcError) {
  const std::string path = Path("crc.replay.gz");
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, {}).ok());
  std::string bytes = ReadBytes(path);
  bytes[bytes.size() - 8] = static_cast<char>(bytes[bytes.size() - 8] ^ 0x5a);  // the trailer's CRC-32
  WriteBytes(path, bytes);
  auto r = ReadReplay(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_THAT(r.status().message(), HasSubstr("crc.replay.gz"));
  EXPECT_THAT(r.status().message(), HasSubstr("gzip CRC check failed (" ));
  EXPECT_THAT(r.status().message(), HasSubstr("the file is corrupt"));
  EXPECT_THAT(r.status().message(), ::testing::Not(HasSubstr("the file is truncated")));
  EXPECT_THAT(r.status().message(), ::testing::Not(HasSubstr("ends inside this record")));
  ReadOptions lenient;
  lenient.allow_truncated = true;
  auto prefix = ReadReplay(path, lenient);
  ASSERT_TRUE(prefix.ok()) << prefix.status().ToString();
  EXPECT_FALSE(prefix->complete);
  EXPECT_THAT(prefix->truncation, HasSubstr("CRC"));
}

// Found by fuzzing (issue 23, fuzz/corpus/replay/type_not_a_string.jsonl): a record whose "type"
// is not a string threw nlohmann::json::type_error out of the reader; now a ParseError.
TEST_F(ReplayLogTest, ATypeThatIsNotAStringIsAnError) {
  const std::string header = R"({"type":"header","format_version":1,"airhunt_version":"x","world":{"family":"","seed":1,"size_m":0},"instruction":"i","method":"m","target":{"instance_id":0,"description":"","box":null},"start":[0,0,0,0],"config_hash":"","value_resolution_m":0.4})";
  auto first = ParseReplayText(R"({"type":7,"format_version":1})" "\n", "t.jsonl");
  ASSERT_FALSE(first.ok());
  EXPECT_EQ(first.status().code(), StatusCode::kParseError);
  EXPECT_THAT(first.status().message(), HasSubstr("the first record must be the header"));
  auto second = ParseReplayText(header + "\n" + R"({"type":["pose"],"t":0})" "\n", "t.jsonl");
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kParseError);
  EXPECT_THAT(second.status().message(), HasSubstr("t.jsonl' record 2"));
}

// Regression (issue 23): a 306 KB file holding one 300 MB line took 1.25 GB to read.
TEST_F(ReplayLogTest, AnOverlongRecordIsRefusedNamingTheLine) {
  const std::string header = R"({"type":"header","format_version":1,"airhunt_version":"x","world":{"family":"","seed":1,"size_m":0},"instruction":"i","method":"m","target":{"instance_id":0,"description":"","box":null},"start":[0,0,0,0],"config_hash":"","value_resolution_m":0.4})";
  const std::string path = Path("long.replay.gz");
  WriteGzipText(path, header + "\n{\"type\":\"pose\",\"pad\":\"" + std::string(300000, 'a') + "\"}\n");
  ReadOptions small;
  small.max_record_bytes = 100000;
  auto r = ReadReplay(path, small);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_THAT(r.status().message(), HasSubstr("long.replay.gz' record 2 (line 2, byte " +
                                              std::to_string(header.size() + 1) + "): the record is longer than 100000 bytes"));
  auto text = ParseReplayText(header + "\n" + std::string(200000, 'x'), "t.jsonl", small);
  ASSERT_FALSE(text.ok());
  EXPECT_THAT(text.status().message(), HasSubstr("t.jsonl' record 2 (line 2"));
  EXPECT_THAT(text.status().message(), HasSubstr("longer than 100000 bytes"));
}

TEST_F(ReplayLogTest, ADirectoryIsNamedAsADirectory) {
  auto r = ReadReplay(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("is a directory, not a file"));
}

TEST_F(ReplayLogTest, MissingEndRecordIsTruncation) {
  const std::string path = Path("noend.replay.gz");
  {
    auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(w->Write(StateTransition{1.0, "a", "b", ""}).ok());
  }  // destroyed without Close(): complete gzip, no end record
  auto r = ReadReplay(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("without its end record"));
  EXPECT_THAT(r.status().message(), HasSubstr("after record 2"));
}

TEST_F(ReplayLogTest, MalformedFilesGiveErrorsNamingTheRecord) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::string header = R"({"type":"header","format_version":1,"airhunt_version":"x","world":{"family":"","seed":1,"size_m":0},"instruction":"i","method":"m","target":{"instance_id":0,"description":"","box":null},"start":[0,0,0,0],"config_hash":"","value_resolution_m":0.4})";
  const std::vector<Case> cases = {
      {"hello world\n", "record 1 (line 1, byte 0): not a JSON object"},
      {R"({"type":"pose","t":0,"p":[0,0,0,0],"v":[0,0,0]})" "\n", "first record must be the header"},
      {header + "\n" + R"({"type":"teleport","t":1})" + "\n", "record 2 (line 2, byte " + std::to_string(header.size() + 1) + "): unknown record type \"teleport\""},
      {header + "\n" + R"({"type":"pose","t":1,"p":[0,0,0],"v":[0,0,0]})" + "\n", "record 2 (line 2, byte"},
      {header + "\n" + R"({"type":"pose","t":"soon","p":[0,0,0,0],"v":[0,0,0]})" + "\n", "field 't' must be a number, got \"soon\""},
      {header + "\n" + R"({"type":"transition","t":1,"from":"a","to":"b"})" + "\n", "missing field 'reason'"},
      {header + "\n" + R"({"type":"values","t":1,"res":0.4,"full":true,"vox":[1,2,3,4]})" + "\n", "5 integers per voxel"},
      {header + "\n" + R"({"type":"values","t":1,"res":0.4,"full":true,"vox":[1,2,3,4,300]})" + "\n", "outside 0..255"},
      {header + "\n" + R"({"type":"frame","t":1,"camera":"front","pose":[0,0,0,0],"w":1,"h":1,"format":"jpeg","data":"@@@@"})" + "\n", "invalid base64"},
      {header + "\n" + header + "\n", "a second header"},
      {R"({"type":"header","format_version":99})" "\n", "format_version 99 is newer"},
      {header + "\n" + R"({"type":"end","t":1,"outcome":"x"})" + "\n" + R"({"type":"end","t":2,"outcome":"x"})" + "\n", "after the end record"},
      {"", "is empty"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = Path("bad" + std::to_string(i) + ".replay.gz");
    WriteGzipText(path, cases[i].text);
    auto r = ReadReplay(path);
    ASSERT_FALSE(r.ok()) << "case " << i;
    EXPECT_EQ(r.status().code(), StatusCode::kParseError) << "case " << i;
    EXPECT_THAT(r.status().message(), HasSubstr(cases[i].expected)) << "case " << i;
    EXPECT_THAT(r.status().message(), HasSubstr(path)) << "case " << i;
  }
}

TEST_F(ReplayLogTest, NotAFileIsNotFound) {
  auto r = ReadReplay(Path("missing.replay.gz"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

TEST_F(ReplayLogTest, BinaryGarbageIsAParseErrorNotACrash) {
  std::string junk;
  for (int i = 0; i < 5000; ++i) junk.push_back(static_cast<char>((i * 7919) % 256));
  WriteBytes(Path("junk.bin"), junk);
  auto r = ReadReplay(Path("junk.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
}

TEST_F(ReplayLogTest, ValuesAtAppliesDeltasInOrder) {
  ReplayLog log;
  log.values.push_back(ValueSnapshot{1.0, 0.4, true, {{0, 0, 0, 10, 20}, {1, 0, 0, 30, 40}}});
  log.values.push_back(ValueSnapshot{2.0, 0.4, false, {{0, 0, 0, 50, 60}, {2, 0, 0, 70, 80}}});
  log.values.push_back(ValueSnapshot{3.0, 0.4, false, {{1, 0, 0, 0, 0}}});
  log.values.push_back(ValueSnapshot{4.0, 0.4, true, {{5, 5, 5, 1, 1}}});
  EXPECT_TRUE(log.ValuesAt(0.5).empty());
  const auto at1 = log.ValuesAt(1.0);
  ASSERT_EQ(at1.size(), 2u);
  EXPECT_EQ(at1[0].value_q, 10);
  const auto at2 = log.ValuesAt(2.5);
  ASSERT_EQ(at2.size(), 3u);
  EXPECT_EQ(at2[0].value_q, 50);
  EXPECT_EQ(log.ValuesAt(3.0).size(), 2u);  // voxel (1, 0, 0) removed by confidence 0
  const auto at4 = log.ValuesAt(10.0);
  ASSERT_EQ(at4.size(), 1u);  // a full snapshot replaces everything
  EXPECT_EQ(at4[0].x, 5);
}

TEST_F(ReplayLogTest, PoseAtPicksTheLatestSampleNotAfterT) {
  ReplayLog log;
  EXPECT_FALSE(log.PoseAt(1.0).has_value());
  log.poses = {PoseSample{1.0, PoseYaw{Vec3d(1, 0, 0), 0}, Vec3d::Zero()}, PoseSample{2.0, PoseYaw{Vec3d(2, 0, 0), 0}, Vec3d::Zero()}};
  EXPECT_EQ(log.PoseAt(0.0)->pose.p_W.x(), 1.0);
  EXPECT_EQ(log.PoseAt(1.5)->pose.p_W.x(), 1.0);
  EXPECT_EQ(log.PoseAt(2.0)->pose.p_W.x(), 2.0);
  EXPECT_EQ(log.PoseAt(9.0)->pose.p_W.x(), 2.0);
}

TEST_F(ReplayLogTest, SkipFrameBytesKeepsFrameMetadata) {
  const std::string path = Path("frames.replay.gz");
  auto w = ReplayWriter::Open(path, testing::SyntheticHeader());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, {}).ok());
  ReadOptions o;
  o.skip_frame_bytes = true;
  auto log = ReadReplay(path, o);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->frames.size(), 3u);
  EXPECT_TRUE(log->frames[0].bytes.empty());
  EXPECT_EQ(log->frames[0].width, 16);
}

}  // namespace
}  // namespace airhunt::replay
