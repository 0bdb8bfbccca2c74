#pragma once
// A test's side of arm-view: a blocking WebSocket client and an HTTP GET, with timeouts, as a browser would talk
// to the view. Boost.Beast lives in websocket_client.cpp alone.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace arm::test {

struct HttpReply {
  int status = 0;
  std::string body;
  std::string content_type;
};
// GET target from 127.0.0.1:port, with an Origin header when origin is not empty.
HttpReply httpGet(uint16_t port, const std::string& target, const std::string& origin = "",
                  const std::string& host = "");

class WebSocketClient {
 public:
  // Connects to ws://127.0.0.1:port/ws. Throws std::runtime_error with the server's answer when it refuses.
  // receive_buffer_bytes > 0 shrinks the socket's receive buffer: a slow browser's, filled in a moment.
  explicit WebSocketClient(uint16_t port, const std::string& origin = "", int receive_buffer_bytes = 0);
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // False when the connection is gone.
  bool send(const std::string& text);
  // The next message; nothing on timeout or when the server closed the connection.
  std::optional<std::string> receive(std::chrono::milliseconds timeout);
  bool closed() const { return closed_; }
  // The server ended the connection (not a timeout here): with a close frame, or by closing the socket.
  bool closedByServer() const { return closed_by_server_; }
  // The close code the server sent (1009: message too big), or 0 without a close frame. A server that closes
  // while the client's message is still arriving makes the kernel reset the connection, and the frame is lost.
  int closeCode() const { return close_code_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool closed_ = false;
  bool closed_by_server_ = false;
  int close_code_ = 0;
};

}  // namespace arm::test
