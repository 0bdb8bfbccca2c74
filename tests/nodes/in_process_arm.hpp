#pragma once
// The plant and one or more controllers in this process, each on its own in-memory LCM, on a clock the test
// advances one period per tick. A tick is what the processes' loops do in one period: each controller's
// freshness check, the plant's tick, every message moved and handled, and the statuses at their rates. Nothing
// sleeps and nothing reads the machine's clock, so every run is the same, however busy the machine is.
// A killed controller is destroyed and made anew; a stopped node (SIGSTOP) neither ticks nor takes messages in.
#include <arm/controller_status_t.hpp>
#include <arm/excitation_t.hpp>
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>
#include <arm/program_t.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_loop/loop_clock.hpp"
#include "controller_node.hpp"
#include "node_network.hpp"
#include "plant_node.hpp"

namespace arm::test {

// What an onlooker on the network saw (lcm-spy, say): every state and command, and the newest statuses.
struct Observed {
  struct State {
    arm::joint_state_t state;
    std::string plant_link;  // the plant's command_link in its newest status before this state
  };
  std::vector<State> states;
  std::vector<arm::joint_command_t> commands;
  arm::controller_status_t status;
  std::vector<int64_t> motion_acks;  // every motion_utime the statuses named, in order, each once
  arm::plant_status_t plant;
  bool has_status = false;
  bool has_plant_status = false;
};

class InProcessArm {
 public:
  static constexpr int kMaxControllers = 2;

  InProcessArm(bool lockstep, const std::string& toml = "");
  ~InProcessArm();

  void tick();
  // Ticks until `done` (checked after each tick); false if it did not happen within max_ticks.
  bool tickUntil(const std::function<bool()>& done, int max_ticks = 20'000);
  void ticks(int n);

  void startController(int slot = 0);
  void killController(int slot = 0);
  void setControllerStopped(bool stopped, int slot = 0);
  void setPlantStopped(bool stopped);

  int64_t sendJointTarget(const JointVector& q);
  // An ARM_MOTION command (motion_command_t's action); its utime, the next of the test's own unless given.
  int64_t sendMotion(int8_t action, double speed = 0.0, int64_t utime = 0);
  // An ARM_PROGRAM, with the next of the test's utimes; returns it.
  int64_t sendProgram(arm::program_t program);
  // An ARM_EXCITATION, likewise.
  int64_t sendExcitation(arm::excitation_t excitation);
  // Bytes from a node of nobody's: a forger, or garbage.
  void publishAsIntruder(const std::string& channel, const std::vector<uint8_t>& bytes);
  // Holds once the target is reached and the arm holds it (or it was rejected).
  bool targetSettled(int64_t id) const;

  const Observed& seen() const { return seen_; }
  void clearRecording();
  const arm::joint_state_t& state() const { return seen_.states.back().state; }
  const arm::controller_status_t& status() const { return seen_.status; }
  const arm::plant_status_t& plantStatus() const { return seen_.plant; }
  PlantNode& plant() { return *plant_; }
  ControllerNode* controller(int slot = 0) { return controllers_[static_cast<size_t>(slot)].get(); }
  NodeNetwork& network() { return network_; }
  ManualClock& clock() { return clock_; }
  const SystemConfig& config() const { return config_; }
  const Channels& channels() const { return channels_; }
  int64_t now() const { return clock_.monotonicNs(); }

 private:
  static std::string controllerName(int slot) { return "controller" + std::to_string(slot); }
  void watch();
  void linkController(int slot);

  SystemConfig config_;
  Channels channels_;
  bool lockstep_;
  ManualClock clock_;
  NodeNetwork network_;
  std::unique_ptr<PlantNode> plant_;
  std::unique_ptr<ControllerNode> controllers_[kMaxControllers];
  bool linked_[kMaxControllers] = {false, false};
  bool controller_stopped_[kMaxControllers] = {false, false};
  bool plant_stopped_ = false;
  int64_t period_ns_;
  int64_t ticks_ = 0;
  int64_t target_utime_ = 1'000;
  Observed seen_;
};

}  // namespace arm::test
