// Boost.Beast's one translation unit. Debian 12's Boost 1.74 under C++20 needs <utility> before any Boost
// header (asio issue 944).
#include <utility>

#include "web_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <vector>

#include "arm_loop/clock.hpp"
#include "arm_loop/logging.hpp"
#include "frame_pacer.hpp"
#include "outbound_queue.hpp"
#include "page_requests.hpp"

namespace arm::view {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;

constexpr auto kRequestTimeout = std::chrono::seconds(30);
constexpr unsigned kMaxHeaderBytes = 8192;
constexpr int kPageSendBufferBytes = 32 * 1024;  // the kernel doubles it: about 25 frames of 2.5 kB

// Boost 1.74's string_view is not std::string_view.
std::string_view std_view(beast::string_view s) { return {s.data(), s.size()}; }
beast::string_view beast_view(std::string_view s) { return {s.data(), s.size()}; }

}  // namespace

struct WebServer::Impl {
  class PageSession;
  class HttpSession;

  Impl(const ListenAddress& listen_address, const HostPolicy& host_policy, std::span<const Asset> served,
       Hooks server_hooks);
  void accept();
  void serveNext();
  void dropClosed();

  // A descriptor the loop waits on (LCM's), not owned: released before it is destroyed.
  struct Watch {
    Watch(asio::io_context& io, int fd, std::function<void()> handler) : descriptor(io, fd), on_readable(std::move(handler)) {}
    ~Watch() { descriptor.release(); }
    void arm() {
      descriptor.async_wait(asio::posix::stream_descriptor::wait_read, [this](error_code ec) {
        if (ec) return;
        on_readable();
        arm();
      });
    }
    asio::posix::stream_descriptor descriptor;
    std::function<void()> on_readable;
  };

  ListenAddress listen;
  HostPolicy hosts;
  std::span<const Asset> assets;
  Hooks hooks;
  ServerCounters counters;
  std::vector<std::weak_ptr<PageSession>> pages;  // handshaking or open
  int http_sessions = 0;
  RateLimiter forbidden_log{1'000'000'000};
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer frame_timer{io};
  asio::steady_timer accept_retry{io};
  RateLimiter accept_failure_log{1'000'000'000};
  std::optional<FramePacer> pacer;
  std::function<void(int64_t)> frame_tick;
  std::vector<std::unique_ptr<Watch>> watched;
};

// One page's WebSocket: its requests in, the frames and its replies out through a bounded queue.
class WebServer::Impl::PageSession : public std::enable_shared_from_this<PageSession> {
 public:
  PageSession(tcp::socket&& socket, Impl& server) : ws_(std::move(socket)), server_(server), queue_(kQueuePerPage) {}

  void start(http::request<http::string_body> request) {
    // A page that only watches sends nothing: pings (at half the idle time) keep it open while the browser
    // answers them, and a browser gone silent is dropped after the idle time.
    auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.read_message_max(kMaxRequestBytes);
    // The kernel's buffer would hold megabytes, a minute of frames, for a browser that reads slowly: it would
    // show an old arm as live. A small one holds about a second; past that, the queue drops frames instead.
    error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(asio::socket_base::send_buffer_size(kPageSendBufferBytes), ignored);
    ws_.text(true);
    ws_.async_accept(request, [self = shared_from_this()](error_code ec) { self->onAccept(ec); });
  }

  void sendFrame(const OutboundMessage& frame) {
    if (state_ != State::Open) return;
    counted([&] { queue_.pushFrame(frame); });
    writeNext();
  }

  bool closed() const { return state_ == State::Closed; }

 private:
  enum class State { Handshaking, Open, Closed };

  // What a push dropped, counted by kind: a frame or a reply may make room by dropping either.
  template <class Push>
  void counted(Push&& push) {
    const int64_t frames = queue_.framesDropped();
    const int64_t replies = queue_.repliesDropped();
    push();
    server_.counters.frames_dropped += queue_.framesDropped() - frames;
    server_.counters.replies_dropped += queue_.repliesDropped() - replies;
  }

  void onAccept(error_code ec) {
    if (ec) {
      state_ = State::Closed;
      return;
    }
    state_ = State::Open;
    ++server_.counters.pages_open;
    ++server_.counters.pages_total;
    sendReply(server_.hooks.greeting());
    read();
  }

  void sendReply(std::string text) {
    counted([&] { queue_.pushReply(std::make_shared<const std::string>(std::move(text))); });
    writeNext();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](error_code ec, size_t) { self->onRead(ec); });
  }

  void onRead(error_code ec) {
    if (ec) {
      if (ec != websocket::error::closed) spdlog::info("arm-view: a page left: {}", ec.message());
      close();
      return;
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    sendReply(server_.hooks.on_message(text, monotonicNs()));
    read();
  }

  void writeNext() {
    if (state_ != State::Open || writing_) return;
    writing_ = queue_.pop();
    if (!writing_) return;
    ws_.async_write(asio::buffer(*writing_), [self = shared_from_this()](error_code ec, size_t) {
      self->writing_.reset();
      if (ec) {
        self->close();
        return;
      }
      ++self->server_.counters.messages_written;
      self->writeNext();
    });
  }

  void close() {
    if (state_ != State::Open) return;
    state_ = State::Closed;
    --server_.counters.pages_open;
  }

  websocket::stream<beast::tcp_stream> ws_;
  Impl& server_;
  OutboundQueue queue_;
  beast::flat_buffer buffer_;
  OutboundMessage writing_;
  State state_ = State::Handshaking;
};

// One HTTP connection: the page's files, /status.json, and the upgrade to a PageSession at /ws.
class WebServer::Impl::HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Impl& server) : stream_(std::move(socket)), server_(server) { ++server_.http_sessions; }
  ~HttpSession() { --server_.http_sessions; }
  HttpSession(const HttpSession&) = delete;
  HttpSession& operator=(const HttpSession&) = delete;

  void read() {
    parser_.emplace();
    parser_->header_limit(kMaxHeaderBytes);
    parser_->body_limit(kMaxRequestBytes);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](error_code ec, size_t) { self->onRead(ec); });
  }

 private:
  using Response = http::response<http::string_body>;

  void onRead(error_code ec) {
    if (ec) {
      error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    ++server_.counters.http_requests;
    http::request<http::string_body> request = parser_->release();
    const std::string host(std_view(request[http::field::host]));
    const std::string origin(std_view(request[http::field::origin]));
    if (const auto reason = refuseRequest(host, origin, server_.hosts)) {
      ++server_.counters.requests_forbidden;
      int64_t suppressed = 0;
      if (server_.forbidden_log.allow(monotonicNs(), suppressed)) {
        spdlog::warn("arm-view: refused a request for {}: {} ({} refused in all)", std_view(request.target()), *reason,
                     server_.counters.requests_forbidden);
      }
      respond(request, http::status::forbidden, "text/plain; charset=utf-8", *reason + "\n");
      return;
    }
    const std::string_view target = std_view(request.target());
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(request)) {
      upgrade(std::move(request), path);
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      respond(request, http::status::method_not_allowed, "text/plain; charset=utf-8", "only GET and HEAD\n");
      return;
    }
    if (path == "/status.json") {
      respond(request, http::status::ok, "application/json", server_.hooks.status_json());
      return;
    }
    if (const Asset* asset = findAsset(server_.assets, path)) {
      respond(request, http::status::ok, asset->content_type, std::string(asset->body));
      return;
    }
    respond(request, http::status::not_found, "text/plain; charset=utf-8", "no such page: " + std::string(path) + "\n");
  }

  void upgrade(http::request<http::string_body> request, std::string_view path) {
    if (path != "/ws") {
      respond(request, http::status::not_found, "text/plain; charset=utf-8", "the WebSocket is at /ws\n");
      return;
    }
    server_.dropClosed();
    if (server_.pages.size() >= static_cast<size_t>(kMaxPages)) {
      ++server_.counters.pages_refused;
      respond(request, http::status::service_unavailable, "text/plain; charset=utf-8",
              "this view already serves " + std::to_string(kMaxPages) + " pages\n");
      return;
    }
    stream_.expires_never();  // the WebSocket has its own timeouts
    auto page = std::make_shared<PageSession>(stream_.release_socket(), server_);
    server_.pages.push_back(page);
    page->start(std::move(request));
  }

  void respond(const http::request<http::string_body>& request, http::status status, std::string_view type,
               std::string body) {
    auto response = std::make_shared<Response>(status, request.version());
    response->set(http::field::server, "arm-view");
    response->set(http::field::content_type, beast_view(type));
    response->set(http::field::cache_control, "no-store");
    response->set("X-Content-Type-Options", "nosniff");
    response->set("Content-Security-Policy", "default-src 'self'; connect-src 'self'; img-src 'self' data:");
    response->keep_alive(request.keep_alive());
    if (request.method() == http::verb::head) {
      response->content_length(body.size());
    } else {
      response->body() = std::move(body);
      response->prepare_payload();
    }
    http::async_write(stream_, *response, [self = shared_from_this(), response](error_code ec, size_t) {
      if (ec) return;
      if (response->keep_alive()) {
        self->read();
      } else {
        error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      }
    });
  }

  beast::tcp_stream stream_;
  Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

WebServer::Impl::Impl(const ListenAddress& listen_address, const HostPolicy& host_policy,
                      std::span<const Asset> served, Hooks server_hooks)
    : listen(listen_address), hosts(host_policy), assets(served), hooks(std::move(server_hooks)) {
  const std::string where = listen.host + ":" + std::to_string(listen.port);
  try {
    const tcp::endpoint endpoint(asio::ip::make_address(listen.host), listen.port);
    acceptor.open(endpoint.protocol());
    acceptor.set_option(asio::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("arm-view: cannot listen on " + where + ": " + e.code().message());
  }
}

void WebServer::Impl::accept() {
  acceptor.async_accept([this](error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) {
      if (http_sessions >= kMaxConnections) {
        ++counters.connections_refused;  // closed at once: the socket goes out of scope
      } else {
        std::make_shared<HttpSession>(std::move(socket), *this)->read();
      }
      accept();
      return;
    }
    // Out of descriptors, say: not the end of the server, but not a busy loop either.
    int64_t suppressed = 0;
    if (accept_failure_log.allow(monotonicNs(), suppressed)) {
      spdlog::warn("arm-view: accepting a connection failed: {} (retrying in 100 ms)", ec.message());
    }
    accept_retry.expires_after(std::chrono::milliseconds(100));
    accept_retry.async_wait([this](error_code wait_ec) {
      if (!wait_ec) accept();
    });
  });
}

void WebServer::Impl::dropClosed() {
  std::erase_if(pages, [](const std::weak_ptr<PageSession>& page) {
    const auto alive = page.lock();
    return !alive || alive->closed();
  });
}

void WebServer::Impl::serveNext() {
  frame_timer.expires_after(std::chrono::nanoseconds(pacer->untilNext(monotonicNs())));
  frame_timer.async_wait([this](error_code ec) {
    if (ec) return;
    const int64_t at = monotonicNs();
    if (pacer->due(at)) frame_tick(at);
    serveNext();
  });
}

WebServer::WebServer(const ListenAddress& listen, const HostPolicy& hosts, std::span<const Asset> assets, Hooks hooks)
    : impl_(std::make_unique<Impl>(listen, hosts, assets, std::move(hooks))) {}

WebServer::~WebServer() = default;

std::string WebServer::url() const { return impl_->listen.url(impl_->acceptor.local_endpoint().port()); }

void WebServer::watchReadable(int fd, std::function<void()> on_readable) {
  impl_->watched.push_back(std::make_unique<Impl::Watch>(impl_->io, fd, std::move(on_readable)));
  impl_->watched.back()->arm();
}

void WebServer::every(double fps, std::function<void(int64_t now_ns)> tick) {
  impl_->pacer.emplace(fps);
  impl_->frame_tick = std::move(tick);
  impl_->serveNext();
}

void WebServer::broadcast(std::string frame) {
  const auto shared = std::make_shared<const std::string>(std::move(frame));
  impl_->dropClosed();
  for (const auto& weak : impl_->pages) {
    if (const auto page = weak.lock()) page->sendFrame(shared);
  }
}

int WebServer::run(int stop_fd) {
  asio::posix::stream_descriptor stop(impl_->io, stop_fd);
  stop.async_wait(asio::posix::stream_descriptor::wait_read, [this](error_code ec) {
    if (!ec) impl_->io.stop();
  });
  impl_->accept();
  impl_->io.run();
  stop.release();
  return 0;
}

ServerCounters WebServer::counters() const { return impl_->counters; }

}  // namespace arm::view
