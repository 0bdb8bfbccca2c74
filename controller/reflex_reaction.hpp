#pragma once
// What the arm does once a reflex has tripped, until the operator recovers (DESIGN.md "React", IEC 60204-1's
// stop categories). Each reaction that replaces the main law gives the drives a damping that they close themselves
// on their own fresh state, so that no host delay reaches it; the host adds only the model's gravity at the measured
// position (fallback_check.hpp proves the loop that this delayed term closes stable for many ticks of delay).
//   Stop (following_error, torque_saturation): category 2, the main law brakes along the path and holds
//     (MotionController::stop); nothing here.
//   Hold (oscillation, loop_delay, joint_velocity, joint_limit): the fallback law. Damping and gravity until every
//     joint is at rest, then a weak drive-side position hold where it came to rest.
//   Float (collision): gravity and friction compensation with damping, as for hand guiding: the contact force falls
//     to what the damping gives, and a caught person can push the arm away by hand.
//   Retract (collision): back along the tool's own track by retract_m, on a compliant drive-side impedance, then a
//     hold there: the arm leaves the contact by itself, but pushes back (softly) against whoever holds it.
// Gains are per unit of the model's inertia on each joint, taken where the reaction starts. update() allocates
// nothing and throws nothing.
#include <array>
#include <cstdint>

#include "arm_math/actuator_command.hpp"
#include "arm_math/drive_hold.hpp"
#include "arm_math/dynamics_model.hpp"
#include "arm_math/kinematics.hpp"
#include "reflexes.hpp"

namespace arm {

enum class Reaction { None, Stop, Hold, Float, Retract };
const char* reactionName(Reaction reaction);  // "none", "stop", "hold", "float", "retract"

enum class CollisionReaction { Float, Retract };

struct ReactionConfig {
  CollisionReaction collision = CollisionReaction::Float;
  double damping_per_s = 40.0;         // drive damping D = M_ii x this: the arm's speed decays over 1 / this
  double hold_frequency_rad_s = 20.0;  // drive stiffness K = M_ii x this^2, for the hold and the retract
  double rest_velocity_rad_s = 0.05;   // at rest: every joint slower than this...
  double rest_time_s = 0.05;           // ...for this long
  double retract_m = 0.005;            // how far the tool goes back along its track
  double retract_time_s = 0.2;         // ...in this time
  double stop_timeout_s = 2.0;         // a category-2 stop not at rest by then is taken over by the hold
};

inline DriveHoldGains holdGains(const ReactionConfig& config) {
  return {config.damping_per_s, config.hold_frequency_rad_s};
}

// Which reaction a reflex calls for.
Reaction reactionFor(Reflex reflex, CollisionReaction collision);

class ReflexReaction {
 public:
  // The model (the controller's, for gravity, friction and inertia) must outlive the reaction. Throws
  // std::invalid_argument for gains or times that are not positive.
  ReflexReaction(const ReactionConfig& config, const DynamicsModel& model, const ArmGeometry& geometry,
                 double period_s);

  // Every tick that no reaction runs: where the arm is, for a retract's way back.
  void record(const JointVector& q) noexcept;
  // Starts `reaction` at the measured state.
  void start(Reaction reaction, const JointVector& q, const JointVector& w) noexcept;
  // One tick of the reaction at the measured state. Stop: the main law runs, and only the time and the rest are
  // watched (it becomes a Hold past stop_timeout_s). The others: the command for the actuators.
  void update(const JointVector& q, const JointVector& w) noexcept;
  void clear() noexcept;

  Reaction reaction() const noexcept { return reaction_; }
  // The reaction's command replaces the main law's (Hold, Float, Retract).
  bool overridesLaw() const noexcept { return reaction_ != Reaction::None && reaction_ != Reaction::Stop; }
  const ActuatorCommand& command() const noexcept { return command_; }
  // Every joint has been slower than rest_velocity_rad_s for rest_time_s.
  bool atRest() const noexcept { return rest_ticks_ > rest_limit_ticks_; }
  // A Stop that did not come to rest in time, and is a Hold now.
  bool escalated() const noexcept { return escalated_; }
  const ReactionConfig& config() const noexcept { return config_; }

 private:
  void setGains(const JointVector& q, bool stiff) noexcept;
  JointVector gravity(const JointVector& q) const noexcept { return model_->motionBias(q, JointVector::Zero()); }
  // The recorded position, latest first, whose tool point is retract_m from `q`'s (the oldest one if none is).
  JointVector wayBack(const JointVector& q) const noexcept;

  static constexpr int kTrackCapacity = 2048;

  ReactionConfig config_;
  const DynamicsModel* model_;
  ArmGeometry geometry_;
  double period_s_;
  int64_t rest_limit_ticks_;
  int64_t stop_limit_ticks_;
  int64_t retract_ticks_;

  Reaction reaction_ = Reaction::None;
  bool escalated_ = false;
  bool holding_ = false;  // Hold: at rest, the position hold is on
  int64_t ticks_ = 0;     // since the reaction started
  int64_t rest_ticks_ = 0;
  JointVector inertia_ = JointVector::Zero();  // M_ii where the reaction started
  JointVector retract_from_ = JointVector::Zero();
  JointVector retract_to_ = JointVector::Zero();
  ActuatorCommand command_;

  std::array<JointVector, kTrackCapacity> track_{};
  int track_head_ = 0;  // the next slot
  int track_size_ = 0;
};

}  // namespace arm
