#pragma once
// The arm the plant simulates: the [dynamics] model, and what makes a real arm differ from its model
// ([plant] deviations): a payload, actuation delay, encoder resolution and measurement noise. Its actuators close a
// command's drive-side impedance at every integrator substep, on the true state, as a drive does at its own rate.
// Time is counted in ticks; tick k spans [k T, (k + 1) T]. Pure logic: no I/O, no allocation after construction.
#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "arm_config/config.hpp"
#include "arm_math/actuator_command.hpp"
#include "arm_math/dynamics_model.hpp"
#include "wall_obstacle.hpp"

namespace arm {

// What the simulated arm is made of: the model, how the arm differs from it, and where it starts.
struct SimulatedArmConfig {
  double period_s = 1e-3;
  DynamicsConfig dynamics;
  PlantDeviations deviations;
  JointVector initial_position_rad = JointVector::Zero();
  JointVector torque_limit_Nm = JointVector::Constant(20.0);  // what the actuators can give, impedance included
  ArmGeometry geometry;          // where the tool point is, for the obstacle
  WallObstacleConfig obstacle;   // off unless enabled
};

inline SimulatedArmConfig simulatedArmConfig(const SystemConfig& config) {
  return {config.loop.period_s(), config.dynamics, config.plant.deviations, config.plant.initial_position_rad,
          config.plant.torque_limit_Nm, config.geometry, config.plant.obstacle};
}

class SimulatedArm {
 public:
  // Throws ConfigError when the deviations do not fit the loop (a delay longer than the queue holds).
  explicit SimulatedArm(const SimulatedArmConfig& config);

  const char* modelName() const { return model_->name(); }
  // The model and its deviations in words, for the start-up log: "rigid_body, actuation delay 1000 us, ...".
  std::string describe() const;
  const DynamicsModel& model() const { return *model_; }

  // A command answering the state of tick `answered_tick`. It acts from answered_tick T + delay,
  // but never before the tick now being simulated (a command that came late acts late).
  void command(const ActuatorCommand& command, int64_t answered_tick);
  void command(const JointVector& torque_Nm, int64_t answered_tick) {
    command(ActuatorCommand::pureTorque(torque_Nm), answered_tick);
  }
  // No command in force from now on (a timeout, a conflict): zero torque, nothing pending.
  void release();
  // One tick under the torques in force; a command that takes effect inside the tick acts for its part of it.
  void step();
  // One tick held by the brakes: the arm does not move and gets no torque; pending commands are dropped.
  void brake();

  int64_t tick() const { return tick_; }
  const JointState& truth() const { return truth_; }
  const JointState& measured() const { return measured_; }   // what the encoders and the drives report
  // The actuators' torque now, at the end of the last tick: the command in force, its impedance at the true state.
  JointVector appliedTorque() const { return effort(active_, truth_); }
  // What a torque sensor reads over the last tick: the actuators' torque as the model integrated it, averaged over
  // the tick (a command that takes effect at its end is not in it). The state's torque field; the momentum observer's
  // input for the tick.
  const JointVector& measuredTorque() const { return measured_torque_; }
  // The obstacle's push at the end of the last tick (nothing without one): not part of appliedTorque().
  const WallContact& contact() const { return contact_; }

 private:
  struct Pending {
    int64_t effective_ns = 0;
    ActuatorCommand command;
  };
  JointVector effort(const ActuatorCommand& command, const JointState& state) const;
  // The torque over [from_ns, to_ns] from the state at its start, averaged over the commands that take effect
  // inside it.
  JointVector torqueOver(int64_t from_ns, int64_t to_ns);
  void promoteUpTo(int64_t now_ns);
  JointVector withPush(const JointVector& actuators_Nm) const;  // plus the obstacle's torque, if there is one
  void measure();

  static constexpr size_t kQueueCapacity = 64;

  std::unique_ptr<DynamicsModel> model_;
  WallObstacle obstacle_;
  WallContact contact_;
  PlantDeviations deviations_;
  int64_t period_ns_;
  int64_t delay_ns_;
  double encoder_step_rad_ = 0.0;  // 0: exact
  JointVector torque_limit_Nm_;

  int64_t tick_ = 0;
  JointState truth_;
  JointState measured_;
  ActuatorCommand active_;
  JointVector measured_torque_ = JointVector::Zero();
  std::array<Pending, kQueueCapacity> queue_{};
  size_t queue_head_ = 0;
  size_t queue_size_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace arm
