#pragma once
// The HTTP and WebSocket server of arm-view, on one Asio loop that also watches LCM's file descriptor, the stop
// signal and the frame timer: one thread, no locks. Boost.Beast lives in web_server.cpp alone, which compiles
// slowly; this header has none of it.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "asset.hpp"
#include "listen_address.hpp"

namespace arm::view {

struct ServerCounters {
  int64_t http_requests = 0;
  int64_t requests_forbidden = 0;  // a foreign Origin or Host (listen_address.hpp)
  int64_t pages_open = 0;          // WebSockets open now
  int64_t pages_total = 0;
  int64_t pages_refused = 0;       // beyond kMaxPages
  int64_t connections_refused = 0;  // beyond kMaxConnections
  int64_t messages_written = 0;    // frames, greetings and replies
  int64_t frames_dropped = 0;      // replaced by a newer one before a slow page took them
  int64_t replies_dropped = 0;
};

class WebServer {
 public:
  static constexpr int kMaxPages = 32;
  static constexpr int kMaxConnections = 64;  // HTTP connections, pages among them
  static constexpr size_t kQueuePerPage = 8;

  struct Hooks {
    std::function<std::string()> greeting;                                  // a new page's first message
    std::function<std::string(std::string_view, int64_t now_ns)> on_message;  // a page's message -> its reply
    std::function<std::string()> status_json;                               // GET /status.json
  };

  // Binds at once; throws std::runtime_error naming the address when it cannot.
  WebServer(const ListenAddress& listen, const HostPolicy& hosts, std::span<const Asset> assets, Hooks hooks);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  std::string url() const;  // with the port actually bound
  // on_readable runs on the loop each time fd is readable (LCM's).
  void watchReadable(int fd, std::function<void()> on_readable);
  // tick(now_ns) on absolute deadlines, fps times a second (frame_pacer.hpp).
  void every(double fps, std::function<void(int64_t now_ns)> tick);
  // To every open page; a page still writing the previous frame gets this one in its place.
  void broadcast(std::string frame);
  // Runs until stop_fd is readable. Returns 0.
  int run(int stop_fd);
  ServerCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arm::view
