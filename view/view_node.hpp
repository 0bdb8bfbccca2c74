#pragma once
// arm-view's LCM side: it reads the arm's channels into a snapshot, makes the frames the pages are sent, and
// turns a page's request into a target on LCM. A target is repeated until the controller's status names it (as
// active or as rejected), as armctl move does, because the first copy may come before the controller listens.
// Without --control, every request is refused and nothing is published. No Boost here: the server calls in.
#include <cstdint>
#include <string>
#include <string_view>

#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_snapshot.hpp"
#include "frame_json.hpp"
#include "page_requests.hpp"

namespace arm::view {

struct ViewCounters {
  int64_t frames_made = 0;
  int64_t requests = 0;
  int64_t requests_refused = 0;  // sending is off (no --control)
  int64_t requests_invalid = 0;  // did not parse, or out of range
  int64_t requests_throttled = 0;  // beyond kMaxTargetsPerSecond
  int64_t targets_sent = 0;      // distinct targets, not their repeats
  int64_t targets_unanswered = 0;  // the controller never named them
  int64_t publish_failures = 0;
};

class ViewNode {
 public:
  static constexpr int64_t kResendInterval_ns = 250'000'000;
  static constexpr int64_t kPatience_ns = 5'000'000'000;
  static constexpr int kMaxTargetsPerSecond = 20;  // far more than a hand clicks; a runaway page is held back

  // `clock` stamps when each message came and makes target ids (its wall time).
  ViewNode(const ViewSettings& settings, LcmBus& bus, const ClockSource& clock);

  const std::string& greeting() const { return greeting_; }
  // A page's message; returns the reply for that page.
  std::string onPageMessage(std::string_view text, int64_t now_ns);
  // Repeats the target in flight, if it is due.
  void tick(int64_t now_ns);
  std::string frame(int64_t now_ns);

  const ArmSnapshot& snapshot() const { return snapshot_; }
  const ViewCounters& counters() const { return counters_; }
  const SentTarget& sentTarget() const { return sent_; }

 private:
  int64_t nextTargetId();
  bool publishPending();
  void followAnswer();

  bool throttled(int64_t now_ns);

  ViewSettings settings_;
  LcmBus& bus_;
  const ClockSource& clock_;
  Channels channels_;
  std::string greeting_;
  ArmSnapshot snapshot_;
  ViewCounters counters_;
  SentTarget sent_;
  // The target in flight, as encoded: repeats send the same bytes, so the controller takes them as one target.
  std::string pending_channel_;
  std::vector<uint8_t> pending_bytes_;
  int64_t pending_since_ns_ = 0;
  int64_t last_send_ns_ = 0;
  int64_t last_id_ = 0;
  int64_t budget_window_ns_ = 0;  // the start of the second the request budget counts in
  int budget_used_ = 0;
  RateLimiter invalid_log_{1'000'000'000};
};

}  // namespace arm::view
