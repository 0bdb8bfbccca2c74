#pragma once
// Supervision in the controller, every tick (DESIGN.md "Around the control law"): each reflex is named, trips at a
// threshold from the config and reports its joint, value and threshold. The first one latches, moteus errc style,
// until reset(). The value is the measured quantity and the threshold the bound it crossed, on the same side
// (a negative velocity reports the negative limit). The text is made where it is shown: reflexName().
// update() allocates nothing and throws nothing; set-up errors throw std::invalid_argument.
#include <array>
#include <cstdint>
#include <optional>

#include "arm_math/joint_limits.hpp"
#include "arm_math/momentum_observer.hpp"
#include "arm_safety/loop_delay_monitor.hpp"
#include "oscillation_detector.hpp"

namespace arm {

// Checked in this order on a tick; the first that trips is the one reported.
enum class Reflex { None, FollowingError, JointVelocity, JointLimit, TorqueSaturation, Oscillation, LoopDelay, Collision };
// "none", "following_error", "joint_velocity", "joint_limit", "torque_saturation", "oscillation", "loop_delay",
// "collision".
const char* reflexName(Reflex reflex);

// What the supervisor sees on a tick, all of it explicit.
struct ReflexInput {
  JointVector position_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
  // A reference is followed (moving or holding): following_error is checked, and the oscillation watches the
  // velocity error w - w_ref rather than w. A law without feed-forward gives w_ref = 0.
  bool has_reference = false;
  JointVector reference_position_rad = JointVector::Zero();
  JointVector reference_velocity_rad_s = JointVector::Zero();
  // The torque that acted over the tick up to this state (the momentum observer's input), and its limit.
  JointVector applied_torque_Nm = JointVector::Zero();
  JointVector torque_limit_Nm = JointVector::Constant(20.0);
  int64_t state_seq = 0;
  // The plant or bridge applies the controller's commands (the state's command_seq >= 0). When it does not (its
  // brakes hold the arm, or the drives are disarmed) the torque on the arm is not the applied one and the loop is not
  // this controller's: the observer starts again at the next actuated state, and nothing but the collision is checked.
  bool actuated = true;
  // The loop's delay in ticks as the controller measures it for this state; negative when unknown.
  int loop_delay_ticks = -1;
  // The plant or bridge holds the arm on its own loop_delay evidence (the state's reflex_hold): loop_delay trips here
  // too, so that no move goes on when it lets go.
  bool peer_hold = false;
};

struct ReflexResult {
  Reflex reflex = Reflex::None;  // the latched reflex, or None
  int joint = 0;                 // 1..3; 0 when none, or when the reflex is not a joint's (loop_delay)
  double value = 0.0;            // in the reflex's unit: rad, rad/s, N m, or states for loop_delay
  double threshold = 0.0;
  // Every tick, latched or not: some |external torque| is above its contact (lower) threshold, and the estimate.
  bool contact = false;
  JointVector external_torque_Nm = JointVector::Zero();
  // A collision found within collision_precedence_s of another reflex is that reflex's cause, and takes its place:
  // the reflex that tripped first, and its joint (1..3, 0), are kept here. None otherwise.
  Reflex preceded_by = Reflex::None;
  int preceded_by_joint = 0;
  // loop_delay tripped on the plant's or bridge's own evidence (ReflexInput::peer_hold), not on this controller's
  // count: value and threshold are then 0, and the status gives no unit (the count is in the plant's or bridge's).
  bool by_peer = false;

  bool tripped() const { return reflex != Reflex::None; }
};

class ReflexSupervisor {
 public:
  struct Config {
    double period_s = 0.001;
    // following_error: |q - q_ref| beyond the limit for longer than the time.
    JointVector following_error_limit_rad = JointVector::Constant(0.2);
    double following_error_time_s = 0.1;
    // joint_velocity: |w| beyond limits.velocity_max_rad_s (arm.joint_velocity_limit_rad_s). joint_limit: q past
    // [min_rad, max_rad] by more than the margin.
    JointLimits limits;
    JointVector joint_limit_margin_rad = JointVector::Constant(0.05);
    // torque_saturation: |applied| at or above this fraction of the torque limit for longer than the time.
    double torque_saturation_fraction = 0.99;
    double torque_saturation_time_s = 0.5;
    OscillationConfig oscillation;
    LoopDelayConfig loop_delay;
    // collision: the momentum observer's estimate beyond the lower threshold flags contact; beyond the upper one
    // it trips (libfranka's pair). The defaults suit the lecture's 20 N m actuators; an arm sets its own, above
    // what its model's error leaves (an unknown 0.1 kg at the physical arm's tip: up to 1.05, 0.53, 0.06 N m).
    MomentumObserverConfig observer;  // its period_s is taken from period_s above
    JointVector contact_threshold_Nm = JointVector::Constant(2.0);
    JointVector collision_threshold_Nm = JointVector::Constant(5.0);
    // The observer lags a contact by about 1 / K; what a hard contact does meanwhile (a light link whipping past its
    // velocity limit, a torque saturating) trips first. A collision found this soon after is named instead.
    double collision_precedence_s = 0.04;
  };

  // `model` is the controller's model of the arm, for the momentum observer; without one (nullptr) the collision
  // reflex is off and the estimate stays zero. The model must outlive the supervisor.
  ReflexSupervisor(const Config& config, const DynamicsModel* model);

  const ReflexResult& update(const ReflexInput& input) noexcept;
  // Clears the latch and every count; the observer starts again at the next state.
  void reset() noexcept;

  const ReflexResult& result() const noexcept { return result_; }
  bool tripped() const noexcept { return result_.tripped(); }
  const Config& config() const noexcept { return config_; }

 private:
  // Per joint: how many ticks in a row a condition has held.
  struct Persistence {
    std::array<int64_t, kNumJoints> ticks{};
    // Counts joint i on (or clears it); true when it has now held for more than `limit` ticks.
    bool hold(int i, bool on, int64_t limit) noexcept;
  };
  void trip(Reflex reflex, int joint_index, double value, double threshold) noexcept;
  void checkCollision() noexcept;
  void check(const ReflexInput& input) noexcept;
  void observe(const ReflexInput& input) noexcept;

  Config config_;
  int64_t following_error_ticks_;
  int64_t torque_saturation_ticks_;
  int64_t precedence_ticks_;
  int64_t ticks_since_trip_ = 0;
  std::optional<MomentumObserver> observer_;  // none without a model
  OscillationDetector oscillation_;
  LoopDelayMonitor loop_delay_;
  Persistence following_error_;
  Persistence torque_saturation_;
  bool has_state_ = false;
  bool was_actuated_ = false;  // the state before was actuated: the torque over the tick was the applied one
  ReflexResult result_;
};

}  // namespace arm
