#pragma once
// One kind of warning, logged at most once a second, with how many were held back since the last one logged
// (as DropReporter does per reason). Each kind has its own, so that a flood of one does not hide the others.
#include <cstdint>

#include "arm_loop/logging.hpp"

namespace arm {

class WarningLimiter {
 public:
  static constexpr int64_t kInterval_ns = 1'000'000'000;
  WarningLimiter() : limiter_(kInterval_ns) {}
  // True when this one may be logged now; `suppressed` then holds how many were held back since the last.
  bool allow(int64_t now_ns, int64_t& suppressed) { return limiter_.allow(now_ns, suppressed); }

 private:
  RateLimiter limiter_;
};

}  // namespace arm
