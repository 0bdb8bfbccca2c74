#include "arm_system.hpp"

#include <arm/joint_target_t.hpp>
#include <arm/pose_target_t.hpp>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "arm_loop/clock.hpp"
#include "arm_signing/message_auth.hpp"

namespace arm::test {

std::string privateLcmUrl(int port) {
  // ARM_TEST_PORT_OFFSET lets two checkouts run their integration tests at once without hearing each other.
  const char* offset = std::getenv("ARM_TEST_PORT_OFFSET");
  if (offset != nullptr) port += std::atoi(offset);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

ArmSystem::ArmSystem(const std::string& name, int port, const std::string& channel_prefix)
    : name_(name),
      url_(privateLcmUrl(port)),
      dir_(testDirectory(name)),
      channel_prefix_(channel_prefix),
      channels_(Channels::withPrefix(channel_prefix)) {
  bus_ = std::make_unique<LcmBus>(url_);
  listener_ = std::make_unique<ArmListener>(*bus_, channels_);
}

void ArmSystem::useKey(const std::string& key_file, const std::string& accept_key_file) {
  SystemConfig config;
  config.lcm.channel_prefix = channel_prefix_;
  config.security.key_file = key_file;
  config.security.accept_key_file = accept_key_file;
  authenticateBus(*bus_, config);
  security_args_ = {"--set", "security.key_file = '" + key_file + "'"};
  if (!accept_key_file.empty()) {
    security_args_.insert(security_args_.end(), {"--set", "security.accept_key_file = '" + accept_key_file + "'"});
  }
}

std::vector<std::string> ArmSystem::commonArgs(const std::string& url) const {
  std::vector<std::string> args{"--lcm-url", url, "--config", config_};
  if (!channel_prefix_.empty()) args.insert(args.end(), {"--channel-prefix", channel_prefix_});
  args.insert(args.end(), security_args_.begin(), security_args_.end());
  return args;
}

void ArmSystem::startPlant(bool lockstep, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{ARM_PLANT_BIN};
  const std::vector<std::string> common = commonArgs(plant_url_.empty() ? url_ : plant_url_);
  argv.insert(argv.end(), common.begin(), common.end());
  if (lockstep) {
    argv.emplace_back("--lockstep");
    for (const std::string& a : normalScheduling()) argv.push_back(a);
  }
  argv.insert(argv.end(), extra.begin(), extra.end());
  plant_lockstep_ = lockstep;
  plant_ = std::make_unique<ChildProcess>(argv, dir_ + "/plant.log");
}

std::vector<std::string> ArmSystem::controllerArgs() const {
  std::vector<std::string> argv{ARM_CONTROLLER_BIN};
  const std::vector<std::string> common = commonArgs(url_);
  argv.insert(argv.end(), common.begin(), common.end());
  if (plant_lockstep_) {
    const std::vector<std::string> patience = lockstepPatience();
    argv.insert(argv.end(), patience.begin(), patience.end());
    for (const std::string& a : normalScheduling()) argv.push_back(a);
  }
  return argv;
}

void ArmSystem::startController(const std::vector<std::string>& extra) {
  std::vector<std::string> argv = controllerArgs();
  argv.insert(argv.end(), extra.begin(), extra.end());
  controller_ = std::make_unique<ChildProcess>(argv, dir_ + "/controller" + std::to_string(++controller_starts_) + ".log");
}

std::unique_ptr<ChildProcess> ArmSystem::startExtraController(const std::string& log_name) {
  const std::vector<std::string> argv = controllerArgs();
  return std::make_unique<ChildProcess>(argv, dir_ + "/" + log_name + ".log");
}

void ArmSystem::stopController(int sig) {
  controller_->signal(sig);
  controller_->wait(std::chrono::seconds(10));
}

bool ArmSystem::waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    listener_->spinOnce(10);
  }
  return true;
}

bool ArmSystem::waitTicks(int64_t ticks) {
  if (!waitFor([&] { return listener_->hasState(); })) return false;
  const int64_t until = listener_->state().seq + ticks;
  return waitFor([&] { return listener_->state().seq >= until; });
}

template <class Message>
int64_t ArmSystem::sendUntilAcknowledged(const std::string& channel, Message& target) {
  constexpr int kSends = 100;
  constexpr std::chrono::milliseconds kResendInterval{300};
  Publisher<Message> publisher(*bus_, channel);
  target.utime = wallUtime();
  const int64_t id = target.utime;
  const auto acknowledged = [&] {
    return listener_->hasStatus() && (listener_->status().target_utime == id || listener_->status().last_rejected_utime == id);
  };
  for (int sent = 0; sent < kSends && !acknowledged(); ++sent) {
    if (!publisher.publish(target)) {
      throw std::runtime_error("sending target " + std::to_string(id) + " on " + channel +
                               " failed: the bus refused to publish it\n" + diagnostics());
    }
    waitFor(acknowledged, kResendInterval);
  }
  if (!acknowledged()) {
    throw std::runtime_error("target " + std::to_string(id) + " on " + channel + " was never acknowledged: no " +
                             channels_.controller_status + " named it after " + std::to_string(kSends) +
                             " sends, " + std::to_string(kSends * kResendInterval.count() / 1000) + " s\n" +
                             diagnostics());
  }
  return id;
}

int64_t ArmSystem::sendPoseTarget(double x, double y, double alpha, int8_t elbow) {
  arm::pose_target_t target;
  target.x = x;
  target.y = y;
  target.alpha = alpha;
  target.elbow = elbow;
  return sendUntilAcknowledged(channels_.pose_target, target);
}

int64_t ArmSystem::sendJointTarget(const std::vector<double>& q) {
  arm::joint_target_t target;
  target.num_joints = static_cast<int32_t>(q.size());
  target.position = q;
  return sendUntilAcknowledged(channels_.joint_target, target);
}

int64_t ArmSystem::sendExcitation(arm::excitation_t excitation) {
  return sendUntilAcknowledged(channels_.excitation, excitation);
}

bool ArmSystem::targetSettled(int64_t id) const {
  if (!listener_->hasStatus()) return false;
  const auto& s = listener_->status();
  return (s.target_utime == id && s.mode == "holding") || s.last_rejected_utime == id;
}

bool ArmSystem::reachedJointTarget(const std::vector<double>& q) {
  const int64_t id = sendJointTarget(q);
  if (!waitFor([&] { return targetSettled(id); })) return false;
  const auto& s = listener_->status();
  return s.mode == "holding" && s.target_utime == id;
}

void ArmSystem::publishRaw(const std::string& channel, const std::vector<uint8_t>& bytes) {
  bus_->publish(channel, bytes.data(), bytes.size());
}

std::string ArmSystem::diagnostics() {
  std::string text;
  if (plant_) text += "--- plant log ---\n" + plant_->log();
  if (controller_) text += "--- controller log ---\n" + controller_->log();
  return text;
}

}  // namespace arm::test
