// Debian 12's Boost 1.74 under C++20 needs <utility> before any Boost header (asio issue 944).
#include <utility>

#include "websocket_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <stdexcept>

namespace arm::test {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

std::string hostHeader(uint16_t port) { return "127.0.0.1:" + std::to_string(port); }

}  // namespace

HttpReply httpGet(uint16_t port, const std::string& target, const std::string& origin, const std::string& host) {
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> request(http::verb::get, target, 11);
  request.set(http::field::host, host.empty() ? hostHeader(port) : host);
  if (!origin.empty()) request.set(http::field::origin, origin);
  http::write(socket, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(socket, buffer, response);
  return {static_cast<int>(response.result_int()), response.body(),
          std::string(response[http::field::content_type])};
}

struct WebSocketClient::Impl {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  beast::flat_buffer buffer;
};

WebSocketClient::WebSocketClient(uint16_t port, const std::string& origin, int receive_buffer_bytes)
    : impl_(std::make_unique<Impl>()) {
  tcp::socket& socket = impl_->ws.next_layer();
  socket.open(tcp::v4());
  if (receive_buffer_bytes > 0) socket.set_option(asio::socket_base::receive_buffer_size(receive_buffer_bytes));
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  impl_->ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& request) {
    if (!origin.empty()) request.set(http::field::origin, origin);
  }));
  websocket::response_type response;
  beast::error_code ec;
  impl_->ws.handshake(response, hostHeader(port), "/ws", ec);
  if (ec) {
    throw std::runtime_error("the view refused the WebSocket: " + ec.message());
  }
}

WebSocketClient::~WebSocketClient() = default;

bool WebSocketClient::send(const std::string& text) {
  beast::error_code ec;
  impl_->ws.text(true);
  impl_->ws.write(asio::buffer(text), ec);
  if (ec) closed_ = true;
  return !ec;
}

std::optional<std::string> WebSocketClient::receive(std::chrono::milliseconds timeout) {
  if (closed_) return std::nullopt;
  std::optional<beast::error_code> result;
  impl_->ws.async_read(impl_->buffer, [&result](beast::error_code ec, size_t) { result = ec; });
  impl_->io.restart();
  impl_->io.run_for(timeout);
  if (!result) {  // timed out: a read left pending cannot be resumed, so the connection is done with
    beast::error_code ignored;
    impl_->ws.next_layer().cancel(ignored);
    impl_->io.restart();
    impl_->io.run();
    closed_ = true;
    return std::nullopt;
  }
  if (*result) {
    closed_ = true;
    closed_by_server_ = true;
    if (*result == websocket::error::closed) close_code_ = static_cast<int>(impl_->ws.reason().code);
    return std::nullopt;
  }
  std::string text = beast::buffers_to_string(impl_->buffer.data());
  impl_->buffer.consume(impl_->buffer.size());
  return text;
}

}  // namespace arm::test
