#include "in_process_arm.hpp"

#include <arm/joint_target_t.hpp>
#include <arm/motion_command_t.hpp>

#include <algorithm>
#include <cmath>

#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/status_checks.hpp"

namespace arm::test {
namespace {

constexpr const char* kPlant = "plant";
constexpr const char* kObserver = "observer";
constexpr const char* kIntruder = "intruder";

template <class Message>
bool decodeInto(Message& m, const uint8_t* data, size_t size) {
  return decodeChecked(m, data, size);
}

}  // namespace

InProcessArm::InProcessArm(bool lockstep, const std::string& toml)
    : config_(parseConfig(toml, "in_process_arm.toml")),
      channels_(Channels::withPrefix(config_.lcm.channel_prefix)),
      lockstep_(lockstep),
      period_ns_(static_cast<int64_t>(std::llround(config_.loop.period_s() * 1e9))) {
  PlantOptions options;
  options.lockstep = lockstep;
  plant_ = std::make_unique<PlantNode>(config_, options, network_.bus(kPlant), clock_);
  network_.onReady(kPlant, [this] { plant_->handleLcm(now()); });
  network_.link(kPlant, kObserver, channels_.state);
  network_.link(kPlant, kObserver, channels_.plant_status);
  network_.link(kIntruder, kPlant, channels_.command);
  watch();
  plant_->start(now());
  network_.pump();
}

InProcessArm::~InProcessArm() {
  for (auto& c : controllers_) c.reset();
  plant_.reset();
}

void InProcessArm::watch() {
  LcmBus& bus = network_.bus(kObserver);
  bus.subscribe(channels_.state, [this](const uint8_t* d, size_t n, int64_t) {
    Observed::State s;
    if (!decodeInto(s.state, d, n)) return;
    s.plant_link = seen_.has_plant_status ? seen_.plant.command_link : "";
    seen_.states.push_back(std::move(s));
  }, LcmBus::Delivery::Each);
  bus.subscribe(channels_.command, [this](const uint8_t* d, size_t n, int64_t) {
    arm::joint_command_t c;
    if (decodeInto(c, d, n)) seen_.commands.push_back(c);
  }, LcmBus::Delivery::Each);
  bus.subscribe(channels_.controller_status, [this](const uint8_t* d, size_t n, int64_t) {
    seen_.has_status = decodeInto(seen_.status, d, n) || seen_.has_status;
    if (seen_.has_status && (seen_.motion_acks.empty() || seen_.motion_acks.back() != seen_.status.motion_utime)) {
      seen_.motion_acks.push_back(seen_.status.motion_utime);
    }
  }, LcmBus::Delivery::Each);
  bus.subscribe(channels_.plant_status, [this](const uint8_t* d, size_t n, int64_t) {
    seen_.has_plant_status = decodeInto(seen_.plant, d, n) || seen_.has_plant_status;
  }, LcmBus::Delivery::Each);
}

void InProcessArm::linkController(int slot) {
  if (linked_[slot]) return;
  linked_[slot] = true;
  const std::string name = controllerName(slot);
  network_.link(kPlant, name, channels_.state);
  network_.link(name, kPlant, channels_.command);
  network_.link(name, kObserver, channels_.command);
  network_.link(name, kObserver, channels_.controller_status);
  network_.link(kObserver, name, channels_.pose_target);
  network_.link(kObserver, name, channels_.joint_target);
  network_.link(kObserver, name, channels_.motion);
  network_.link(kObserver, name, channels_.program);
  network_.link(kObserver, name, channels_.excitation);
  network_.link(kIntruder, name, channels_.state);
  network_.link(kIntruder, name, channels_.pose_target);
  network_.link(kIntruder, name, channels_.joint_target);
  network_.link(kIntruder, name, channels_.motion);
  network_.link(kIntruder, name, channels_.program);
  network_.link(kIntruder, name, channels_.excitation);
}

void InProcessArm::startController(int slot) {
  const std::string name = controllerName(slot);
  linkController(slot);
  LcmBus& bus = network_.restart(name);
  auto& controller = controllers_[slot];
  controller = std::make_unique<ControllerNode>(config_, bus, clock_);
  controller_stopped_[slot] = false;
  network_.setStopped(name, false);
  network_.onReady(name, [this, slot] { controllers_[slot]->handleLcm(now()); });
}

void InProcessArm::killController(int slot) {
  controllers_[slot].reset();
  network_.onReady(controllerName(slot), nullptr);
  network_.setStopped(controllerName(slot), true);  // nobody reads its LCM until it is started again
}

void InProcessArm::setControllerStopped(bool stopped, int slot) {
  controller_stopped_[slot] = stopped;
  network_.setStopped(controllerName(slot), stopped);
}

void InProcessArm::setPlantStopped(bool stopped) {
  plant_stopped_ = stopped;
  network_.setStopped(kPlant, stopped);
}

void InProcessArm::tick() {
  clock_.advance(period_ns_);
  const int64_t t = now();
  for (int slot = 0; slot < kMaxControllers; ++slot) {
    // The controller's loop checks its states' freshness before it takes the waiting ones in.
    if (controllers_[slot] && !controller_stopped_[slot]) controllers_[slot]->checkStateFresh(t);
  }
  const int64_t seq_before = plant_->seq();
  if (!plant_stopped_) plant_->onTick(1, t);
  ++ticks_;
  const auto due = [&](double rate_hz) {
    return ticks_ % std::max<int64_t>(1, std::llround(1.0 / (rate_hz * config_.loop.period_s()))) == 0;
  };
  if (!plant_stopped_ && due(config_.plant.status_rate_hz)) plant_->publishStatus(t);
  for (int slot = 0; slot < kMaxControllers; ++slot) {
    if (controllers_[slot] && !controller_stopped_[slot] && due(config_.controller.status_rate_hz)) {
      controllers_[slot]->publishStatus(t);
    }
  }
  // In lockstep the plant steps inside its command handler: one step per tick keeps simulated time with ours.
  if (lockstep_) {
    network_.pump([&] { return plant_->seq() > seq_before; });
  } else {
    network_.pump();
  }
}

bool InProcessArm::tickUntil(const std::function<bool()>& done, int max_ticks) {
  for (int i = 0; i < max_ticks; ++i) {
    tick();
    if (done()) return true;
  }
  return false;
}

void InProcessArm::ticks(int n) {
  for (int i = 0; i < n; ++i) tick();
}

int64_t InProcessArm::sendJointTarget(const JointVector& q) {
  arm::joint_target_t t;
  t.utime = ++target_utime_;
  t.num_joints = kNumJoints;
  t.position.assign(q.data(), q.data() + kNumJoints);
  std::vector<uint8_t> bytes(static_cast<size_t>(t.getEncodedSize()));
  t.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  network_.bus(kObserver).publish(channels_.joint_target, bytes.data(), bytes.size());
  return t.utime;
}

int64_t InProcessArm::sendMotion(int8_t action, double speed, int64_t utime) {
  arm::motion_command_t m;
  m.utime = utime > 0 ? utime : ++target_utime_;
  m.action = action;
  m.speed = speed;
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  network_.bus(kObserver).publish(channels_.motion, bytes.data(), bytes.size());
  return m.utime;
}

int64_t InProcessArm::sendProgram(arm::program_t program) {
  program.utime = ++target_utime_;
  std::vector<uint8_t> bytes(static_cast<size_t>(program.getEncodedSize()));
  program.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  network_.bus(kObserver).publish(channels_.program, bytes.data(), bytes.size());
  return program.utime;
}

int64_t InProcessArm::sendExcitation(arm::excitation_t excitation) {
  excitation.utime = ++target_utime_;
  std::vector<uint8_t> bytes(static_cast<size_t>(excitation.getEncodedSize()));
  excitation.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  network_.bus(kObserver).publish(channels_.excitation, bytes.data(), bytes.size());
  return excitation.utime;
}

void InProcessArm::publishAsIntruder(const std::string& channel, const std::vector<uint8_t>& bytes) {
  network_.bus(kIntruder).publish(channel, bytes.data(), bytes.size());
}

bool InProcessArm::targetSettled(int64_t id) const {
  if (!seen_.has_status) return false;
  const auto& s = seen_.status;
  return (s.target_utime == id && s.mode == "holding") || s.last_rejected_utime == id;
}

void InProcessArm::clearRecording() {
  seen_.states.clear();
  seen_.commands.clear();
}

}  // namespace arm::test
