// ViewerServer (viewer_server.hpp): routes on a free localhost port.
#include "airhunt/replay/viewer_server.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/writer.hpp"
#include "synthetic_episode.hpp"

namespace airhunt::replay {
namespace {

namespace fs = std::filesystem;

TEST(ViewerOptions, ValidateQuotesTheBadValue) {
  ViewerOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.port = 70000;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("port = 70000"));
}

TEST(ViewerServer, MissingPageIsNotFound) {
  ViewerOptions o;
  o.web_dir = "/no/such/dir";
  auto s = ViewerServer::Create("x", ReplayLog{}, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(s.status().message(), ::testing::HasSubstr("AIRHUNT_BUILD_VIEWER"));
}

TEST(ViewerServer, ServesPageReplayAndInfo) {
  const fs::path dir = fs::temp_directory_path() / "airhunt_viewer_server_test";
  fs::create_directories(dir);
  std::ofstream(dir / "index.html") << "<html>viewer</html>";
  const std::string replay = (dir / "r.replay.gz").string();
  {
    auto w = ReplayWriter::Open(replay, testing::SyntheticHeader());  // no world family: no raster
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, {}).ok());
  }
  auto log = ReadReplay(replay);
  ASSERT_TRUE(log.ok());
  ViewerOptions o;
  o.port = 0;
  o.web_dir = dir.string();
  auto server = ViewerServer::Create(replay, *log, o);
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  ASSERT_GT((*server)->port(), 0);
  std::thread t([&] { EXPECT_TRUE((*server)->Run().ok()); });
  httplib::Client client("127.0.0.1", (*server)->port());
  client.set_connection_timeout(5);
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_THAT(page->body, ::testing::HasSubstr("viewer"));
  auto info = client.Get("/api/info");
  ASSERT_TRUE(info);
  const auto j = nlohmann::json::parse(info->body);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["records"], log->record_count);
  EXPECT_EQ(j["world"], false);
  auto bytes = client.Get("/api/replay");
  ASSERT_TRUE(bytes);
  EXPECT_EQ(bytes->body.size(), fs::file_size(replay));
  EXPECT_EQ(static_cast<unsigned char>(bytes->body[0]), 0x1f);  // gzip magic, not re-encoded
  auto world = client.Get("/api/world");
  ASSERT_TRUE(world);
  EXPECT_EQ(world->status, 404);
  (*server)->Stop();
  t.join();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace airhunt::replay
