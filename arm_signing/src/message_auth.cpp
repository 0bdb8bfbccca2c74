#include "arm_signing/message_auth.hpp"

#include <sodium.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"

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

int64_t newSender() {
  int64_t sender = 0;
  while (sender == 0) {
    randombytes_buf(&sender, sizeof sender);
    sender &= std::numeric_limits<int64_t>::max();  // positive, so that it reads the same in every decoder
  }
  return sender;
}

}  // namespace

std::vector<std::string> signedChannels(const Channels& channels) {
  return {channels.state,         channels.command, channels.pose_target, channels.joint_target,
          channels.bridge_command, channels.motion,  channels.program,
          channels.excitation,   channels.drive_torque};
}

const char* authVerdictName(AuthVerdict verdict) {
  switch (verdict) {
    case AuthVerdict::Accepted: return "accepted";
    case AuthVerdict::Unsigned: return "unsigned";
    case AuthVerdict::BadMac: return "bad MAC (forged, altered, or signed for another channel)";
    case AuthVerdict::Replay: return "replay (its counter is not newer than its sender's last, or than this start)";
    case AuthVerdict::OutsideWindow: return "counter outside the clock window (security.max_clock_offset_s)";
  }
  return "?";
}

MessageAuth::MessageAuth(const SecurityConfig& config, std::vector<std::string> signed_channels,
                         const ClockSource& clock, KeyRing::Watch watch)
    : config_(config),
      signed_channels_(std::move(signed_channels)),
      clock_(clock),
      ring_(config.key_file, config.accept_key_file, watch),
      keys_(ring_.first()),
      window_us_(static_cast<int64_t>(config.max_clock_offset_s * 1e6)),
      wall_offset_us_(clock.wallUtime() - clock.monotonicNs() / 1000),
      sender_(newSender()),
      start_floor_(clock.wallUtime() - 1) {
  counters_.key_reloads = keys_.reloads;
}

MessageAuth::~MessageAuth() {
  sodium_memzero(&keys_.key, sizeof keys_.key);
  sodium_memzero(&keys_.accept, sizeof keys_.accept);
  for (RetiredKey& retired : keys_.retired) sodium_memzero(&retired.state, sizeof retired.state);
}

bool MessageAuth::covers(std::string_view channel) const {
  return std::find(signed_channels_.begin(), signed_channels_.end(), channel) != signed_channels_.end();
}

void MessageAuth::takeNewKeys(int64_t now_ns) noexcept {
  if (ring_.take(keys_, now_ns)) counters_.key_reloads = keys_.reloads;
}

void MessageAuth::followWallClock(int64_t wall_utime, int64_t now_ns) noexcept {
  const int64_t offset = wall_utime - now_ns / 1000;
  const int64_t step = offset - wall_offset_us_;
  wall_offset_us_ = offset;  // drift, too: NTP slews the wall clock slowly, and that is no step
  if (step > -kWallStep_us && step < kWallStep_us) return;
  // This receiver's start moves with its clock, into its new time. Its own counters no longer follow the clock: a
  // new sender starts from it.
  start_floor_ += step;
  new_sender_due_ = true;
}

void MessageAuth::computeMac(const KeyState& key, std::string_view channel, const uint8_t* data, size_t size,
                             uint8_t* mac) noexcept {
  KeyState state = key;
  crypto_auth_hmacsha512256_update(&state, reinterpret_cast<const unsigned char*>(channel.data()), channel.size());
  const unsigned char zero = 0;  // so that channel "A" with bytes "B..." never signs as channel "AB" with "..."
  crypto_auth_hmacsha512256_update(&state, &zero, 1);
  crypto_auth_hmacsha512256_update(&state, data, size - kMacBytes);
  crypto_auth_hmacsha512256_final(&state, mac);
  sodium_memzero(&state, sizeof state);  // as good as the key
}

bool MessageAuth::macMatches(const KeyState& key, std::string_view channel, const uint8_t* data,
                             size_t size) noexcept {
  std::array<uint8_t, kMacBytes> mac{};
  computeMac(key, channel, data, size, mac.data());
  return sodium_memcmp(mac.data(), data + size - kMacBytes, kMacBytes) == 0;
}

bool MessageAuth::anyKeyMatches(std::string_view channel, const uint8_t* data, size_t size,
                                int64_t now_ns) const noexcept {
  if (macMatches(keys_.key, channel, data, size)) return true;
  if (keys_.has_accept && macMatches(keys_.accept, channel, data, size)) return true;
  for (const RetiredKey& retired : keys_.retired) {
    if (!retired.id.empty() && now_ns < retired.until_ns && macMatches(retired.state, channel, data, size)) return true;
  }
  return false;
}

bool MessageAuth::seal(std::string_view channel, uint8_t* data, size_t size) noexcept {
  if (size < kFingerprintBytes + kAuthBytes) return false;
  const int64_t now_ns = clock_.monotonicNs();
  const int64_t wall = clock_.wallUtime();
  takeNewKeys(now_ns);
  followWallClock(wall, now_ns);
  if (new_sender_due_) {  // a new sender starts from the clock as it is now
    sender_ = newSender();
    last_counter_ = 0;
    new_sender_due_ = false;
  }
  last_counter_ = std::max(wall, last_counter_ + 1);
  uint8_t* auth = data + size - kAuthBytes;
  writeBigEndian(auth, sender_);
  writeBigEndian(auth + 8, last_counter_);
  computeMac(keys_.key, channel, data, size, data + size - kMacBytes);
  return true;
}

AuthVerdict MessageAuth::check(std::string_view channel, const uint8_t* data, size_t size) noexcept {
  takeNewKeys(clock_.monotonicNs());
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
  const int64_t now_ns = clock_.monotonicNs();
  const int64_t wall = clock_.wallUtime();
  followWallClock(wall, now_ns);
  // The MAC first: what a message without the key claims about its sender must not touch the replay table.
  if (!anyKeyMatches(channel, data, size, now_ns)) return AuthVerdict::BadMac;
  return counterVerdict(sender, counter, wall, now_ns);
}

AuthVerdict MessageAuth::counterVerdict(int64_t sender, int64_t counter, int64_t now_utime, int64_t now_ns) noexcept {
  auto* const begin = senders_.begin();
  auto* const end = begin + senders_seen_;
  auto* seen = std::find_if(begin, end, [sender](const SenderSeen& s) { return s.sender == sender; });
  if (seen != end) {
    // A sender seen before: its own counter orders its messages, and has kept up with the time passed on this
    // host's monotonic clock since its last one, whatever either wall clock did. So a message of it that never
    // arrived cannot be sent in much later.
    if (counter <= seen->counter) return AuthVerdict::Replay;
    const int64_t expected = seen->counter + (now_ns - seen->seen_ns) / 1000;
    if (counter < expected - window_us_ || counter > expected + window_us_) return AuthVerdict::OutsideWindow;
    seen->counter = counter;
    seen->seen_ns = now_ns;
    return AuthVerdict::Accepted;
  }
  if (counter < now_utime - window_us_ || counter > now_utime + window_us_) return AuthVerdict::OutsideWindow;
  if (counter <= start_floor_ || counter <= forgotten_floor_) return AuthVerdict::Replay;
  if (senders_seen_ == kMaxSenders) {
    auto* oldest = std::min_element(begin, end, [](const SenderSeen& a, const SenderSeen& b) {
      return a.seen_ns < b.seen_ns;
    });
    // Its messages outside the window are refused anyway; those inside it by the floor. A counter far from this
    // clock (a sender from before a step of it) must not raise the floor over every new sender.
    if (oldest->counter >= now_utime - window_us_ && oldest->counter <= now_utime + window_us_) {
      forgotten_floor_ = std::max(forgotten_floor_, oldest->counter);
    }
    *oldest = {sender, counter, now_ns};
    return AuthVerdict::Accepted;
  }
  senders_[senders_seen_++] = {sender, counter, now_ns};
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
  bus.setSigning(std::move(auth));
  return what;
}

const MessageAuth* messageAuthOf(const LcmBus& bus) { return dynamic_cast<const MessageAuth*>(bus.signing()); }

}  // namespace arm
