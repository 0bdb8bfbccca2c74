#pragma once
// arm-plant: the simulated arm. Publishes ARM_STATE at a fixed rate on absolute deadlines and applies
// the latest ARM_COMMAND. With lockstep it advances one tick only when the command answering the last
// state has arrived, which makes closed-loop runs deterministic.
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>

#include "arm_runtime/channels.hpp"
#include "arm_runtime/command_session.hpp"
#include "arm_runtime/config.hpp"
#include "arm_runtime/lcm_bus.hpp"
#include "arm_runtime/drop_reporter.hpp"
#include "arm_runtime/round_trip_meter.hpp"
#include "command_link.hpp"
#include "simulated_arm.hpp"

namespace arm {

struct PlantOptions {
  bool lockstep = false;
};

class PlantNode {
 public:
  PlantNode(const SystemConfig& config, const PlantOptions& options, LcmBus& bus);

  // Runs until SIGINT or SIGTERM arrives on stop_fd. Returns the exit status.
  int run(int stop_fd);

  // The loop's steps, public so that tests drive them without the timer (commands come in through the bus).
  void onTick(uint64_t expirations);
  void publishStatus();

 private:
  void onCommand(const uint8_t* data, size_t size);
  void step(int64_t command_seq);
  void holdStill();
  void publishState();
  void setMessage(const std::string& message);
  void enterConflict(int64_t now_ns);
  void updateLink(int64_t now_ns);
  bool guard(const JointVector& requested);  // fills command_torque_; false when refused

  SystemConfig config_;
  PlantOptions options_;
  Channels channels_;
  LcmBus& bus_;
  SimulatedArm arm_;
  Publisher<arm::joint_state_t> state_publisher_;
  Publisher<arm::plant_status_t> status_publisher_;
  CommandLink link_;
  CommandSession session_;

  int64_t applied_command_seq_ = -1;  // the newest command taken into the actuators (it may act later: delay)
  int64_t seq_ = 0;                 // seq of the last published state
  int64_t start_utime_ = 0;         // wall time at simulated t = 0
  int64_t last_publish_ns_ = 0;

  // The newest valid command and the seq of the state it answers.
  JointVector command_torque_ = JointVector::Zero();
  int64_t command_seq_ = -1;
  int64_t command_state_seq_ = -1;
  bool command_pending_ = false;  // received, not yet applied

  arm::joint_state_t state_msg_;
  arm::joint_command_t command_msg_;
  arm::plant_status_t status_msg_;

  int64_t ticks_ = 0;
  int64_t overruns_ = 0;
  int64_t commands_received_ = 0;
  int64_t commands_stale_ = 0;
  int64_t commands_clamped_ = 0;
  int64_t commands_limited_ = 0;
  int64_t commands_refused_ = 0;
  DropReporter drops_;
  std::string message_;
  RoundTripMeter round_trip_;
  LatencyHistogram tick_jitter_;
};

}  // namespace arm
