#include "arm_runtime/message_auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/message_checks.hpp"

namespace arm {
namespace {

int64_t readBigEndian(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}

void writeBigEndian(uint8_t* p, int64_t value) {
  auto v = static_cast<uint64_t>(value);
  for (int i = 7; i >= 0; --i) {
    p[i] = static_cast<uint8_t>(v & 0xff);
    v >>= 8;
  }
}

constexpr size_t kFingerprintBytes = 8;  // every LCM encoding starts with its type's hash
static_assert(kAuthBytes == kAuthWireBytes);

std::string octal(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

}  // namespace

bool readKeyFile(const std::string& path, AuthKey& key, std::string& problem) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    problem = std::string("cannot open it: ") + std::strerror(errno);
  } else {
    struct stat info {};
    if (fstat(fd, &info) != 0) {
      problem = std::string("cannot stat it: ") + std::strerror(errno);
    } else if (!S_ISREG(info.st_mode)) {
      problem = "not a regular file";
    } else if ((info.st_mode & 077) != 0) {
      problem = "mode " + octal(info.st_mode) + " lets others read or write it; it must be 0600 or narrower "
                "(chmod 600 '" + path + "')";
    } else if (info.st_size != static_cast<off_t>(key.size())) {
      problem = std::to_string(info.st_size) + " bytes; a key is exactly 32 bytes (armctl keygen FILE makes one)";
    } else if (::read(fd, key.data(), key.size()) != static_cast<ssize_t>(key.size())) {
      problem = "could not read its 32 bytes";
    }
    ::close(fd);
  }
  if (problem.empty()) return true;
  sodium_memzero(key.data(), key.size());
  problem = "security key file '" + path + "': " + problem;
  return false;
}

AuthKey readKeyFile(const std::string& path) {
  AuthKey key{};
  std::string problem;
  if (!readKeyFile(path, key, problem)) throw ConfigError(problem);
  return key;
}

std::string writeNewKeyFile(const std::string& path) {
  if (sodium_init() < 0) throw ConfigError("security: libsodium could not start");
  AuthKey key{};
  randombytes_buf(key.data(), key.size());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw ConfigError("key file '" + path + "': " + std::strerror(errno) +
                      (errno == EEXIST ? " (a key is never overwritten: remove the old file first)" : ""));
  }
  const bool written = ::write(fd, key.data(), key.size()) == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  const std::string id = keyId(key);
  sodium_memzero(key.data(), key.size());
  if (!written) {
    ::unlink(path.c_str());
    throw ConfigError("key file '" + path + "': could not write the key");
  }
  return id;
}

std::string keyId(const AuthKey& key) {
  std::array<uint8_t, 16> hash{};
  crypto_generichash(hash.data(), hash.size(), key.data(), key.size(), nullptr, 0);
  char text[9];
  std::snprintf(text, sizeof text, "%02x%02x%02x%02x", hash[0], hash[1], hash[2], hash[3]);
  return text;
}

std::vector<std::string> signedChannels(const Channels& channels) {
  return {channels.state,         channels.command, channels.pose_target, channels.joint_target,
          channels.bridge_command, channels.motion,  channels.program};
}

const char* authVerdictName(AuthVerdict verdict) {
  switch (verdict) {
    case AuthVerdict::Accepted: return "accepted";
    case AuthVerdict::Unsigned: return "unsigned";
    case AuthVerdict::BadMac: return "bad MAC (forged, altered, or signed for another channel)";
    case AuthVerdict::Replay: return "replay (its counter is not newer than its sender's last)";
    case AuthVerdict::OutsideWindow: return "counter outside the clock window (security.max_clock_offset_s)";
  }
  return "?";
}

MessageAuth::MessageAuth(const SecurityConfig& config, std::vector<std::string> signed_channels,
                         const ClockSource& clock)
    : config_(config), signed_channels_(std::move(signed_channels)), clock_(clock) {
  if (sodium_init() < 0) throw ConfigError("security: libsodium could not start");
  if (config_.key_file.empty()) throw ConfigError("security: no key_file");
  if (std::string problem; !loadKeys(problem)) throw ConfigError(problem);
  do {
    randombytes_buf(&sender_, sizeof sender_);
    sender_ &= INT64_MAX;  // positive, so that it reads the same in every language's decoder
  } while (sender_ == 0);
  next_reload_check_ns_ = clock_.monotonicNs() + kReloadCheckNs;
}

MessageAuth::FileStamp MessageAuth::stampOf(const std::string& path) noexcept {
  struct stat info {};
  if (path.empty() || ::stat(path.c_str(), &info) != 0) return {};
  return {int64_t{info.st_mtim.tv_sec} * 1'000'000'000 + info.st_mtim.tv_nsec, int64_t{info.st_size},
          static_cast<uint64_t>(info.st_ino)};
}

bool MessageAuth::loadKeys(std::string& problem) {
  const FileStamp key_stamp = stampOf(config_.key_file);
  const FileStamp accept_stamp = stampOf(config_.accept_key_file);
  AuthKey key{};
  AuthKey accept{};
  // A second key that is absent or empty is none: a deployment adds it, and takes it away, while running.
  const bool has_accept = accept_stamp.size > 0;
  if (!readKeyFile(config_.key_file, key, problem) ||
      (has_accept && !readKeyFile(config_.accept_key_file, accept, problem))) {
    return false;
  }
  const std::string key_id = arm::keyId(key);
  const std::string accept_id = has_accept ? arm::keyId(accept) : std::string();
  // A key this reload takes away is still accepted for a while: a deployment swapping two files by two renames
  // may be read between them, and its peers may still sign with the key that went, until their own next read.
  const int64_t until_ns = clock_.monotonicNs() + kRetiredKeyGraceNs;
  if (!key_id_.empty() && key_id_ != key_id && key_id_ != accept_id) retire(key_, key_id_, until_ns);
  if (has_accept_key_ && accept_key_id_ != key_id && accept_key_id_ != accept_id) {
    retire(accept_key_, accept_key_id_, until_ns);
  }
  crypto_auth_hmacsha512256_init(&key_, key.data(), key.size());
  key_id_ = key_id;
  has_accept_key_ = has_accept;
  accept_key_id_ = accept_id;
  if (has_accept) crypto_auth_hmacsha512256_init(&accept_key_, accept.data(), accept.size());
  sodium_memzero(key.data(), key.size());
  sodium_memzero(accept.data(), accept.size());
  key_stamp_ = key_stamp;
  accept_stamp_ = accept_stamp;
  return true;
}

void MessageAuth::retire(const KeyState& key, const std::string& id, int64_t until_ns) {
  RetiredKey* slot = std::min_element(retired_.begin(), retired_.end(), [](const RetiredKey& a, const RetiredKey& b) {
    return a.until_ns < b.until_ns;
  });
  *slot = {key, id, until_ns};
}

bool MessageAuth::retiredKeyMatches(std::string_view channel, const uint8_t* data, size_t size) const noexcept {
  const int64_t now_ns = clock_.monotonicNs();
  for (const RetiredKey& retired : retired_) {
    if (retired.until_ns > now_ns && macMatches(retired.state, channel, data, size)) return true;
  }
  return false;
}

void MessageAuth::reloadIfChanged() noexcept {
  const int64_t now_ns = clock_.monotonicNs();
  if (now_ns < next_reload_check_ns_) return;
  next_reload_check_ns_ = now_ns + kReloadCheckNs;
  if (stampOf(config_.key_file) == key_stamp_ && stampOf(config_.accept_key_file) == accept_stamp_) return;
  std::string problem;
  if (loadKeys(problem)) {
    ++counters_.key_reloads;
    key_error_.clear();
    spdlog::info("security: key files read again: signing with key {}{}{}", key_id_,
                 has_accept_key_ ? ", also accepting key " : "", accept_key_id_);
    return;
  }
  // The stamps stay as they were, so the files are read again at the next check: an editor may not be done.
  if (problem != key_error_) spdlog::error("{}; the keys before stay in use", problem);
  key_error_ = std::move(problem);
}

bool MessageAuth::covers(std::string_view channel) const {
  return std::find(signed_channels_.begin(), signed_channels_.end(), channel) != signed_channels_.end();
}

void MessageAuth::computeMac(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size,
                             uint8_t* mac) noexcept {
  KeyState state = key;
  crypto_auth_hmacsha512256_update(&state, reinterpret_cast<const unsigned char*>(channel.data()), channel.size());
  const unsigned char zero = 0;  // so that channel "A" with bytes "B..." never signs as channel "AB" with "..."
  crypto_auth_hmacsha512256_update(&state, &zero, 1);
  crypto_auth_hmacsha512256_update(&state, data, size - kMacBytes);
  crypto_auth_hmacsha512256_final(&state, mac);
}

bool MessageAuth::macMatches(const KeyState& key, std::string_view channel, const uint8_t* data,
                             size_t size) noexcept {
  std::array<uint8_t, kMacBytes> mac{};
  computeMac(key, channel, data, size, mac.data());
  return sodium_memcmp(mac.data(), data + size - kMacBytes, kMacBytes) == 0;
}

bool MessageAuth::seal(std::string_view channel, uint8_t* data, size_t size) noexcept {
  if (size < kFingerprintBytes + kAuthBytes) return false;
  reloadIfChanged();
  last_counter_ = std::max(clock_.wallUtime(), last_counter_ + 1);
  uint8_t* auth = data + size - kAuthBytes;
  writeBigEndian(auth, sender_);
  writeBigEndian(auth + 8, last_counter_);
  computeMac(key_, channel, data, size, data + size - kMacBytes);
  return true;
}

AuthVerdict MessageAuth::check(std::string_view channel, const uint8_t* data, size_t size) noexcept {
  reloadIfChanged();
  const AuthVerdict verdict = verdictOf(channel, data, size);
  count(verdict, channel);
  return verdict;
}

AuthVerdict MessageAuth::verdictOf(std::string_view channel, const uint8_t* data, size_t size) noexcept {
  if (size < kFingerprintBytes + kAuthBytes) return AuthVerdict::Unsigned;
  const uint8_t* auth = data + size - kAuthBytes;
  const int64_t sender = readBigEndian(auth);
  const int64_t counter = readBigEndian(auth + 8);
  if (sender == 0 && counter == 0) return AuthVerdict::Unsigned;
  // The MAC first: what a message without the key claims about its sender must not touch the replay table.
  if (!macMatches(key_, channel, data, size) && !(has_accept_key_ && macMatches(accept_key_, channel, data, size)) &&
      !retiredKeyMatches(channel, data, size)) {
    return AuthVerdict::BadMac;
  }
  return counterVerdict(sender, counter, clock_.wallUtime());
}

AuthVerdict MessageAuth::counterVerdict(int64_t sender, int64_t counter, int64_t now_utime) noexcept {
  const auto window_us = static_cast<int64_t>(config_.max_clock_offset_s * 1e6);
  if (counter < now_utime - window_us || counter > now_utime + window_us) return AuthVerdict::OutsideWindow;
  auto* const begin = senders_.begin();
  auto* const end = begin + senders_seen_;
  auto* seen = std::find_if(begin, end, [sender](const SenderSeen& s) { return s.sender == sender; });
  if (seen != end) {
    if (counter <= seen->counter) return AuthVerdict::Replay;
    seen->counter = counter;
    return AuthVerdict::Accepted;
  }
  // A sender not in the table: new, or forgotten. A forgotten one's counters up to its last are replays.
  if (counter <= forgotten_floor_) return AuthVerdict::Replay;
  if (senders_seen_ == kMaxSenders) {
    auto* oldest = std::min_element(begin, end, [](const SenderSeen& a, const SenderSeen& b) {
      return a.counter < b.counter;
    });
    // Its messages older than the window are refused anyway; newer ones are refused by the floor.
    if (oldest->counter >= now_utime - window_us) forgotten_floor_ = std::max(forgotten_floor_, oldest->counter);
    *oldest = {sender, counter};
    return AuthVerdict::Accepted;
  }
  senders_[senders_seen_++] = {sender, counter};
  return AuthVerdict::Accepted;
}

void MessageAuth::count(AuthVerdict verdict, std::string_view channel) noexcept {
  switch (verdict) {
    case AuthVerdict::Accepted: ++counters_.accepted; return;
    case AuthVerdict::Unsigned: ++counters_.unsigned_messages; break;
    case AuthVerdict::BadMac: ++counters_.bad_mac; break;
    case AuthVerdict::Replay: ++counters_.replay; break;
    case AuthVerdict::OutsideWindow: ++counters_.outside_window; break;
  }
  int64_t suppressed = 0;
  if (reject_log_[static_cast<size_t>(verdict)].allow(clock_.monotonicNs(), suppressed)) {
    spdlog::warn("security: rejected a message on {}: {}; nothing in it is used ({} more of this reason since the "
                 "last report)", channel, authVerdictName(verdict), suppressed);
  }
}

std::string authenticateBus(LcmBus& bus, const SystemConfig& config, const ClockSource& clock) {
  if (config.security.key_file.empty()) return "unauthenticated: no security.key_file, so any host that reaches the "
                                               "LCM URL can move the arm";
  auto auth = std::make_unique<MessageAuth>(config.security,
                                            signedChannels(Channels::withPrefix(config.lcm.channel_prefix)), clock);
  std::string what = "authenticated: signing with key " + auth->keyId();
  if (!auth->acceptKeyId().empty()) what += ", also accepting key " + auth->acceptKeyId();
  bus.setAuth(std::move(auth));
  return what;
}

}  // namespace arm
