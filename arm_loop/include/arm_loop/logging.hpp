#pragma once
// spdlog set up once per process: an asynchronous logger that drops the oldest message rather than
// block the control loop, and a rate limiter for messages raised from inside the loop.
#include <cstdint>
#include <string>

namespace arm {

// level: trace, debug, info, warn, error, critical or off. Throws std::invalid_argument otherwise.
void setupLogging(const std::string& process_name, const std::string& level);
void flushLogging();
// Until setupLogging: a synchronous logger to stderr, for what is logged while the config is read (a deprecated
// key's warning), so that it never lands on a tool's stdout. runProcess sets it up.
void setupStartupLogging(const std::string& process_name);  // at exit: drains the queue and stops the logging thread

// Lets one message through per interval and counts the ones it held back.
class RateLimiter {
 public:
  explicit RateLimiter(int64_t interval_ns) : interval_ns_(interval_ns) {}
  // True when a message may be logged now; `suppressed` then holds how many were held back since.
  bool allow(int64_t now_ns, int64_t& suppressed) {
    if (last_ns_ != kNever && now_ns - last_ns_ < interval_ns_) {
      ++held_back_;
      return false;
    }
    last_ns_ = now_ns;
    suppressed = held_back_;
    held_back_ = 0;
    return true;
  }

 private:
  static constexpr int64_t kNever = INT64_MIN;
  int64_t interval_ns_;
  int64_t last_ns_ = kNever;
  int64_t held_back_ = 0;
};

}  // namespace arm
