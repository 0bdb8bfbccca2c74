#pragma once
// The one poll() loop every node runs: file descriptors and their callbacks, until the stop fd (SIGINT or
// SIGTERM) is readable. Each wake-up reads the node's clock once and hands that time to every callback, so a
// wake-up's steps agree on "now", and a test that calls the same steps with its own clock runs the same code.
#include <poll.h>

#include <array>
#include <cstdint>
#include <functional>

#include "arm_loop/loop_clock.hpp"
#include "arm_loop/periodic_timer.hpp"
#include "arm_loop/polled_source.hpp"

namespace arm {

class EventLoop {
 public:
  using Callback = std::function<void(int64_t now_ns)>;
  // Called before each wait and at each wake-up, before the fds' callbacks. Returns how long the next wait
  // may last at most, in ms, or -1 for no limit.
  using WakeHook = std::function<int(int64_t now_ns)>;
  static constexpr int kMaxWatches = 8;

  explicit EventLoop(const LoopClock& clock) : clock_(clock) {}

  // Callbacks run in the order they were added. Set up before run(); nothing allocates while it runs.
  void watch(int fd, Callback on_ready);
  // A source's fd (the LCM bus's): when poll() saw it readable (POLLIN), the source is told so before on_ready
  // runs, so that it need not poll it again.
  void watch(PolledSource& source, Callback on_ready);
  // A periodic timer: on_tick(expirations, now) when at least one period has passed (more: ticks were missed).
  void every(PeriodicTimer& timer, std::function<void(uint64_t expirations, int64_t now_ns)> on_tick) {
    watch(timer.fd(), [&timer, on_tick = std::move(on_tick)](int64_t now) {
      if (const uint64_t expirations = timer.consumeExpirations(now); expirations > 0) on_tick(expirations, now);
    });
  }
  void onWake(WakeHook hook) { wake_hook_ = std::move(hook); }

  // Returns 0 once stop_fd is readable, 1 when poll() fails.
  int run(int stop_fd);

 private:
  const LoopClock& clock_;
  std::array<pollfd, kMaxWatches + 1> fds_{};
  std::array<Callback, kMaxWatches> callbacks_;
  std::array<PolledSource*, kMaxWatches> sources_{};  // the source behind a watch, or null
  int watches_ = 0;
  WakeHook wake_hook_;
};

}  // namespace arm
