#include "arm_lcm/lcm_bus.hpp"

#include <lcm/lcm.h>
#include <poll.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <set>
#include <utility>

#include "arm_loop/thread_roles.hpp"

namespace arm {

namespace {

// LCM's own queue drops the newest message when it is full, so it is kept deep enough never to fill
// between two handleReady() calls, and the newest is picked here instead.
constexpr int kLcmQueueCapacity = 1024;
constexpr size_t kInitialBufferBytes = 4096;

// LCM takes a subscription's channel as a regular expression, between its own ^ and $: escaped, a prefix such as
// "lab.arm1." matches itself only, not "labXarm1.", so no other arm's message reaches a handler (nor its MAC
// check). The \z keeps "X\n" and "X\r" out as well, which $ alone lets match "X".
std::string exactChannel(const std::string& channel) {
  std::string pattern;
  for (const char c : channel) {
    if (std::strchr(".^$|()[]{}*+?\\", c) != nullptr) pattern += '\\';
    pattern += c;
  }
  return pattern + "\\z";
}

}  // namespace

struct LcmBus::Subscription {
  LcmBus* bus = nullptr;
  std::string channel;
  Handler handler;
  lcm_subscription_t* lcm_subscription = nullptr;
  std::vector<uint8_t> latest;  // grows to the largest message seen, then is reused
  int64_t latest_recv_utime = 0;
  bool pending = false;
  Delivery delivery = Delivery::Newest;
  bool checked = false;  // signed: the bus's signing layer checks each message first

  // LCM's C frames are below: nothing may unwind through them.
  static void onMessage(const lcm_recv_buf_t* rbuf, const char* channel, void* user) noexcept {
    auto* self = static_cast<Subscription*>(user);
    const auto* data = static_cast<const uint8_t*>(rbuf->data);
    self->bus->last_recv_utime_ = rbuf->recv_utime;
    if (self->checked) {
      // LCM hands one message to every subscription of its channel: it is checked once, or its copy to a second
      // subscription would be taken for a replay of the first.
      LcmBus& bus = *self->bus;
      if (bus.checked_data_ != rbuf->data) {
        bus.checked_accepted_ = bus.signing_->accepts(channel, data, rbuf->data_size);
        bus.checked_data_ = rbuf->data;
      }
      if (!bus.checked_accepted_) return;
    }
    self->bus->guarded(self->channel.c_str(), [&] {
      if (self->delivery == Delivery::Each) return self->handler(data, rbuf->data_size, rbuf->recv_utime);
      self->latest.assign(data, data + rbuf->data_size);
      self->latest_recv_utime = rbuf->recv_utime;
      self->pending = true;
    });
  }
};

LcmBus::LcmBus(const std::string& url, const ClockSource& clock)
    : lcm_(lcm_create(url.empty() ? nullptr : url.c_str())), clock_(clock), memq_(url.rfind("memq://", 0) == 0) {
  if (lcm_ == nullptr) {
    throw std::runtime_error("LCM could not start on URL '" + (url.empty() ? std::string("<default>") : url) +
                             "': check the URL, the multicast route (ip route add 224.0.0.0/4 dev lo) "
                             "and that the port is free");
  }
}

LcmBus::~LcmBus() {
  for (auto& subscription : subscriptions_) lcm_unsubscribe(lcm_, subscription->lcm_subscription);
  lcm_destroy(lcm_);
}

void LcmBus::subscribe(const std::string& channel, Handler handler, Delivery delivery) {
  auto subscription = std::make_unique<Subscription>();
  subscription->bus = this;
  subscription->channel = channel;
  subscription->handler = std::move(handler);
  subscription->delivery = delivery;
  subscription->checked = signing_ != nullptr && signing_->covers(channel);
  subscription->latest.reserve(kInitialBufferBytes);
  subscriptions_.reserve(subscriptions_.size() + 1);  // so that nothing throws once LCM holds the pointer
  // udpm starts its receive thread here, with the caller's policy (real time: thread_roles.hpp): name it.
  const std::set<int> threads_before = receive_thread_named_ || memq_ ? std::set<int>{} : threadIds();
  subscription->lcm_subscription =
      lcm_subscribe(lcm_, exactChannel(channel).c_str(), &Subscription::onMessage, subscription.get());
  if (!receive_thread_named_ && !memq_) receive_thread_named_ = nameThreadsStartedSince(threads_before, kLcmThreadName) > 0;
  if (subscription->lcm_subscription == nullptr) {
    throw std::runtime_error("LCM could not subscribe to channel '" + channel + "'");
  }
  lcm_subscription_set_queue_capacity(subscription->lcm_subscription, kLcmQueueCapacity);
  subscriptions_.push_back(std::move(subscription));
}

void LcmBus::setSigning(std::unique_ptr<BusSigning> signing) {
  signing_ = std::move(signing);
  for (auto& subscription : subscriptions_) {
    subscription->checked = signing_ != nullptr && signing_->covers(subscription->channel);
  }
}

bool LcmBus::publish(const std::string& channel, const void* data, size_t size) {
  if (signing_ != nullptr && signing_->covers(channel)) {
    if (size > seal_buffer_.size()) seal_buffer_.resize(size);  // once, at the largest message
    std::memcpy(seal_buffer_.data(), data, size);
    if (!signing_->seal(channel, seal_buffer_.data(), size)) return false;
    return publishToLcm(channel, seal_buffer_.data(), size);
  }
  return publishToLcm(channel, data, size);
}

bool LcmBus::publishInPlace(const std::string& channel, uint8_t* data, size_t size) {
  if (signing_ != nullptr && signing_->covers(channel) && !signing_->seal(channel, data, size)) return false;
  return publishToLcm(channel, data, size);
}

bool LcmBus::publishToLcm(const std::string& channel, const void* data, size_t size) {
  if (lcm_publish(lcm_, channel.c_str(), data, static_cast<unsigned int>(size)) != 0) return false;
  // memq:// queues a message only for a channel with a subscription, and its pipe is readable exactly while its
  // queue is not empty: counting here answers messageWaiting() without a poll().
  if (memq_ && subscribedTo(channel)) ++memq_queued_;
  return true;
}

bool LcmBus::subscribedTo(const std::string& channel) const {
  for (const auto& subscription : subscriptions_) {
    if (subscription->channel == channel) return true;
  }
  return false;
}

void LcmBus::reportFailure(const char* channel, const char* what) noexcept {
  ++handler_failures_;
  int64_t suppressed = 0;
  if (failure_log_.allow(clock_.monotonicNs(), suppressed)) {
    spdlog::error("a handler on {} failed: {}; the message is dropped and the loop goes on ({} more since the last "
                  "report, {} in all)", channel, what, suppressed, handler_failures_);
  }
}

int LcmBus::fileno() const { return lcm_get_fileno(lcm_); }

bool LcmBus::messageWaiting() const {
  if (memq_) return memq_queued_ > 0;
  pollfd ready{lcm_get_fileno(lcm_), POLLIN, 0};
  return ::poll(&ready, 1, 0) > 0 && (ready.revents & POLLIN) != 0;
}

bool LcmBus::lookBehind() const {
  // recv_utime is the kernel's receive stamp on the wall clock, which the system clock reads from the vDSO: no
  // system call. An age below zero is the wall clock stepped back: no telling, so look.
  if (last_recv_utime_ == 0) return true;
  const int64_t age_us = clock_.wallUtime() - last_recv_utime_;
  return age_us < 0 || age_us >= catch_up_age_us_;
}

int LcmBus::handleWithin(int timeout_ms) {
  pollfd ready{lcm_get_fileno(lcm_), POLLIN, 0};
  const int n = ::poll(&ready, 1, timeout_ms);
  if (n < 0) return errno == EINTR ? 0 : -1;
  if (n == 0 || (ready.revents & POLLIN) == 0) return 0;
  markReadable();
  return handleReady();
}

int LcmBus::handleReady(int max_messages) {
  if (max_messages <= 0) return 0;  // a mark stays true: nothing was read
  int handled = 0;
  // lcm_handle() reads LCM's notify pipe and blocks on an empty one, so it runs only on a readable fd. The cap
  // keeps a flood from starving the loop, which polls its other fds before it comes back here.
  // On memq:// the count is exact, and a stale mark (a loop watching one bus twice) would block lcm_handle().
  const bool marked = std::exchange(readable_, false);
  bool waiting = memq_ ? messageWaiting() : marked || messageWaiting();
  while (waiting && handled < max_messages) {
    last_recv_utime_ = 0;
    checked_data_ = nullptr;  // lcm_handle() dispatches one message: a new one
    // memq takes the message off its queue before it dispatches it: a handler sees the count without it.
    if (memq_) --memq_queued_;
    if (lcm_handle(lcm_) != 0) {
      if (memq_) ++memq_queued_;  // memq fails only when its pipe read nothing: nothing was taken
      break;
    }
    ++handled;
    waiting = handled < max_messages && lookBehind() && messageWaiting();
  }
  for (size_t i = 0; i < subscriptions_.size(); ++i) {  // by index: a handler may subscribe
    Subscription* subscription = subscriptions_[i].get();
    if (!subscription->pending) continue;
    subscription->pending = false;
    guarded(subscription->channel.c_str(), [&] {
      subscription->handler(subscription->latest.data(), subscription->latest.size(), subscription->latest_recv_utime);
    });
  }
  return handled;
}

}  // namespace arm
