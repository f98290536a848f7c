#pragma once
// Loopback test servers for the OpenAI-compatible client: an HTTP server (cpp-httplib on
// 127.0.0.1, ephemeral port) whose replies a test scripts, a TCP server that drops every
// connection, and a port where nothing listens. No test touches a real network.

#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace airhunt::reasoning::testing {

struct RecordedRequest {
  std::string method;
  std::string path;
  std::string authorization;
  std::string content_type;
  std::string body;
};

// A chat-completions response body with `content` as the assistant message.
inline std::string ChatResponse(const std::string& content) {
  nlohmann::json j = {{"id", "chatcmpl-test"},
                      {"object", "chat.completion"},
                      {"model", "test-model"},
                      {"choices", {{{"index", 0},
                                    {"message", {{"role", "assistant"}, {"content", content}}},
                                    {"finish_reason", "stop"}}}},
                      {"usage", {{"prompt_tokens", 120}, {"completion_tokens", 30}, {"total_tokens", 150}}}};
  return j.dump();
}

// Where slow handlers wait: until the test releases them (or their time is up).
class ReleaseGate {
 public:
  void Wait(double max_s) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::duration<double>(max_s), [this] { return released_; });
  }
  void Release() {
    {
      std::lock_guard lock(mutex_);
      released_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool released_ = false;
};

class FakeVlmServer {
 public:
  // `handler(request, response, call_index)` fills the response; call_index counts from 0.
  using Handler = std::function<void(const httplib::Request&, httplib::Response&, int)>;

  explicit FakeVlmServer(Handler handler) : handler_(std::move(handler)) {
    server_.Post(".*", [this](const httplib::Request& req, httplib::Response& res) {
      int index = 0;
      {
        std::lock_guard lock(mutex_);
        requests_.push_back({req.method, req.path, req.get_header_value("Authorization"),
                             req.get_header_value("Content-Type"), req.body});
        index = static_cast<int>(requests_.size()) - 1;
      }
      handler_(req, res, index);
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("FakeVlmServer: cannot bind 127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
  }

  ~FakeVlmServer() {
    Release();
    server_.stop();
    thread_.join();
  }

  FakeVlmServer(const FakeVlmServer&) = delete;
  FakeVlmServer& operator=(const FakeVlmServer&) = delete;

  [[nodiscard]] std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  [[nodiscard]] int calls() const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(requests_.size());
  }
  [[nodiscard]] std::vector<RecordedRequest> requests() const {
    std::lock_guard lock(mutex_);
    return requests_;
  }

  // For slow replies: a handler waits here until the test ends (or max_s passes).
  void WaitForRelease(double max_s) { gate_.Wait(max_s); }
  void Release() { gate_.Release(); }

 private:
  Handler handler_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  mutable std::mutex mutex_;
  ReleaseGate gate_;
  std::vector<RecordedRequest> requests_;
};

// Accepts TCP connections on 127.0.0.1, reads a little, and closes them without a reply.
class DroppingServer {
 public:
  DroppingServer() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd_, 8) != 0) {
      throw std::runtime_error("DroppingServer: cannot listen on 127.0.0.1");
    }
    socklen_t len = sizeof(addr);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { Run(); });
  }
  ~DroppingServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  DroppingServer(const DroppingServer&) = delete;
  DroppingServer& operator=(const DroppingServer&) = delete;

  [[nodiscard]] std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  [[nodiscard]] int connections() const { return connections_.load(); }

 private:
  void Run() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const int client = ::accept(fd_, nullptr, nullptr);
      if (client < 0) continue;
      ++connections_;
      // Read the request head so the close looks like a server that died mid-request.
      pollfd c{client, POLLIN, 0};
      if (::poll(&c, 1, 1000) > 0) {
        char buffer[4096];
        (void)::recv(client, buffer, sizeof(buffer), 0);
      }
      ::close(client);
    }
  }

  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> connections_{0};
  std::thread thread_;
};

// A loopback URL where nothing listens (the port was bound, then released).
inline std::string RefusedBaseUrl() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  ::close(fd);
  return "http://127.0.0.1:" + std::to_string(port) + "/v1";
}

}  // namespace airhunt::reasoning::testing
