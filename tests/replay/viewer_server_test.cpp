// ViewerServer (viewer_server.hpp): routes on a free localhost port.
#include "airhunt/replay/viewer_server.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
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

TEST(ViewerHost, LoopbackNamesAndAddresses) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "LOCALHOST", "::1", "[::1]", "::ffff:127.0.0.1"}) {
    EXPECT_TRUE(IsLoopbackHost(h)) << h;
  }
  for (const char* h : {"0.0.0.0", "::", "192.168.1.5", "example.com", "128.0.0.1", ""}) {
    EXPECT_FALSE(IsLoopbackHost(h)) << h;
  }
}

// Regression (issue 23): the Host header was not checked, so a page whose DNS name was rebound to
// 127.0.0.1 could read /api/info and /api/replay.
TEST(ViewerHost, AcceptsOnlyThisServersNamesAndIpLiterals) {
  EXPECT_TRUE(AllowedViewerHost("127.0.0.1:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(AllowedViewerHost("localhost:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(AllowedViewerHost("localhost", "127.0.0.1", 8080));
  EXPECT_TRUE(AllowedViewerHost("[::1]:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(AllowedViewerHost("192.168.1.5:8080", "0.0.0.0", 8080));  // an address cannot be rebound
  EXPECT_TRUE(AllowedViewerHost("viewer.lan:8080", "viewer.lan", 8080));
  EXPECT_FALSE(AllowedViewerHost("evil.example:8080", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("localhost.evil.example:8080", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("localhost:9090", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("localhost:", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("localhost:80a", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("::1", "127.0.0.1", 8080));  // IPv6 needs brackets in a Host header
  EXPECT_FALSE(AllowedViewerHost("[evil]:8080", "127.0.0.1", 8080));
  EXPECT_FALSE(AllowedViewerHost("", "127.0.0.1", 8080));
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

// A connected TCP socket to 127.0.0.1:port, or -1.
int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends `request` bytes as they are (no client-side encoding) and returns the status line.
std::string RawRequest(int port, const std::string& request) {
  const int fd = Connect(port);
  if (fd < 0) return "connect failed";
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  if (::send(fd, request.data(), request.size(), 0) != static_cast<ssize_t>(request.size())) {
    ::close(fd);
    return "send failed";
  }
  std::string reply;
  char buf[4096];
  ssize_t n = 0;
  while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) reply.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return reply.substr(0, reply.find("\r\n"));
}

std::string Get(int port, const std::string& target, const std::string& host) {
  return RawRequest(port, "GET " + target + " HTTP/1.1\r\n" + (host.empty() ? "" : "Host: " + host + "\r\n") +
                              "Connection: close\r\n\r\n");
}

// A server on a free port serving a page and a one-episode replay.
class ViewerServerRequests : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airhunt_viewer_requests_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "index.html") << "<html>viewer</html>";
    const std::string replay = (dir_ / "r.replay.gz").string();
    {
      auto w = ReplayWriter::Open(replay, testing::SyntheticHeader());
      ASSERT_TRUE(w.ok());
      ASSERT_TRUE(testing::WriteSyntheticEpisode(&*w, {}).ok());
    }
    auto log = ReadReplay(replay);
    ASSERT_TRUE(log.ok());
    ViewerOptions o;
    o.port = 0;
    o.web_dir = dir_.string();
    auto server = ViewerServer::Create(replay, *log, o);
    ASSERT_TRUE(server.ok()) << server.status().ToString();
    server_ = std::move(server).value();
    port_ = server_->port();
    thread_ = std::thread([this] { EXPECT_TRUE(server_->Run().ok()); });
    host_ = "127.0.0.1:" + std::to_string(port_);
    // Wait until it answers.
    for (int i = 0; i < 100 && Get(port_, "/", host_).find("200") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void TearDown() override {
    if (server_) server_->Stop();
    if (thread_.joinable()) thread_.join();
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::unique_ptr<ViewerServer> server_;
  std::thread thread_;
  int port_ = 0;
  std::string host_;
};

// Regression (issue 23): the decoded NUL cut the file name the static handler opened, so
// /index.html%00.js served index.html as JavaScript.
TEST_F(ViewerServerRequests, ControlCharactersInThePathAreRefused) {
  EXPECT_EQ(Get(port_, "/index.html", host_), "HTTP/1.1 200 OK");
  EXPECT_EQ(Get(port_, "/index.html%00.js", host_), "HTTP/1.1 400 Bad Request");
  EXPECT_EQ(Get(port_, "/index.html%0a", host_), "HTTP/1.1 400 Bad Request");
  EXPECT_EQ(Get(port_, "/index.html%7f", host_), "HTTP/1.1 400 Bad Request");
  EXPECT_EQ(Get(port_, "/api/info%00", host_), "HTTP/1.1 400 Bad Request");
}

TEST_F(ViewerServerRequests, ForeignHostHeadersAreRefused) {
  EXPECT_EQ(Get(port_, "/api/info", "localhost:" + std::to_string(port_)), "HTTP/1.1 200 OK");
  EXPECT_EQ(Get(port_, "/api/info", "evil.example:" + std::to_string(port_)), "HTTP/1.1 421 Misdirected Request");
  EXPECT_EQ(Get(port_, "/api/replay", "evil.example"), "HTTP/1.1 421 Misdirected Request");
  EXPECT_EQ(Get(port_, "/", ""), "HTTP/1.1 421 Misdirected Request");
}

// Regression (issue 23): 20 idle connections held every worker (httplib's default of 8 on two
// cores) until their 5 s timeouts: a new request waited 17.5 s.
TEST_F(ViewerServerRequests, IdleConnectionsDoNotStallANewRequest) {
  std::vector<int> idle;
  for (int i = 0; i < 20; ++i) {
    const int fd = Connect(port_);
    ASSERT_GE(fd, 0);
    idle.push_back(fd);
  }
  // Half a request on some of them, nothing on the others.
  for (std::size_t i = 0; i < idle.size(); i += 2) ASSERT_GT(::send(idle[i], "GET / HTTP/1.1\r\n", 16, 0), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(Get(port_, "/api/info", host_), "HTTP/1.1 200 OK");
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(elapsed_s, 1.0);
  for (int fd : idle) ::close(fd);
}

}  // namespace
}  // namespace airhunt::replay
