// Signed messages: the key file's checks, the MAC over channel and bytes, replays, the clock window, rotation and
// reloading, the sender table, and LcmBus checking before any handler sees a message.
#include "arm_signing/message_auth.hpp"

#include <arm/bridge_command_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>
#include <arm/program_t.hpp>
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "arm_lcm/lcm_bus.hpp"

namespace arm::message_auth_test {
namespace {

using Bytes = std::vector<uint8_t>;
constexpr const char* kCommand = "ARM_COMMAND";

class KeyFolder {
 public:
  KeyFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "arm-auth-test.XXXXXX").string();
    folder_ = mkdtemp(pattern.data());
  }
  ~KeyFolder() { std::filesystem::remove_all(folder_); }
  // A key file of `size` bytes, all `fill`, with `mode`.
  std::string write(const std::string& name, uint8_t fill, mode_t mode = 0600, size_t size = 32) const {
    const std::string path = folder_ + "/" + name;
    std::filesystem::remove(path);
    std::ofstream(path, std::ios::binary) << std::string(size, static_cast<char>(fill));
    chmod(path.c_str(), mode);
    return path;
  }
  std::string path(const std::string& name) const { return folder_ + "/" + name; }

 private:
  std::string folder_;
};

SecurityConfig security(const std::string& key, const std::string& accept = "") {
  SecurityConfig config;
  config.key_file = key;
  config.accept_key_file = accept;
  return config;
}

std::vector<std::string> channels() { return signedChannels(Channels::withPrefix("")); }

Bytes encodedCommand(int64_t seq = 1) {
  arm::joint_command_t c{};
  c.utime = 5;
  c.seq = seq;
  c.state_seq = seq;
  c.num_joints = 3;
  c.torque = {1.0, -2.0, 3.0};
  c.position_ref = c.velocity_ref = c.stiffness = c.damping = {0.0, 0.0, 0.0};
  Bytes bytes(static_cast<size_t>(c.getEncodedSize()));
  c.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

Bytes sealed(MessageAuth& auth, const std::string& channel, Bytes bytes) {
  EXPECT_TRUE(auth.seal(channel, bytes.data(), bytes.size()));
  return bytes;
}

std::string errorOf(const std::string& path) {
  try {
    readKeyFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(KeyFile, ExactlyThirtyTwoBytesOfModeSixHundredOrNarrower) {
  KeyFolder keys;
  EXPECT_EQ(readKeyFile(keys.write("a.key", 7))[31], 7);
  EXPECT_EQ(readKeyFile(keys.write("r.key", 7, 0400))[0], 7);
  EXPECT_EQ(keyId(readKeyFile(keys.write("b.key", 7))).size(), 8u);
  EXPECT_NE(keyId(readKeyFile(keys.write("c.key", 8))), keyId(readKeyFile(keys.write("d.key", 7))));
}

TEST(KeyFile, RefusesAFileOthersCanReadAWrongSizeAMissingFileAndAFolder) {
  KeyFolder keys;
  const std::string open = errorOf(keys.write("open.key", 1, 0644));
  EXPECT_NE(open.find("mode 0644 lets others read or write it; it must be 0600 or narrower"), std::string::npos) << open;
  EXPECT_NE(open.find("open.key"), std::string::npos) << open;
  EXPECT_NE(errorOf(keys.write("group.key", 1, 0640)).find("mode 0640"), std::string::npos);
  EXPECT_NE(errorOf(keys.write("short.key", 1, 0600, 31)).find("31 bytes; a key is exactly 32 bytes"), std::string::npos);
  EXPECT_NE(errorOf(keys.path("none.key")).find("cannot open it"), std::string::npos);
  std::filesystem::create_directory(keys.path("dir.key"));
  EXPECT_NE(errorOf(keys.path("dir.key")).find("not a regular file"), std::string::npos);
  EXPECT_THROW(MessageAuth(security(keys.write("bad.key", 1, 0644)), channels()), ConfigError);
}

// Someone else's 0600 file is someone else's key: root could read it, and its owner could swap it for their own.
TEST(KeyFile, RefusesAFileOwnedBySomeoneElse) {
  KeyFolder keys;
  const std::string path = keys.write("theirs.key", 1);
  const uid_t other = geteuid() == 0 ? 65534 : geteuid() + 1;
  if (chown(path.c_str(), other, static_cast<gid_t>(-1)) != 0) GTEST_SKIP() << "chown needs root here";
  const std::string problem = errorOf(path);
  EXPECT_NE(problem.find("owned by uid " + std::to_string(other) + ", not by this process's user"), std::string::npos)
      << problem;
}

// This process's environment variable `name` set (or unset, with nullptr) for the guard's span, then as it was: the
// runner may be a service of systemd's itself.
class EnvironmentVariable {
 public:
  EnvironmentVariable(const char* name, const char* value) : name_(name) {
    if (const char* before = std::getenv(name)) before_ = before;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~EnvironmentVariable() {
    if (before_) {
      setenv(name_, before_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  EnvironmentVariable(const EnvironmentVariable&) = delete;
  EnvironmentVariable& operator=(const EnvironmentVariable&) = delete;

 private:
  const char* name_;
  std::optional<std::string> before_;
};

// JOURNAL_STREAM naming this process's stderr, as systemd sets it for a service whose output goes to the journal.
std::string journalStreamOfStderr() {
  struct stat st {};
  if (fstat(STDERR_FILENO, &st) != 0) return "";
  return std::to_string(static_cast<uintmax_t>(st.st_dev)) + ":" + std::to_string(static_cast<uintmax_t>(st.st_ino));
}

constexpr int kCannotDropRoot = 3;  // the child's exit status when it could not become nobody

// readKeyFile's problem with `path`, as a process of uid and gid 65534 (nobody) sees it, run as a service of
// systemd's or by hand: in a child, whose user is dropped before it reads. "" when the child could not drop root.
std::string problemAsNobody(const std::string& path, bool as_service) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const std::string stream = journalStreamOfStderr();
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    if (as_service) {
      setenv("JOURNAL_STREAM", stream.c_str(), 1);
    } else {
      unsetenv("JOURNAL_STREAM");
    }
    if (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0) _exit(kCannotDropRoot);
    AuthKey key{};
    std::string problem;
    const bool read = readKeyFile(path, key, problem);
    const std::string said = read ? "read it" : problem;
    _exit(write(fds[1], said.data(), said.size()) == static_cast<ssize_t>(said.size()) ? 0 : 4);
  }
  close(fds[1]);
  std::string said;
  char buffer[512];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) said.append(buffer, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kCannotDropRoot) return "";
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? said : "the child failed: " + std::to_string(status);
}

// A key the process cannot even open (root's 0600 file, named by --set to a unit's DynamicUser): the error says whose
// file it is, at what mode, and how such a key is given, by hand or as a service.
TEST(KeyFile, AKeyThisUserCannotOpenIsNamedWithItsOwnerModeAndTheWayToGiveIt) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to read as another user";
  // In /tmp, whatever TMPDIR says: nobody must be able to reach the folder.
  std::string pattern = "/tmp/arm-key-owner-test.XXXXXX";
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const std::string folder = pattern, path = folder + "/roots.key";
  std::ofstream(path, std::ios::binary) << std::string(32, 'k');
  ASSERT_EQ(chmod(path.c_str(), 0600), 0);
  ASSERT_EQ(chmod(folder.c_str(), 0711), 0);  // the folder lets anyone reach the file, not list it
  const std::string by_hand = problemAsNobody(path, false);
  if (by_hand.empty()) {
    std::filesystem::remove_all(folder);
    GTEST_SKIP() << "cannot become uid 65534 here";
  }
  EXPECT_EQ(by_hand, "security key file '" + path + "': cannot open it: Permission denied (owned by uid 0 at mode "
                     "0600, and this process runs as uid 65534); the key must be this user's, at mode 0600 (chown, "
                     "then chmod 600 '" + path + "')");
  const std::string as_service = problemAsNobody(path, true);
  EXPECT_NE(as_service.find("(owned by uid 0 at mode 0600, and this process runs as uid 65534)"), std::string::npos)
      << as_service;
  EXPECT_NE(as_service.find("; as a systemd service, give the key through LoadCredential= instead (docs/deploying.md, "
                            "\"Keys\")"),
            std::string::npos)
      << as_service;
  ASSERT_EQ(chmod(folder.c_str(), 0700), 0);  // root's keys folder, as docs/deploying.md makes it
  const std::string hidden = problemAsNobody(path, false);
  EXPECT_NE(hidden.find("cannot open it: Permission denied (this process, uid 65534, cannot enter a folder on its "
                        "path); every folder up to the key must let uid 65534 in"),
            std::string::npos)
      << hidden;
  std::filesystem::remove_all(folder);
}

// As a service, a key file's problem of who may read it (here the mode) also says how a unit gets its key; one of
// another kind (its size) does not, and neither does a process run by hand.
TEST(KeyFile, AsAServiceAKeyFileOthersMayReadSaysHowAUnitGetsItsKey) {
  KeyFolder keys;
  const std::string open = keys.write("open.key", 1, 0644), short_key = keys.write("short.key", 1, 0600, 31);
  const std::string hint = "; as a systemd service, give the key through LoadCredential= instead";
  {
    const EnvironmentVariable service("JOURNAL_STREAM", journalStreamOfStderr().c_str());
    const std::string problem = errorOf(open);
    EXPECT_NE(problem.find("mode 0644 lets others read or write it; it must be 0600 or narrower (chmod 600 '" + open +
                           "')" + hint),
              std::string::npos)
        << problem;
    EXPECT_EQ(errorOf(short_key).find("LoadCredential"), std::string::npos) << "its size is not systemd's to fix";
  }
  {
    const EnvironmentVariable by_hand("JOURNAL_STREAM", nullptr);
    EXPECT_EQ(errorOf(open).find("LoadCredential"), std::string::npos) << "by hand, no systemd hint";
  }
}

// Every signed type ends in auth_t, so the seal's 48 bytes are the encoding's last: a field added after auth would
// put the MAC in the middle of the message.
template <class Message>
void expectAuthIsLast(Message message) {
  message.auth.sender = 0x0102030405060708;
  message.auth.counter = 0x1112131415161718;
  for (int i = 0; i < 32; ++i) message.auth.mac[i] = static_cast<int8_t>(0x40 + i);
  Bytes bytes(static_cast<size_t>(message.getEncodedSize()));
  ASSERT_EQ(message.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  const uint8_t* tail = bytes.data() + bytes.size() - kAuthBytes;
  EXPECT_EQ(tail[0], 0x01);
  EXPECT_EQ(tail[8], 0x11);
  EXPECT_EQ(tail[15], 0x18);
  EXPECT_EQ(tail[16], 0x40);
  EXPECT_EQ(tail[47], 0x40 + 31);
}

TEST(SignedTypes, AuthIsTheLastFortyEightBytesOfEveryOne) {
  arm::joint_state_t state{};
  state.num_joints = 3;
  state.position = state.velocity = state.torque = {0.1, 0.2, 0.3};
  expectAuthIsLast(state);
  arm::joint_command_t command{};
  command.num_joints = 3;
  command.torque = command.position_ref = command.velocity_ref = command.stiffness = command.damping = {1, 2, 3};
  expectAuthIsLast(command);
  expectAuthIsLast(arm::pose_target_t{});
  arm::joint_target_t joints{};
  joints.num_joints = 3;
  joints.position = {1, 2, 3};
  expectAuthIsLast(joints);
  arm::bridge_command_t bridge{};
  bridge.action = "arm";
  expectAuthIsLast(bridge);
  expectAuthIsLast(arm::motion_command_t{});
  arm::program_t program{};
  program.name = "p";
  program.num_moves = 2;
  program.moves.resize(2);
  expectAuthIsLast(program);
  arm::excitation_t excitation{};
  excitation.name = "e";
  expectAuthIsLast(excitation);
}

TEST(MessageAuth, ASealedMessageIsAcceptedAndCarriesSenderAndCounter) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock);
  MessageAuth receiver(security(keys.path("k")), channels(), clock);
  const Bytes bytes = sealed(sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, bytes.data(), bytes.size()), AuthVerdict::Accepted);
  arm::joint_command_t decoded{};
  ASSERT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(decoded.auth.sender, sender.sender());
  EXPECT_EQ(decoded.auth.counter, clock.wallUtime());
  EXPECT_EQ(decoded.torque[1], -2.0) << "sealing touches only the auth bytes";
  EXPECT_EQ(receiver.counters().accepted, 1);
}

TEST(MessageAuth, UnsignedShortAlteredWrongKeyAndAnotherChannelAreRejectedByReason) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock);
  MessageAuth stranger(security(keys.write("other", 2)), channels(), clock);
  MessageAuth receiver(security(keys.path("k")), channels(), clock);
  const Bytes plain = encodedCommand();
  EXPECT_EQ(receiver.check(kCommand, plain.data(), plain.size()), AuthVerdict::Unsigned);
  EXPECT_EQ(receiver.check(kCommand, plain.data(), 20), AuthVerdict::Unsigned);
  Bytes altered = sealed(sender, kCommand, encodedCommand());
  altered[40] ^= 0x01;  // a torque bit
  EXPECT_EQ(receiver.check(kCommand, altered.data(), altered.size()), AuthVerdict::BadMac);
  const Bytes forged = sealed(stranger, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, forged.data(), forged.size()), AuthVerdict::BadMac);
  const Bytes other_arm = sealed(sender, "LEFT_ARM_COMMAND", encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, other_arm.data(), other_arm.size()), AuthVerdict::BadMac);
  const AuthCounters& c = receiver.counters();
  EXPECT_EQ(c.unsigned_messages, 2);
  EXPECT_EQ(c.bad_mac, 3);
  EXPECT_EQ(c.accepted, 0);
}

TEST(MessageAuth, AMessageSeenBeforeOrOlderThanItsSendersLastIsAReplay) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock);
  MessageAuth receiver(security(keys.path("k")), channels(), clock);
  const Bytes first = sealed(sender, kCommand, encodedCommand(1));
  const Bytes second = sealed(sender, kCommand, encodedCommand(2));  // the same microsecond: counter + 1
  EXPECT_EQ(receiver.check(kCommand, second.data(), second.size()), AuthVerdict::Accepted);
  EXPECT_EQ(receiver.check(kCommand, second.data(), second.size()), AuthVerdict::Replay);
  EXPECT_EQ(receiver.check(kCommand, first.data(), first.size()), AuthVerdict::Replay);
  EXPECT_EQ(receiver.counters().replay, 2);
}

TEST(MessageAuth, ACounterFartherFromTheClockThanTheWindowIsRejected) {
  KeyFolder keys;
  ManualClock sender_clock;
  ManualClock receiver_clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), sender_clock);
  MessageAuth receiver(security(keys.path("k")), channels(), receiver_clock);  // window 2 s
  const Bytes captured = sealed(sender, kCommand, encodedCommand());
  receiver_clock.advance(2'500'000'000);
  EXPECT_EQ(receiver.check(kCommand, captured.data(), captured.size()), AuthVerdict::OutsideWindow)
      << "a message captured 2.5 s ago is refused even by a receiver that never saw it";
  sender_clock.advance(5'000'000'000);  // the sender's clock is now 2.5 s ahead of the receiver's
  const Bytes ahead = sealed(sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, ahead.data(), ahead.size()), AuthVerdict::OutsideWindow);
  receiver_clock.advance(1'000'000'000);  // 1.5 s apart: within the window
  EXPECT_EQ(receiver.check(kCommand, ahead.data(), ahead.size()), AuthVerdict::Accepted);
  EXPECT_EQ(receiver.counters().outside_window, 2);
}

TEST(MessageAuth, TheSecondKeyIsAcceptedButNeverUsedForSending) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth old_sender(security(keys.write("old", 1)), channels(), clock);
  MessageAuth new_sender(security(keys.write("new", 2)), channels(), clock);
  MessageAuth rotating(security(keys.path("new"), keys.path("old")), channels(), clock);
  const Bytes from_old = sealed(old_sender, kCommand, encodedCommand());
  const Bytes from_new = sealed(new_sender, kCommand, encodedCommand());
  EXPECT_EQ(rotating.check(kCommand, from_old.data(), from_old.size()), AuthVerdict::Accepted);
  EXPECT_EQ(rotating.check(kCommand, from_new.data(), from_new.size()), AuthVerdict::Accepted);
  const Bytes from_rotating = sealed(rotating, kCommand, encodedCommand());
  MessageAuth old_only(security(keys.path("old")), channels(), clock);
  EXPECT_EQ(old_only.check(kCommand, from_rotating.data(), from_rotating.size()), AuthVerdict::BadMac)
      << "the rotating host signs with its first key only";
  EXPECT_EQ(rotating.keyId(), keyId(readKeyFile(keys.path("new"))));
  EXPECT_EQ(rotating.acceptKeyId(), keyId(readKeyFile(keys.path("old"))));
}

constexpr KeyRing::Watch kByHand = KeyRing::Watch::ByHand;

// Anything checked: the receiver takes what its watcher handed over at its next check.
void takeKeys(MessageAuth& receiver) {
  const Bytes nothing(8 + kAuthBytes, 0);
  receiver.check(kCommand, nothing.data(), nothing.size());
}

TEST(MessageAuth, ChangedKeyFilesAreReadAgainAndABrokenOneKeepsTheKeysBefore) {
  KeyFolder keys;
  ManualClock clock;
  const std::string key = keys.write("k", 1);
  MessageAuth receiver(security(key, keys.path("accept")), channels(), clock, kByHand);  // no second key yet
  EXPECT_EQ(receiver.acceptKeyId(), "");
  MessageAuth next(security(keys.write("next", 2)), channels(), clock, kByHand);
  const Bytes from_next = sealed(next, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, from_next.data(), from_next.size()), AuthVerdict::BadMac);

  keys.write("accept", 2);  // the deployment's first step of a rotation: everyone accepts the next key
  receiver.checkKeyFiles();
  const Bytes again = sealed(next, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, again.data(), again.size()), AuthVerdict::Accepted);
  EXPECT_EQ(receiver.acceptKeyId(), next.keyId());
  EXPECT_EQ(receiver.counters().key_reloads, 1);

  const std::string before = receiver.keyId();
  keys.write("k", 3, 0644);  // a mistake: readable by others
  receiver.checkKeyFiles();
  takeKeys(receiver);
  EXPECT_EQ(receiver.keyId(), before);
  EXPECT_NE(receiver.keyError().find("mode 0644"), std::string::npos) << receiver.keyError();
  chmod(key.c_str(), 0600);  // mended: read at the next check, though its content did not change since
  receiver.checkKeyFiles();
  takeKeys(receiver);
  EXPECT_EQ(receiver.keyError(), "");
  EXPECT_EQ(receiver.keyId(), keyId(readKeyFile(key)));
  EXPECT_EQ(receiver.counters().key_reloads, 2);
}

// Step 2 of a rotation swaps two files by two renames; a read between them sees the new key twice. The old key,
// which the peers may still sign with, stays accepted for a grace period, then goes.
TEST(MessageAuth, AKeyAReloadTakesAwayIsAcceptedForAGracePeriod) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth old_sender(security(keys.write("old", 1)), channels(), clock, kByHand);
  const std::string key = keys.write("k", 1);
  MessageAuth receiver(security(key, keys.write("accept", 2)), channels(), clock, kByHand);
  keys.write("k", 2);  // the first rename: signing with the next key, which is also the accepted one
  receiver.checkKeyFiles();
  takeKeys(receiver);
  ASSERT_EQ(receiver.keyId(), receiver.acceptKeyId());
  const Bytes during = sealed(old_sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, during.data(), during.size()), AuthVerdict::Accepted);
  clock.advance(KeyRing::kRetiredKeyGrace_ns);
  const Bytes after = sealed(old_sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, after.data(), after.size()), AuthVerdict::BadMac);
}

// The documented rotation read between the two renames of step 2: the old key is retired, accepted again as the
// second key, and retired again at step 3. Its second retirement has a grace of its own.
TEST(MessageAuth, AKeyRetiredAgainGetsAGraceOfItsOwn) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth old_sender(security(keys.write("old", 1)), channels(), clock, kByHand);
  MessageAuth receiver(security(keys.write("k", 1), keys.write("accept", 2)), channels(), clock, kByHand);
  keys.write("k", 2);  // step 2, first rename: the old key goes (first retirement)
  receiver.checkKeyFiles();
  takeKeys(receiver);
  keys.write("accept", 1);  // step 2, second rename: the old key is accepted again
  receiver.checkKeyFiles();
  takeKeys(receiver);
  clock.advance(KeyRing::kRetiredKeyGrace_ns * 2);  // the first retirement's grace is long over
  keys.write("accept", 0, 0600, 0);  // step 3: the accept file emptied, the old key goes again
  receiver.checkKeyFiles();
  takeKeys(receiver);
  EXPECT_EQ(receiver.acceptKeyId(), "");
  clock.advance(KeyRing::kRetiredKeyGrace_ns / 2);
  const Bytes late_peer = sealed(old_sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, late_peer.data(), late_peer.size()), AuthVerdict::Accepted)
      << "a peer still on the old key was refused within the grace of its second retirement";
  clock.advance(KeyRing::kRetiredKeyGrace_ns);
  const Bytes later = sealed(old_sender, kCommand, encodedCommand());
  EXPECT_EQ(receiver.check(kCommand, later.data(), later.size()), AuthVerdict::BadMac);
}

// A message of a known sender that never arrived (lost, or dropped from a full queue) and is sent in an hour later
// is no replay by its counter alone: the counter must have kept up with the time passed.
TEST(MessageAuth, AKnownSendersMessageSentInMuchLaterIsRefused) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock, kByHand);
  MessageAuth receiver(security(keys.path("k")), channels(), clock, kByHand);
  clock.advance(1'000'000);
  const Bytes first = sealed(sender, kCommand, encodedCommand(1));
  ASSERT_EQ(receiver.check(kCommand, first.data(), first.size()), AuthVerdict::Accepted);
  clock.advance(1'000'000);
  const Bytes lost = sealed(sender, kCommand, encodedCommand(2));  // heard by an attacker, not by the receiver
  clock.advance(3'600'000'000'000);
  EXPECT_EQ(receiver.check(kCommand, lost.data(), lost.size()), AuthVerdict::OutsideWindow);
  const Bytes now = sealed(sender, kCommand, encodedCommand(3));
  EXPECT_EQ(receiver.check(kCommand, now.data(), now.size()), AuthVerdict::Accepted);
}

// A receiver that starts refuses what was sent before it: a capture replayed into a restarted controller.
TEST(MessageAuth, AReceiverRefusesWhatItsSendersSentBeforeItStarted) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock, kByHand);
  const Bytes captured = sealed(sender, kCommand, encodedCommand());
  clock.advance(500'000'000);  // within the clock window
  MessageAuth restarted(security(keys.path("k")), channels(), clock, kByHand);
  EXPECT_EQ(restarted.check(kCommand, captured.data(), captured.size()), AuthVerdict::Replay);
  const Bytes fresh = sealed(sender, kCommand, encodedCommand());
  EXPECT_EQ(restarted.check(kCommand, fresh.data(), fresh.size()), AuthVerdict::Accepted);
}

// An NTP step or `date -s` on the host: senders and receivers already talking go on, a sender whose clock went
// back starts as a new sender (its old counters ran ahead), and what was sent before the step stays refused.
TEST(MessageAuth, AWallClockSteppedBackOrForwardStopsNothing) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth plant(security(keys.write("k", 1)), channels(), clock, kByHand);
  MessageAuth controller(security(keys.path("k")), channels(), clock, kByHand);
  clock.advance(1'000'000);
  const Bytes before_step = sealed(plant, kCommand, encodedCommand());
  ASSERT_EQ(controller.check(kCommand, before_step.data(), before_step.size()), AuthVerdict::Accepted);
  const int64_t old_sender = plant.sender();
  for (const int64_t step_us : {-3'600'000'000LL, 7'200'000'000LL, -10'000'000LL}) {
    clock.stepWall(step_us);
    clock.advance(1'000'000);
    const Bytes after = sealed(plant, kCommand, encodedCommand());
    EXPECT_EQ(controller.check(kCommand, after.data(), after.size()), AuthVerdict::Accepted) << step_us;
    MessageAuth started_later(security(keys.path("k")), channels(), clock, kByHand);
    EXPECT_NE(started_later.check(kCommand, before_step.data(), before_step.size()), AuthVerdict::Accepted)
        << "a capture from before a step of " << step_us << " us was taken by a receiver started after it";
    clock.advance(1'000'000);
    const Bytes next = sealed(plant, kCommand, encodedCommand());
    EXPECT_EQ(started_later.check(kCommand, next.data(), next.size()), AuthVerdict::Accepted)
        << "a receiver that started after a step of " << step_us << " us refuses the running sender";
    EXPECT_EQ(controller.check(kCommand, before_step.data(), before_step.size()), AuthVerdict::Replay);
  }
  EXPECT_NE(plant.sender(), old_sender) << "the steps back gave the plant a new sender id";
}

TEST(MessageAuth, ASenderForgottenForANewOneCannotBeReplayed) {
  KeyFolder keys;
  ManualClock clock;
  const std::string key = keys.write("k", 1);
  MessageAuth receiver(security(key), channels(), clock);
  MessageAuth first(security(key), channels(), clock);
  const Bytes first_message = sealed(first, kCommand, encodedCommand());
  ASSERT_EQ(receiver.check(kCommand, first_message.data(), first_message.size()), AuthVerdict::Accepted);
  for (int i = 0; i < MessageAuth::kMaxSenders; ++i) {  // as many new senders as the table holds
    clock.advance(1000);
    MessageAuth other(security(key), channels(), clock);
    const Bytes m = sealed(other, kCommand, encodedCommand());
    ASSERT_EQ(receiver.check(kCommand, m.data(), m.size()), AuthVerdict::Accepted);
  }
  EXPECT_EQ(receiver.check(kCommand, first_message.data(), first_message.size()), AuthVerdict::Replay);
}

TEST(MessageAuth, SealingAndCheckingDoNotAllocate) {
  KeyFolder keys;
  ManualClock clock;
  MessageAuth sender(security(keys.write("k", 1)), channels(), clock, kByHand);
  MessageAuth receiver(security(keys.path("k"), keys.path("accept")), channels(), clock, kByHand);
  Bytes bytes = encodedCommand();
  Bytes forged = encodedCommand();
  forged[forged.size() - kAuthBytes] = 0x01;  // a sender, and no MAC that any key made
  keys.write("accept", 2);
  receiver.checkKeyFiles();  // a new key set waits for the receiver's next check: taken inside the counted loop
  int accepted = 0;
  int64_t allocations = 0;
  {
    test::CountAllocations counting;
    for (int i = 0; i < 100; ++i) {
      clock.advance(10'000'000);
      sender.seal(kCommand, bytes.data(), bytes.size());
      accepted += receiver.check(kCommand, bytes.data(), bytes.size()) == AuthVerdict::Accepted ? 1 : 0;
      receiver.check(kCommand, forged.data(), forged.size());  // a rejection, logged once
    }
    allocations = counting.count();
  }
  EXPECT_EQ(accepted, 100);
  EXPECT_EQ(receiver.counters().bad_mac, 100);
  EXPECT_FALSE(receiver.acceptKeyId().empty()) << "the waiting key set was not taken";
  EXPECT_EQ(allocations, 0);
}

// LcmBus checks at arrival, before a Newest selection: forged messages after the good one do not hide it.
TEST(LcmBusAuth, OnlyVerifiedMessagesReachTheHandlersAndForgeriesAfterTheGoodOneDoNotHideIt) {
  KeyFolder keys;
  const std::string key = keys.write("k", 1);
  const std::string wrong = keys.write("wrong", 2);
  LcmBus bus("memq://");
  std::vector<int64_t> seqs;
  bus.subscribe(kCommand, [&](const uint8_t* d, size_t n, int64_t) {
    arm::joint_command_t c{};
    if (c.decode(d, 0, static_cast<int>(n)) == static_cast<int>(n)) seqs.push_back(c.seq);
  });
  auto receiver = std::make_unique<MessageAuth>(security(key), channels());  // started before anything was sent
  bus.setSigning(std::make_unique<MessageAuth>(security(key), channels()));
  const Bytes good = encodedCommand(7);
  ASSERT_TRUE(bus.publish(kCommand, good.data(), good.size()));  // signed by the bus's own key
  // memq queues the bytes as published, and the bus checks them when it takes them in: switch keys to forge.
  bus.setSigning(std::make_unique<MessageAuth>(security(wrong), channels()));
  for (int i = 0; i < 20; ++i) {
    const Bytes forged = encodedCommand(100 + i);
    ASSERT_TRUE(bus.publish(kCommand, forged.data(), forged.size()));
  }
  bus.setSigning(nullptr);
  const Bytes plain = encodedCommand(200);
  ASSERT_TRUE(bus.publish(kCommand, plain.data(), plain.size()));
  bus.setSigning(std::move(receiver));
  EXPECT_EQ(bus.handleReady(), 22);
  EXPECT_EQ(bus.memqQueued(), 0) << "a rejected message is taken in like any other";
  EXPECT_EQ(seqs, std::vector<int64_t>{7});
  EXPECT_EQ(messageAuthOf(bus)->counters().bad_mac, 20);
  EXPECT_EQ(messageAuthOf(bus)->counters().unsigned_messages, 1);
}

// Two subscriptions to one channel on one bus (a node and a listener, say) each get the message, checked once: a
// second check would take it for a replay of the first.
TEST(LcmBusAuth, TwoSubscriptionsToOneChannelBothGetEachMessage) {
  KeyFolder keys;
  LcmBus bus("memq://");
  int first = 0;
  int second = 0;
  bus.subscribe(kCommand, [&](const uint8_t*, size_t, int64_t) { ++first; }, LcmBus::Delivery::Each);
  bus.subscribe(kCommand, [&](const uint8_t*, size_t, int64_t) { ++second; });
  bus.setSigning(std::make_unique<MessageAuth>(security(keys.write("k", 1)), channels()));
  for (int i = 0; i < 3; ++i) {
    const Bytes command = encodedCommand(i);
    ASSERT_TRUE(bus.publish(kCommand, command.data(), command.size()));
    EXPECT_EQ(bus.handleReady(), 1);
  }
  EXPECT_EQ(first, 3);
  EXPECT_EQ(second, 3);
  EXPECT_EQ(messageAuthOf(bus)->counters().accepted, 3);
  EXPECT_EQ(messageAuthOf(bus)->counters().replay, 0);
}

TEST(LcmBusAuth, ChannelsOutsideTheSignedOnesAreNeitherSignedNorChecked) {
  KeyFolder keys;
  LcmBus bus("memq://");
  int received = 0;
  bus.subscribe("ARM_CONTROLLER_STATUS", [&](const uint8_t*, size_t, int64_t) { ++received; });
  bus.setSigning(std::make_unique<MessageAuth>(security(keys.write("k", 1)), channels()));
  const std::string text = "a status is not signed";
  ASSERT_TRUE(bus.publish("ARM_CONTROLLER_STATUS", text.data(), text.size()));
  EXPECT_EQ(bus.handleReady(), 1);
  EXPECT_EQ(received, 1);
  EXPECT_EQ(messageAuthOf(bus)->counters().unsigned_messages, 0);
}

}  // namespace
}  // namespace arm::message_auth_test
