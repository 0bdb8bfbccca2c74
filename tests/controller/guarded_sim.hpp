#pragma once
// The controller's whole tick under its reflexes (ReflexGuard::tick, as arm-controller runs it) closed in-process
// over the plant's SimulatedArm, with the state stream made as the plant makes it: seq, the command taken (the
// state's command_seq), the actuators' torque. The host can answer late: with host_delay_ticks the controller
// answers the state that many ticks old (a controller starved of CPU), which the loop_delay reflex measures. Until
// the first command the brakes hold the arm, as the plant's do.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>

#include "fallback_check.hpp"
#include "motion_controller.hpp"
#include "reflex_guard.hpp"
#include "simulated_arm.hpp"

namespace arm {

struct GuardedSimOptions {
  JointVector q0 = JointVector::Zero();
  int host_delay_ticks = 0;
  WallObstacleConfig wall;
  ReflexSettings reflexes;
};

class GuardedSim {
 public:
  GuardedSim(const SystemConfig& plant, const SystemConfig& controller, const GuardedSimOptions& options)
      : period_s_(controller.loop.period_s()),
        host_delay_(options.host_delay_ticks),
        arm_(armConfig(plant, options)),
        controller_(motionControllerConfig(controller)),
        guard_(options.reflexes, motionControllerConfig(controller), toleratedDelayTicks(controller)) {}

  void step() {
    const int64_t k = arm_.tick();
    ObservedState& now = states_[static_cast<size_t>(k % kStates)];
    now.position_rad = arm_.measured().position_rad;
    now.velocity_rad_s = arm_.measured().velocity_rad_s;
    now.torque_Nm = arm_.measuredTorque();
    now.seq = k;
    now.command_seq = taken_command_seq_;
    now.utime = k * static_cast<int64_t>(period_s_ * 1e6);
    if (k >= host_delay_) {
      const ObservedState& answered = states_[static_cast<size_t>((k - host_delay_) % kStates)];
      const ReflexGuard::Event event =
          guard_.tick(controller_, answered, true, static_cast<double>(answered.seq) * period_s_);
      if (event == ReflexGuard::Event::Tripped || event == ReflexGuard::Event::Superseded) trip_s_ = time();
      arm_.command(guard_.command(controller_), answered.seq);
      guard_.sent(command_seq_, answered.seq);
      taken_command_seq_ = command_seq_++;
    }
    if (taken_command_seq_ < 0) {
      arm_.brake();  // as the plant does until the first command comes
    } else {
      arm_.step();
    }
    max_speed_ = max_speed_.cwiseMax(arm_.truth().velocity_rad_s.cwiseAbs());
    max_force_N_ = std::max(max_force_N_, arm_.contact().force_N);
    if (observer_) observer_();
  }
  // Called after every tick; for checks along the way.
  void observe(std::function<void()> observer) { observer_ = std::move(observer); }
  void run(double seconds) {
    const auto n = static_cast<long>(seconds / period_s_ + 0.5);
    for (long i = 0; i < n; ++i) step();
  }
  // Steps until `done` or `max_seconds`; returns whether it was done.
  template <class Done>
  bool runUntil(double max_seconds, Done done) {
    const double end = time() + max_seconds;
    while (time() < end) {
      step();
      if (done()) return true;
    }
    return false;
  }

  double time() const { return static_cast<double>(arm_.tick()) * period_s_; }
  MotionController& controller() { return controller_; }
  ReflexGuard& guard() { return guard_; }
  const SimulatedArm& arm() const { return arm_; }
  double forceN() const { return arm_.contact().force_N; }
  double speed() const { return arm_.truth().velocity_rad_s.cwiseAbs().maxCoeff(); }
  // The fastest each joint went, and the largest push of the wall, over the whole run (true state).
  const JointVector& maxSpeed() const { return max_speed_; }
  double maxForceN() const { return max_force_N_; }
  // When the reflex now latched tripped (or superseded the one before); negative if none did.
  double tripTime() const { return trip_s_; }
  void resetPeaks() {
    max_speed_.setZero();
    max_force_N_ = 0.0;
  }

 private:
  static SimulatedArmConfig armConfig(SystemConfig plant, const GuardedSimOptions& options) {
    plant.plant.initial_position_rad = options.q0;
    SimulatedArmConfig c = simulatedArmConfig(plant);
    c.obstacle = options.wall;
    return c;
  }

  static constexpr int64_t kStates = 64;

  double period_s_;
  int host_delay_;
  SimulatedArm arm_;
  MotionController controller_;
  ReflexGuard guard_;
  std::array<ObservedState, kStates> states_{};
  int64_t command_seq_ = 0;
  int64_t taken_command_seq_ = -1;
  JointVector max_speed_ = JointVector::Zero();
  double max_force_N_ = 0.0;
  double trip_s_ = -1.0;
  std::function<void()> observer_;
};

}  // namespace arm
