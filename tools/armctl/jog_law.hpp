#pragma once
// armctl bridge jog: one joint moved slowly by a set angle under a small torque limit, every other joint held
// where it was. A PD in acceleration at the controller's configured bandwidths, through the configured model's
// inertia and with its gravity fed forward (computed torque without the integrator): a first move on a real arm,
// before its model has been checked, so the jogged joint may never push harder than the limit the operator gave
// (it sags instead).
#include "arm_math/dynamics_model.hpp"
#include "arm_config/config.hpp"

#include <memory>

namespace arm::armctl {

struct JogSettings {
  int joint = 0;             // 0-based
  double delta_rad = 0.0;
  double speed_rad_s = 0.087;  // 5 degrees a second
  double torque_limit_Nm = 0.5;
};

class JogLaw {
 public:
  JogLaw(const SystemConfig& config, const JogSettings& jog, const JointVector& q_start);

  // The torque for the measured state, t_s seconds after the start.
  JointVector torque(const JointVector& q, const JointVector& w, double t_s) const;
  JointVector reference(double t_s) const;
  double durationS() const;  // until the reference arrives
  // The jogged joint within `tolerance_rad` of its end, every joint slower than 0.01 rad/s.
  bool arrived(const JointVector& q, const JointVector& w, double tolerance_rad) const;
  // The jogged joint this far from its reference cannot follow it under its limit (a held one, under its own):
  // the jog stops.
  bool lost(const JointVector& q, double t_s) const;
  static constexpr double kLostRad = 5.0 * 3.141592653589793 / 180.0;
  const JointVector& limits() const { return limit_Nm_; }

 private:
  JogSettings jog_;
  JointVector q_start_;
  JointVector kp_, kv_;
  JointVector limit_Nm_;
  std::unique_ptr<DynamicsModel> model_;
};

}  // namespace arm::armctl
