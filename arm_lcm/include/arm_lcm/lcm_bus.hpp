#pragma once
// LCM behind a small interface: raw byte subscriptions and publications, handled from the caller's
// own poll() loop. Raw bytes let every process decode and check messages itself (no throwing, no
// hidden allocation in LCM's typed handlers).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_lcm/bus_signing.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_loop/polled_source.hpp"

typedef struct _lcm_t lcm_t;

namespace arm {

class LcmBus final : public PolledSource {
 public:
  using Handler = std::function<void(const uint8_t* data, size_t size, int64_t recv_utime)>;

  // url "" selects LCM's default. `clock` tells a message's age (setCatchUpAge) and paces the failure log; a test
  // passes a ManualClock. Throws std::runtime_error when LCM cannot start on that URL.
  explicit LcmBus(const std::string& url, const ClockSource& clock = systemClock());
  ~LcmBus();
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

  // Newest: the handler sees only the newest message of its channel among those one handleReady() takes in,
  // so a loop that fell behind acts on the latest. Each: the handler sees every message in order, so that a
  // flood of bad ones cannot hide a good one; a node that acts once per wake-up on the newest good one does
  // so once handleReady() has returned.
  enum class Delivery { Newest, Each };
  // `channel` is a name, matched exactly (not LCM's regular expression).
  void subscribe(const std::string& channel, Handler handler, Delivery delivery = Delivery::Newest);
  // Returns false when LCM refused the message (the caller counts it). On a signed channel the bytes are copied
  // and signed first.
  bool publish(const std::string& channel, const void* data, size_t size);
  // The same, signing the caller's own buffer in place.
  bool publishInPlace(const std::string& channel, uint8_t* data, size_t size);

  // With a signing layer: every message published on one of its channels is signed, and every message taken in on
  // one is checked before its handler or the Newest selection sees it; a rejected one is dropped. Null: none.
  void setSigning(std::unique_ptr<BusSigning> signing);
  const BusSigning* signing() const { return signing_.get(); }

  int fileno() const override;
  // The caller's own poll() has just seen fileno() readable, so the next handleReady() need not ask again.
  void markReadable() override { readable_ = true; }
  // A message received less than this long ago is the newest its sender has sent, so handleReady() delivers it
  // without a system call to look for more behind it. An older one means this loop fell behind: what waits
  // behind it is taken in first, so that the newest is acted on. 0, the default, always looks.
  void setCatchUpAge(int64_t age_us) { catch_up_age_us_ = age_us; }
  // Takes in waiting messages (at most max_messages; never blocks), then calls each Newest handler once with its
  // channel's newest. Returns how many messages were taken in; with max_messages 0, none (no system call).
  int handleReady(int max_messages = 256);
  // For a tool's own loop: waits up to timeout_ms for a message, then takes in what waits. Returns how many it
  // took in, or -1 when poll() failed.
  int handleWithin(int timeout_ms);

  // Handlers that threw: each is caught at the bus (nothing unwinds through LCM's C frames), counted and
  // logged at most once a second, and its message dropped.
  int64_t handlerFailures() const { return handler_failures_; }
  // memq://: the messages queued and not yet taken in, counted as they are published (0 on other URLs). It
  // stands in for a poll() of memq's pipe, so the bus is published on and handled from one thread.
  int64_t memqQueued() const { return memq_queued_; }

  // Runs `call` as a handler of `channel` runs: what it throws is caught, counted in handlerFailures() and logged.
  // For what a node does after handleReady() with the messages its handlers took in (the controller's answer).
  template <class Call>
  void guarded(const char* channel, Call&& call) noexcept {
    try {
      call();
    } catch (const std::exception& e) {
      reportFailure(channel, e.what());
    } catch (...) {
      reportFailure(channel, "an exception that is not a std::exception");
    }
  }

 private:
  struct Subscription;
  void reportFailure(const char* channel, const char* what) noexcept;
  bool publishToLcm(const std::string& channel, const void* data, size_t size);
  bool subscribedTo(const std::string& channel) const;
  bool messageWaiting() const;  // one poll() with no timeout; on memq:// none, from the count of queued messages
  bool lookBehind() const;      // whether the message just taken in may have newer ones behind it

  lcm_t* lcm_;
  const ClockSource& clock_;
  bool memq_;                 // LCM's in-process provider: every message goes through this bus
  bool receive_thread_named_ = false;  // udpm's receive thread, started by the first subscription, is "lcm-recv"
  int64_t memq_queued_ = 0;  // memq://: messages queued and not yet handled
  bool readable_ = false;
  int64_t catch_up_age_us_ = 0;
  int64_t last_recv_utime_ = 0;  // of the message lcm_handle() dispatched last; 0 when none of ours
  int64_t handler_failures_ = 0;
  RateLimiter failure_log_{1'000'000'000};
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::unique_ptr<BusSigning> signing_;
  std::vector<uint8_t> seal_buffer_;
  const void* checked_data_ = nullptr;  // the message this lcm_handle() dispatches, once checked
  bool checked_accepted_ = false;
};

// Encodes into a buffer kept from call to call, so publishing does not allocate once warm.
template <class Message>
class Publisher {
 public:
  // `capacity`: the encoding buffer's size from the start. A message that grows (a status whose text gets longer, as
  // when a reflex trips) then encodes without allocating, up to it.
  Publisher(LcmBus& bus, std::string channel, size_t capacity = 0)
      : bus_(bus), channel_(std::move(channel)), buffer_(capacity) {}

  bool publish(const Message& message) {
    const int size = message.getEncodedSize();
    if (static_cast<size_t>(size) > buffer_.size()) buffer_.resize(static_cast<size_t>(size));
    if (message.encode(buffer_.data(), 0, size) != size) return false;
    // A type that can be signed ends in auth_t: all zero unless the bus signs it, whatever the caller left there
    // (lcm-gen's types do not initialise their fields).
    if constexpr (requires { message.auth.mac; }) {
      constexpr size_t kAuthTail = sizeof(message.auth.sender) + sizeof(message.auth.counter) + sizeof(message.auth.mac);
      std::memset(buffer_.data() + size - kAuthTail, 0, kAuthTail);
    }
    return bus_.publishInPlace(channel_, buffer_.data(), static_cast<size_t>(size));
  }

  const std::string& channel() const { return channel_; }

 private:
  LcmBus& bus_;
  std::string channel_;
  std::vector<uint8_t> buffer_;
};

}  // namespace arm
