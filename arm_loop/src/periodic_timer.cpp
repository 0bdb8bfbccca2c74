#include "arm_loop/periodic_timer.hpp"

#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "arm_loop/clock.hpp"

namespace arm {
namespace {

timespec toTimespec(int64_t ns) { return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)}; }

}  // namespace

PeriodicTimer::PeriodicTimer(int64_t period_ns, LatencyHistogram* wakeup_latency)
    : period_ns_(period_ns), wakeup_latency_(wakeup_latency) {
  if (period_ns <= 0) throw std::runtime_error("timer period must be positive, got " + std::to_string(period_ns) + " ns");
  fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(std::string("timerfd_create failed: ") + std::strerror(errno));
  itimerspec spec{};
  first_deadline_ns_ = monotonicNs() + period_ns;
  spec.it_value = toTimespec(first_deadline_ns_);
  spec.it_interval = toTimespec(period_ns);
  if (timerfd_settime(fd_, TFD_TIMER_ABSTIME, &spec, nullptr) != 0) {
    const std::string reason = std::strerror(errno);
    close(fd_);
    throw std::runtime_error("timerfd_settime failed: " + reason);
  }
}

PeriodicTimer::~PeriodicTimer() {
  if (fd_ >= 0) close(fd_);
}

uint64_t PeriodicTimer::consumeExpirations() { return consumeExpirations(monotonicNs()); }

uint64_t PeriodicTimer::consumeExpirations(int64_t now_ns) {
  uint64_t expirations = 0;
  if (read(fd_, &expirations, sizeof expirations) != static_cast<ssize_t>(sizeof expirations)) return 0;
  if (expirations > 1) overruns_ += static_cast<int64_t>(expirations - 1);
  expirations_ += expirations;
  if (wakeup_latency_ != nullptr && expirations > 0) {
    // The latest deadline that has passed; the kernel keeps them at first + k * period.
    const int64_t deadline = first_deadline_ns_ + static_cast<int64_t>(expirations_ - 1) * period_ns_;
    wakeup_latency_->record(now_ns - deadline);
  }
  return expirations;
}

}  // namespace arm
