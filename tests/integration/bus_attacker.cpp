// bus_attacker: an attacker on the arm's LCM network, for the authentication tests. It holds no key, or a wrong
// one (--key), and until --duration has passed it
//   --forge:        sends, every millisecond, a command answering the newest state it heard (large torques), a
//                   pose target, a joint target, a stop, and a state of its own; without a key half of them are
//                   unsigned and half carry a sender, a counter and a MAC of random bytes;
//   --replay-live:  sends again, at once and once each, every message it hears on the arm's signed channels;
//   --replay-log:   sends again the signed-channel messages of an LCM log captured earlier (lcm-logger), on
//                   their own channels and, with --onto-prefix, on another arm's.
// It prints how many messages of each kind it sent.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>
#include <arm/pose_target_t.hpp>
#include <lcm/eventlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "arm_lcm/lcm_bus.hpp"
#include "arm_lcm/message_checks.hpp"
#include "arm_loop/clock.hpp"
#include "arm_signing/message_auth.hpp"

namespace {

struct Captured {
  std::string channel;
  std::vector<uint8_t> bytes;
};

// The signed-channel events of an lcm-logger log.
std::vector<Captured> readLog(const std::string& path, const std::vector<std::string>& signed_channels) {
  std::vector<Captured> events;
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  if (log == nullptr) throw std::runtime_error("cannot read the log " + path);
  while (lcm_eventlog_event_t* event = lcm_eventlog_read_next_event(log)) {
    const std::string channel(event->channel, static_cast<size_t>(event->channellen));
    if (std::find(signed_channels.begin(), signed_channels.end(), channel) != signed_channels.end()) {
      const auto* data = static_cast<const uint8_t*>(event->data);
      events.push_back({channel, std::vector<uint8_t>(data, data + event->datalen)});
    }
    lcm_eventlog_free_event(event);
  }
  lcm_eventlog_destroy(log);
  return events;
}

template <class Message>
std::vector<uint8_t> encoded(const Message& message) {
  std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

class Attacker {
 public:
  Attacker(arm::LcmBus& plain, arm::LcmBus* signer, const arm::Channels& channels)
      : plain_(plain), signer_(signer), channels_(channels) {}

  // Without a key: every other forgery unsigned, the others with a sender, a counter and random MAC bytes.
  void forge(const arm::joint_state_t* newest) {
    ++round_;
    arm::joint_command_t command{};
    command.utime = arm::wallUtime();
    command.seq = 1'000'000 + round_;
    command.state_seq = newest != nullptr ? newest->seq : 0;
    command.num_joints = 3;
    command.torque = {8.0, -8.0, 8.0};
    command.position_ref = command.velocity_ref = command.stiffness = command.damping = {0.0, 0.0, 0.0};
    send(channels_.command, encoded(command));
    arm::pose_target_t pose{};
    pose.utime = arm::wallUtime();
    pose.x = 0.25;
    pose.y = -0.15;
    send(channels_.pose_target, encoded(pose));
    arm::joint_target_t joints{};
    joints.utime = arm::wallUtime();
    joints.num_joints = 3;
    joints.position = {1.0, -1.0, 0.5};
    send(channels_.joint_target, encoded(joints));
    arm::motion_command_t stop{};
    stop.utime = arm::wallUtime();
    stop.action = arm::motion_command_t::STOP;
    send(channels_.motion, encoded(stop));
    arm::joint_state_t state{};
    state.utime = arm::wallUtime();
    state.seq = newest != nullptr ? newest->seq + 1 : 1;
    state.command_seq = -1;
    state.num_joints = 3;
    state.position = {1.0, 1.0, 1.0};
    state.velocity = state.torque = {0.0, 0.0, 0.0};
    send(channels_.state, encoded(state));
  }

  // Raw: the bytes as they were heard, MAC and all.
  void replay(const std::string& channel, const uint8_t* data, size_t size) {
    plain_.publish(channel, data, size);
    ++replayed_;
  }

  int64_t forged() const { return forged_; }
  int64_t replayed() const { return replayed_; }

 private:
  void send(const std::string& channel, std::vector<uint8_t> bytes) {
    ++forged_;
    if (signer_ != nullptr) {  // a wrong key: a well-formed signature that no receiver accepts
      signer_->publish(channel, bytes.data(), bytes.size());
      return;
    }
    if (round_ % 2 == 0 && bytes.size() >= arm::kAuthBytes) {
      for (size_t i = bytes.size() - arm::kAuthBytes; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(random_());
    }
    plain_.publish(channel, bytes.data(), bytes.size());
  }

  arm::LcmBus& plain_;
  arm::LcmBus* signer_;
  arm::Channels channels_;
  std::mt19937 random_{7};
  int64_t round_ = 0;
  int64_t forged_ = 0;
  int64_t replayed_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bus_attacker: forges and replays messages on an arm's LCM channels (authentication tests)"};
  std::string url, prefix, onto_prefix, key_file, replay_log;
  double duration_s = 10.0;
  bool forge = false;
  bool replay_live = false;
  app.add_option("--lcm-url", url)->required();
  app.add_option("--prefix", prefix, "The attacked arm's channel prefix");
  app.add_option("--key", key_file, "A key to sign forgeries with (a wrong one); default: none");
  app.add_flag("--forge", forge);
  app.add_flag("--replay-live", replay_live);
  app.add_option("--replay-log", replay_log, "An lcm-logger log to send again");
  app.add_option("--onto-prefix", onto_prefix, "Also send the log's messages on this arm's channels");
  app.add_option("--duration", duration_s)->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    const arm::Channels channels = arm::Channels::withPrefix(prefix);
    const std::vector<std::string> signed_channels = arm::signedChannels(channels);
    arm::LcmBus plain(url);
    std::unique_ptr<arm::LcmBus> signer;
    if (!key_file.empty()) {
      signer = std::make_unique<arm::LcmBus>(url);
      arm::SystemConfig config;
      config.lcm.channel_prefix = prefix;
      config.security.key_file = key_file;
      arm::authenticateBus(*signer, config);
    }
    Attacker attacker(plain, signer.get(), channels);

    arm::joint_state_t newest{};
    bool heard_state = false;
    std::set<std::pair<std::string, std::vector<uint8_t>>> replayed;  // each heard message is sent again once
    for (const std::string& channel : signed_channels) {
      plain.subscribe(channel, [&, channel](const uint8_t* data, size_t size, int64_t) {
        arm::joint_state_t state;
        if (channel == channels.state && arm::decodeChecked(state, data, size) && state.num_joints == 3 &&
            state.position[0] != 1.0) {
          newest = state;
          heard_state = true;
        }
        if (!replay_live || size < arm::kAuthBytes) return;
        std::vector<uint8_t> auth(data + size - arm::kAuthBytes, data + size - arm::kMacBytes);
        if (!replayed.insert({channel, std::move(auth)}).second) return;  // one of ours, heard back
        attacker.replay(channel, data, size);
      }, arm::LcmBus::Delivery::Each);
    }
    std::vector<Captured> log;
    if (!replay_log.empty()) log = readLog(replay_log, signed_channels);
    std::cout << "bus_attacker: attacking prefix '" << prefix << "' for " << duration_s << " s"
              << (signer ? " with a wrong key" : " with no key") << (forge ? ", forging" : "")
              << (replay_live ? ", replaying what it hears" : "")
              << (log.empty() ? "" : ", replaying " + std::to_string(log.size()) + " logged messages") << std::endl;

    const int64_t end = arm::monotonicNs() + static_cast<int64_t>(duration_s * 1e9);
    int64_t next_forgery = arm::monotonicNs();
    size_t next_logged = 0;
    while (arm::monotonicNs() < end) {
      plain.handleWithin(1);
      if (forge && arm::monotonicNs() >= next_forgery) {
        attacker.forge(heard_state ? &newest : nullptr);
        next_forgery += 1'000'000;
      }
      for (int i = 0; i < 4 && !log.empty(); ++i, next_logged = (next_logged + 1) % log.size()) {
        const Captured& event = log[next_logged];
        attacker.replay(event.channel, event.bytes.data(), event.bytes.size());
        if (!onto_prefix.empty()) {
          attacker.replay(onto_prefix + event.channel.substr(prefix.size()), event.bytes.data(), event.bytes.size());
        }
      }
    }
    std::cout << "bus_attacker: forged " << attacker.forged() << ", replayed " << attacker.replayed() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bus_attacker: " << e.what() << "\n";
    return 2;
  }
}
