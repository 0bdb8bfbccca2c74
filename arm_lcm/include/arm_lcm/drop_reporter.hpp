#pragma once
// Bad messages are dropped and counted by reason. The first of each reason is logged at once, later ones
// at most once a second per reason, with how many were held back.
#include <spdlog/spdlog.h>

#include <array>
#include <string>

#include "arm_lcm/message_checks.hpp"
#include "arm_loop/logging.hpp"

namespace arm {

class DropReporter {
 public:
  DropReporter() : limiters_{RateLimiter(kLogInterval_ns), RateLimiter(kLogInterval_ns), RateLimiter(kLogInterval_ns),
                              RateLimiter(kLogInterval_ns), RateLimiter(kLogInterval_ns)} {}

  void drop(const std::string& channel, DropReason reason, int64_t now_ns) {
    counters_.count(reason);
    int64_t suppressed = 0;
    if (limiters_[static_cast<size_t>(reason)].allow(now_ns, suppressed)) {
      spdlog::warn("dropped a message on {}: {} ({} more dropped since the last report)", channel, toString(reason),
                   suppressed);
    }
  }
  void count(DropReason reason) { counters_.count(reason); }  // for a caller that reports it itself
  const DropCounters& counters() const { return counters_; }

  // Fills a status message's dropped_* fields.
  template <class Status>
  void report(Status& status) const {
    status.dropped_undecodable = counters_.undecodable;
    status.dropped_wrong_size = counters_.wrong_size;
    status.dropped_non_finite = counters_.non_finite;
    status.dropped_out_of_range = counters_.out_of_range;
    status.dropped_not_increasing = counters_.not_increasing;
  }

 private:
  static constexpr int64_t kLogInterval_ns = 1'000'000'000;
  DropCounters counters_;
  std::array<RateLimiter, 5> limiters_;  // one per DropReason
};

}  // namespace arm
