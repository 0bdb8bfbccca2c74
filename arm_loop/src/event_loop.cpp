#include "arm_loop/event_loop.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace arm {

void EventLoop::watch(int fd, Callback on_ready) {
  if (watches_ == kMaxWatches) throw std::logic_error("EventLoop: more than kMaxWatches file descriptors");
  fds_[static_cast<size_t>(watches_) + 1] = {fd, POLLIN, 0};
  callbacks_[static_cast<size_t>(watches_)] = std::move(on_ready);
  ++watches_;
}

void EventLoop::watch(PolledSource& source, Callback on_ready) {
  watch(source.fileno(), std::move(on_ready));
  sources_[static_cast<size_t>(watches_) - 1] = &source;
}

int EventLoop::run(int stop_fd) {
  fds_[0] = {stop_fd, POLLIN, 0};
  const auto count = static_cast<nfds_t>(watches_ + 1);
  while (true) {
    const int timeout_ms = wake_hook_ ? wake_hook_(clock_.nowNs()) : -1;
    if (poll(fds_.data(), count, timeout_ms) < 0) {
      if (errno == EINTR) continue;
      spdlog::error("poll failed: {}", std::strerror(errno));
      return 1;
    }
    if (fds_[0].revents != 0) return 0;
    const int64_t now = clock_.nowNs();
    if (wake_hook_) wake_hook_(now);
    for (int i = 0; i < watches_; ++i) {
      const auto w = static_cast<size_t>(i);
      const short revents = fds_[w + 1].revents;
      if (revents == 0) continue;
      if (sources_[w] != nullptr && (revents & POLLIN) != 0) sources_[w]->markReadable();
      callbacks_[w](now);
    }
  }
}

}  // namespace arm
