#pragma once
// arm-plant: the simulated arm. Publishes ARM_STATE at a fixed rate on absolute deadlines and applies
// the latest ARM_COMMAND that the command gate lets through. With lockstep it advances one tick only when
// the command answering the last state has arrived, which makes closed-loop runs deterministic. Free-running, its
// brakes hold the arm while the commands answer states older than the loop was proven for (LoopWatch).
#include <arm/joint_command_t.hpp>
#include <arm/joint_state_t.hpp>
#include <arm/plant_status_t.hpp>

#include "arm_config/config.hpp"
#include "arm_lcm/channels.hpp"
#include "arm_lcm/drop_reporter.hpp"
#include "arm_lcm/lcm_bus.hpp"
#include "arm_loop/loop_clock.hpp"
#include "arm_loop/round_trip_meter.hpp"
#include "arm_safety/command_gate.hpp"
#include "arm_safety/loop_watch.hpp"
#include "simulated_arm.hpp"

namespace arm {

struct PlantOptions {
  bool lockstep = false;
};

class PlantNode {
 public:
  PlantNode(const SystemConfig& config, const PlantOptions& options, LcmBus& bus, const ClockSource& clock);

  // Runs until SIGINT or SIGTERM arrives on stop_fd. Returns the exit status.
  int run(int stop_fd);

  // The loop's steps, public so that tests drive them with their own clock.
  void start(int64_t now_ns);                       // the first state and status
  int handleLcm(int64_t now_ns, int max_messages = 256);  // the commands waiting, as of now_ns; how many it took in
  void onTick(uint64_t expirations, int64_t now_ns);
  void publishStatus(int64_t now_ns);
  const CommandGate& gate() const { return gate_; }
  int64_t seq() const { return seq_; }

 private:
  void onCommand(const uint8_t* data, size_t size);
  void onLinkChanged(int64_t now_ns);
  void step(int64_t command_seq);
  void holdStill();
  void publishState(int64_t now_ns);
  // What the status says of the command link, one text a link state, made once: a change of link on the tick
  // picks one and allocates nothing.
  enum class LinkNote { FirstCommand, Active, Timeout, Conflict, ConflictOver, LoopDelay, LoopOnTime, Count };
  // A free-running tick on the command in force, or held by the brakes while the loop cannot be trusted.
  void stepOrBrake(int64_t now_ns);
  static constexpr auto kLinkNotes = static_cast<size_t>(LinkNote::Count);
  void note(LinkNote note, int64_t now_ns);
  const std::string& text(LinkNote note) const { return link_notes_[static_cast<size_t>(note)]; }

  SystemConfig config_;
  PlantOptions options_;
  Channels channels_;
  LcmBus& bus_;
  LoopClock clock_;
  SimulatedArm arm_;
  Publisher<arm::joint_state_t> state_publisher_;
  Publisher<arm::plant_status_t> status_publisher_;
  CommandGate gate_;
  int64_t lcm_now_ns_ = 0;  // the loop's time while handleLcm() runs the handlers

  int64_t applied_command_seq_ = -1;  // the newest command taken into the actuators (it may act later: delay)
  int64_t seq_ = 0;                   // seq of the last published state
  int64_t start_utime_ = 0;           // utime at simulated t = 0
  int64_t last_publish_ns_ = 0;
  int64_t command_seq_ = -1;          // the newest command let through
  int64_t command_state_seq_ = -1;    // ...and the state it answers
  LoopWatch loop_watch_;

  arm::joint_state_t state_msg_;
  arm::joint_command_t command_msg_;
  arm::plant_status_t status_msg_;

  int64_t ticks_ = 0;
  int64_t overruns_ = 0;
  DropReporter drops_;
  std::array<std::string, kLinkNotes> link_notes_;
  LinkNote note_ = LinkNote::FirstCommand;
  RoundTripMeter round_trip_;
  LatencyHistogram tick_jitter_;
};

}  // namespace arm
