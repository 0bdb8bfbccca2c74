#pragma once
// Signed messages ([security] key_file). A signed message ends in auth_t (lcmtypes/auth_t.lcm): a sender id drawn
// at each start, a counter that only grows (the sender's wall clock in us), and a MAC, libsodium's crypto_auth
// (HMAC-SHA-512-256), over the channel name, a zero byte, and the encoding before the MAC. So a MAC made on one
// arm's channel fails on every other channel, and a captured message cannot be sent again: its counter is not
// newer than its sender's last, or it is too old for the clock window.
// Without a key nothing is signed or checked. Nothing here allocates or throws once constructed.
#include <sodium/crypto_auth_hmacsha512256.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "arm_runtime/channels.hpp"
#include "arm_runtime/config.hpp"
#include "arm_runtime/logging.hpp"
#include "arm_runtime/loop_clock.hpp"

namespace arm {

class LcmBus;

inline constexpr size_t kAuthKeyBytes = 32;
inline constexpr size_t kMacBytes = 32;
inline constexpr size_t kAuthBytes = 8 + 8 + kMacBytes;  // auth_t on the wire: sender, counter, MAC
using AuthKey = std::array<uint8_t, kAuthKeyBytes>;

// Reads a key file: a regular file of exactly 32 bytes that no one but its owner may read or write (mode 0600 or
// narrower). Throws ConfigError naming the file and what is wrong.
AuthKey readKeyFile(const std::string& path);
// The same without throwing: false, with `problem` saying why.
bool readKeyFile(const std::string& path, AuthKey& key, std::string& problem);
// Writes a new random key to a file that must not exist yet, with mode 0600. Returns its id; throws ConfigError.
std::string writeNewKeyFile(const std::string& path);
// A key's name for the logs and the status: 8 hex digits of its BLAKE2b hash, which tells nothing of the key.
std::string keyId(const AuthKey& key);

// The channels whose messages can move the arm or steer the controller: these are signed.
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

class MessageAuth {
 public:
  static constexpr int kMaxSenders = 64;  // senders remembered for replays; the oldest is forgotten first
  static constexpr int64_t kReloadCheckNs = 1'000'000'000;
  static constexpr int64_t kRetiredKeyGraceNs = 3 * kReloadCheckNs;  // a key a reload took away, still accepted

  // Reads the key files (readKeyFile; a missing or empty accept_key_file is no second key). Throws ConfigError.
  MessageAuth(const SecurityConfig& config, std::vector<std::string> signed_channels,
              const ClockSource& clock = systemClock());

  bool covers(std::string_view channel) const;
  // Writes sender, counter and MAC into the last kAuthBytes of an encoded message. False when it is too short.
  bool seal(std::string_view channel, uint8_t* data, size_t size) noexcept;
  // Accepted, or why not; counted, and the first of each reason logged (at most once a second each).
  AuthVerdict check(std::string_view channel, const uint8_t* data, size_t size) noexcept;

  const AuthCounters& counters() const { return counters_; }
  const std::string& keyId() const { return key_id_; }
  const std::string& acceptKeyId() const { return accept_key_id_; }
  const std::string& keyError() const { return key_error_; }  // why changed key files could not be read
  int64_t sender() const { return sender_; }

  // Reads the key files again when they changed (at most once a second; seal and check call it): rotation
  // without a restart. A key that a reload takes away is still accepted for kRetiredKeyGraceNs. Files that cannot
  // be read leave the keys as they were, and keyError() says why.
  void reloadIfChanged() noexcept;

 private:
  using KeyState = crypto_auth_hmacsha512256_state;  // the key absorbed once; copied per message
  struct FileStamp {
    int64_t mtime_ns = -1;
    int64_t size = -1;
    uint64_t inode = 0;
    bool operator==(const FileStamp&) const = default;
  };
  struct RetiredKey {
    KeyState state{};
    std::string id;
    int64_t until_ns = 0;  // monotonic; accepted before it
  };
  struct SenderSeen {
    int64_t sender = 0;
    int64_t counter = 0;
  };
  static FileStamp stampOf(const std::string& path) noexcept;
  bool loadKeys(std::string& problem);
  static void computeMac(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size,
                         uint8_t* mac) noexcept;
  static bool macMatches(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size) noexcept;
  void retire(const KeyState& key, const std::string& id, int64_t until_ns);
  bool retiredKeyMatches(std::string_view channel, const uint8_t* data, size_t size) const noexcept;
  AuthVerdict verdictOf(std::string_view channel, const uint8_t* data, size_t size) noexcept;
  AuthVerdict counterVerdict(int64_t sender, int64_t counter, int64_t now_utime) noexcept;
  void count(AuthVerdict verdict, std::string_view channel) noexcept;

  SecurityConfig config_;
  std::vector<std::string> signed_channels_;
  const ClockSource& clock_;
  KeyState key_{};
  KeyState accept_key_{};
  std::array<RetiredKey, 2> retired_{};
  bool has_accept_key_ = false;
  std::string key_id_;
  std::string accept_key_id_;
  std::string key_error_;
  FileStamp key_stamp_;
  FileStamp accept_stamp_;
  int64_t next_reload_check_ns_ = 0;
  int64_t sender_ = 0;
  int64_t last_counter_ = 0;
  std::array<SenderSeen, kMaxSenders> senders_{};
  int senders_seen_ = 0;
  int64_t forgotten_floor_ = 0;  // the newest counter of a sender forgotten while its messages could still come
  AuthCounters counters_;
  std::array<RateLimiter, 5> reject_log_{RateLimiter{1'000'000'000}, RateLimiter{1'000'000'000},
                                         RateLimiter{1'000'000'000}, RateLimiter{1'000'000'000},
                                         RateLimiter{1'000'000'000}};
};

// With security.key_file: the bus signs and checks the arm's signed channels (its channel prefix's). Returns what
// to log. Throws ConfigError for a key file that cannot be used.
std::string authenticateBus(LcmBus& bus, const SystemConfig& config, const ClockSource& clock = systemClock());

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
