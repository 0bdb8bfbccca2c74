#pragma once
// MotionController closed over the simulated arm in-process (the plant's own SimulatedArm: the configured
// model, with the plant's delay, encoder, noise and payload), one tick per period of simulated time.
#include <gtest/gtest.h>

#include <functional>

#include "motion_controller.hpp"
#include "simulated_arm.hpp"

namespace arm {

// The plant and the controller, one tick per millisecond of simulated time.
class Sim {
 public:
  explicit Sim(const SystemConfig& config, const JointVector& q0 = JointVector::Zero())
      : Sim(config, config, q0) {}
  // The arm as `plant` describes it, driven by a controller whose config (and model of the arm) is `controller`.
  Sim(const SystemConfig& plant, const SystemConfig& controller, const JointVector& q0)
      : config_(controller), arm_(simulatedArmConfig(withStart(plant, q0))), controller_(motionControllerConfig(controller)) {}

  // A new controller process takes over the running arm (a restart): it starts from this state.
  void restartController() { controller_ = MotionController(motionControllerConfig(config_)); }
  // The plant stops following the controller (timed out, braked, or a bridge not armed) or follows again.
  void setFollowed(bool followed) { followed_ = followed; }
  const JointVector& applied() const { return applied_; }

  void step() {
    const JointState& measured = arm_.measured();
    controller_.prepare(measured.position_rad, followed_);  // as the node does, before the tick
    const JointVector torque =
        controller_.update(measured.position_rad, measured.velocity_rad_s, applied_, followed_, time());
    last_command_ = torque;
    if (!followed_) {
      arm_.release();  // nothing applies the command: the arm gets no torque
    } else {
      EXPECT_EQ(torque, controller_.torque());
      max_abs_torque_ = max_abs_torque_.cwiseMax(torque.cwiseAbs());
      arm_.command(torque, arm_.tick());
    }
    arm_.step();
    applied_ = arm_.appliedTorque();
    ++ticks_;
    if (observer_) observer_();
  }

  void run(double seconds) {
    const long n = std::lround(seconds / config_.loop.period_s());
    for (long i = 0; i < n; ++i) step();
  }

  // Steps until the controller holds; returns the simulated seconds it took, or a negative value.
  double runUntilHolding(double max_seconds) {
    const double start = time();
    while (time() - start < max_seconds) {
      step();
      if (controller_.mode() == ControllerMode::Holding) return time() - start;
    }
    return -1.0;
  }

  double time() const { return static_cast<double>(ticks_) * config_.loop.period_s(); }
  const JointVector& q() const { return arm_.truth().position_rad; }
  const JointVector& w() const { return arm_.truth().velocity_rad_s; }
  Pose2d pose() const { return forwardKinematics(config_.geometry, q()); }
  MotionController& controller() { return controller_; }
  const JointVector& maxAbsTorque() const { return max_abs_torque_; }
  const JointVector& lastCommand() const { return last_command_; }
  // Called after every tick; for checks along the way.
  void observe(std::function<void()> observer) { observer_ = std::move(observer); }

 private:
  static SystemConfig withStart(SystemConfig config, const JointVector& q0) {
    config.plant.initial_position_rad = q0;
    return config;
  }

  SystemConfig config_;
  SimulatedArm arm_;
  MotionController controller_;
  long ticks_ = 0;
  JointVector max_abs_torque_ = JointVector::Zero();
  JointVector applied_ = JointVector::Zero();  // what the model got last tick: the state's torque field
  JointVector last_command_ = JointVector::Zero();
  bool followed_ = true;
  std::function<void()> observer_;
};

}  // namespace arm
