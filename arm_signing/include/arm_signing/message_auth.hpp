#pragma once
// Signed messages ([security] key_file). A signed message ends in auth_t (lcmtypes/auth_t.lcm): a sender id drawn
// at each start, a counter that only grows (the sender's wall clock in us), and a MAC, libsodium's crypto_auth
// (HMAC-SHA-512-256), over the channel name, a zero byte, and the encoding before the MAC. So a MAC made on one
// arm's channel fails on every other channel. A sender's message is taken once: after it, only a newer counter of
// that sender is, and one that has kept up with the time passed since (within the clock window). A sender not seen
// yet must be within the clock window of this host's clock, and newer than this receiver's start.
// Without a key nothing is signed or checked. Once constructed, seal and check make no system call, do not allocate
// and do not throw; a rejection is logged, at most once a second for each reason, through the asynchronous logger.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "arm_config/config.hpp"
#include "arm_lcm/bus_signing.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_loop/logging.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_signing/key_file.hpp"
#include "arm_signing/key_ring.hpp"

namespace arm {

class LcmBus;

inline constexpr size_t kMacBytes = 32;
inline constexpr size_t kAuthBytes = 8 + 8 + kMacBytes;  // auth_t on the wire: sender, counter, MAC

// The channels whose messages can move the arm or steer the controller, and the drives' torque reports that
// identification fits the controller's model to: these are signed.
std::vector<std::string> signedChannels(const Channels& channels);

enum class AuthVerdict : uint8_t { Accepted, Unsigned, BadMac, Replay, OutsideWindow };
const char* authVerdictName(AuthVerdict verdict);

struct AuthCounters {
  int64_t accepted = 0;
  int64_t unsigned_messages = 0;
  int64_t bad_mac = 0;
  int64_t replay = 0;
  int64_t outside_window = 0;
  int64_t key_reloads = 0;
};

class MessageAuth final : public BusSigning {
 public:
  static constexpr int kMaxSenders = 64;  // senders remembered for replays; the oldest is forgotten first
  // A wall clock that moves this much against the monotonic one between two messages was stepped (NTP, date -s).
  static constexpr int64_t kWallStep_us = 1'000'000;

  // Reads the key files (throws ConfigError); with KeyRing::Watch::Thread a thread watches them from then on.
  MessageAuth(const SecurityConfig& config, std::vector<std::string> signed_channels,
              const ClockSource& clock = systemClock(), KeyRing::Watch watch = KeyRing::Watch::Thread);
  ~MessageAuth() override;
  MessageAuth(const MessageAuth&) = delete;
  MessageAuth& operator=(const MessageAuth&) = delete;

  bool covers(std::string_view channel) const override;
  // Writes sender, counter and MAC into the last kAuthBytes of an encoded message. False when it is too short.
  bool seal(std::string_view channel, uint8_t* data, size_t size) noexcept override;
  // Accepted, or why not; counted, and the first of each reason logged (at most once a second each).
  AuthVerdict check(std::string_view channel, const uint8_t* data, size_t size) noexcept;
  bool accepts(std::string_view channel, const uint8_t* data, size_t size) noexcept override {
    return check(channel, data, size) == AuthVerdict::Accepted;
  }

  const AuthCounters& counters() const { return counters_; }
  const std::string& keyId() const { return keys_.key_id; }
  const std::string& acceptKeyId() const { return keys_.accept_id; }
  const std::string& keyError() const { return keys_.error; }  // why changed key files could not be read
  int64_t sender() const { return sender_; }

  // With KeyRing::Watch::ByHand: reads the key files again; the next seal or check takes keys that changed.
  void checkKeyFiles() { ring_.checkFiles(); }

 private:
  struct SenderSeen {
    int64_t sender = 0;
    int64_t counter = 0;
    int64_t seen_ns = 0;  // this host's monotonic time when that counter was taken
  };
  static void computeMac(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size,
                         uint8_t* mac) noexcept;
  static bool macMatches(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size) noexcept;
  void takeNewKeys(int64_t now_ns) noexcept;
  void followWallClock(int64_t wall_utime, int64_t now_ns) noexcept;
  bool anyKeyMatches(std::string_view channel, const uint8_t* data, size_t size, int64_t now_ns) const noexcept;
  AuthVerdict verdictOf(std::string_view channel, const uint8_t* data, size_t size) noexcept;
  AuthVerdict counterVerdict(int64_t sender, int64_t counter, int64_t now_utime, int64_t now_ns) noexcept;
  void count(AuthVerdict verdict, std::string_view channel) noexcept;

  SecurityConfig config_;
  std::vector<std::string> signed_channels_;
  const ClockSource& clock_;
  KeyRing ring_;
  KeySet keys_;
  int64_t window_us_;
  int64_t wall_offset_us_;  // wall clock minus monotonic at the last message: a jump in it is a step
  int64_t sender_ = 0;
  int64_t last_counter_ = 0;
  bool new_sender_due_ = false;  // this host's wall clock stepped: its counters no longer follow it
  std::array<SenderSeen, kMaxSenders> senders_{};
  int senders_seen_ = 0;
  // A sender not in the table must be newer than both: this receiver's start on its own clock (what came before it
  // may be a capture), and the last counter of a sender forgotten while its messages could still come.
  int64_t start_floor_;
  int64_t forgotten_floor_ = 0;
  AuthCounters counters_;
  std::array<RateLimiter, 5> reject_log_{RateLimiter{1'000'000'000}, RateLimiter{1'000'000'000},
                                         RateLimiter{1'000'000'000}, RateLimiter{1'000'000'000},
                                         RateLimiter{1'000'000'000}};
};

// With security.key_file: the bus signs and checks the arm's signed channels (its channel prefix's). Returns what
// to log. Throws ConfigError for a key file that cannot be used.
std::string authenticateBus(LcmBus& bus, const SystemConfig& config, const ClockSource& clock = systemClock());

// The bus's MessageAuth (authenticateBus), or null when it signs nothing.
const MessageAuth* messageAuthOf(const LcmBus& bus);

// The authentication fields that every status carries (plant, controller and bridge statuses name them alike).
template <class Status>
void fillAuthStatus(Status& status, const MessageAuth* auth) {
  if (auth == nullptr) {
    status.auth = "unauthenticated";
    return;
  }
  status.auth = "authenticated";
  status.auth_key_id = auth->keyId();
  status.auth_accept_key_id = auth->acceptKeyId();
  const AuthCounters& c = auth->counters();
  status.auth_rejected_unsigned = c.unsigned_messages;
  status.auth_rejected_bad_mac = c.bad_mac;
  status.auth_rejected_replay = c.replay;
  status.auth_rejected_window = c.outside_window;
  status.auth_key_reloads = c.key_reloads;
  status.auth_key_error = auth->keyError();
}

}  // namespace arm
