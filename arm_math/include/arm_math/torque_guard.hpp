#pragma once
// The last line before the motors: a torque that would push a joint further past its angle or velocity
// limit, or beyond the actuator's torque limit, is cut. The controller, the plant and the bridge all apply it.
#include "arm_math/actuator_command.hpp"
#include "arm_math/joint_limits.hpp"

namespace arm {

enum class LimitPolicy { Clamp, Refuse };  // cut the offending joint's torque, or refuse the whole command

struct GuardedTorque {
  JointVector torque_Nm = JointVector::Zero();
  bool clamped = false;  // some |torque| was beyond the torque limit
  bool limited = false;  // some torque pushed past an angle or velocity limit
  bool refused = false;  // the policy is Refuse and the command broke a limit: every torque is 0
};

// A positive torque speeds a joint up in the positive sense (the lecture's code), so it is cut when the
// joint is at or beyond its upper angle limit or at +velocity_max; a negative one mirrors that.
GuardedTorque guardTorque(const JointVector& requested_Nm, const JointVector& torque_limit_Nm, const JointLimits& limits,
                          const JointVector& q, const JointVector& w, LimitPolicy policy);

struct GuardedCommand {
  ActuatorCommand command;
  bool clamped = false;
  bool limited = false;
  bool refused = false;
};

// The same guard for a command that may carry drive-side impedance. Its feed-forward is clamped to the limit and
// each reference angle into the joint's limits; what it asks for now is then its effort at (q, w). A joint whose
// effort is beyond the torque limit gets its stiffness and damping scaled down until the effort is the limit; one
// whose effort would push past an angle or velocity limit gets zero torque, its impedance dropped for this tick. A
// pure-torque command comes out exactly as guardTorque() gives it.
GuardedCommand guardCommand(const ActuatorCommand& requested, const JointVector& torque_limit_Nm,
                            const JointLimits& limits, const JointVector& q, const JointVector& w, LimitPolicy policy);

}  // namespace arm
