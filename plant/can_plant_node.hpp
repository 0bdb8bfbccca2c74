#pragma once
// arm-plant --can IFACE: the same simulated arm, but its drivers are emulated on CAN, as ODrive axes or as
// MIT-mode drives (can.protocol); arm-bridge talks to them as to the real arm. ARM_PLANT_STATUS still goes out
// on LCM.
#include <arm/plant_status_t.hpp>

#include "arm_can/can_bus.hpp"
#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/latency_histogram.hpp"
#include "arm_loop/loop_clock.hpp"
#include <memory>

#include "emulated_drives.hpp"
#include "simulated_arm.hpp"

namespace arm {

struct CanPlantOptions {
  bool lockstep = false;           // step once per round of torques from the bridge (deterministic)
  int silence_joint = -1;          // test aid: this joint's driver goes silent...
  double silence_after_s = 0.0;    // ...this long after start
};

class CanPlantNode {
 public:
  CanPlantNode(const SystemConfig& config, const CanPlantOptions& options, LcmBus& bus, can::CanBus& can,
               const ClockSource& clock);
  int run(int stop_fd);

  // The loop's steps, public so that tests drive them with their own clock and a fake bus.
  void start(int64_t now_ns);
  void receiveFrames(int64_t now_ns);
  void onTick(uint64_t expirations, int64_t now_ns);
  void publishStatus(int64_t now_ns);
  const SimulatedArm& arm() const { return arm_; }
  const EmulatedDrives& drives() const { return *drives_; }

 private:
  void step(int64_t now_ns);
  void sendHeartbeatsWhenDue(int64_t now_ns);

  SystemConfig config_;
  CanPlantOptions options_;
  Channels channels_;
  LcmBus& bus_;
  can::CanBus& can_;
  LoopClock clock_;
  SimulatedArm arm_;
  std::unique_ptr<EmulatedDrives> drives_;
  Publisher<arm::plant_status_t> status_publisher_;
  arm::plant_status_t status_msg_;

  int64_t period_ns_;  // a step's simulated time
  int64_t ticks_ = 0;
  int64_t overruns_ = 0;
  int64_t start_ns_ = 0;
  double encoder_credit_ = 0.0;  // encoder frames are due when this reaches 1
  int64_t next_heartbeat_ns_ = 0;
  int64_t last_estimates_ns_ = 0;
  LatencyHistogram tick_jitter_;
};

}  // namespace arm
