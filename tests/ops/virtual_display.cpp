#include "virtual_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <system_error>

namespace arm::test {
namespace {

struct Pipe {
  int read_end = -1;
  int write_end = -1;
  ~Pipe() {
    if (read_end >= 0) ::close(read_end);
    if (write_end >= 0) ::close(write_end);
  }
};

}  // namespace

VirtualDisplay::VirtualDisplay(const std::string& dir) {
  // -displayfd FD: Xvfb writes the display number it chose, then a newline, to FD once it accepts clients.
  // The pipe's write end is the only fd Xvfb inherits besides its log; ours is closed at once, so the pipe
  // reads end-of-file if Xvfb exits without writing.
  Pipe ready;
  std::array<int, 2> fds{};
  if (::pipe(fds.data()) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  ready.read_end = fds[0];
  ready.write_end = fds[1];
  ::fcntl(ready.read_end, F_SETFD, FD_CLOEXEC);
  server_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{"/usr/bin/env", "Xvfb", "-displayfd", std::to_string(ready.write_end), "-nolisten",
                               "tcp", "-screen", "0", "1280x1024x24"},
      dir + "/xvfb.log");
  ::close(ready.write_end);
  ready.write_end = -1;

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string number;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{ready.read_end, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count()) + 1) <= 0) continue;  // EINTR, or the deadline
    char c = 0;
    const ssize_t n = ::read(ready.read_end, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // Xvfb exited
    if (c == '\n') {
      if (number.empty()) break;
      display_ = ":" + number;
      return;
    }
    number += c;
  }
  throw std::runtime_error("Xvfb did not start (Debian package xvfb): " + server_->log());
}

}  // namespace arm::test
