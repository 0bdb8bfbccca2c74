// Every reflex's path allocates nothing: the supervisor runs a fast move on the rigid-body model with every reflex
// tripping in turn (and reset after each), lost and late states among them, its delay measured by a
// LoopDelayMeter, under the counting allocator.
#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "loop_delay_meter.hpp"
#include "arm_math/rigid_body_model.hpp"
#include "reflexes.hpp"
#include "reflexes_test_support.hpp"

namespace arm {
namespace {

TEST(ReflexesAllocation, NoReflexAllocatesOnTheTick) {
  const RigidBodyModel model(RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81), kTestPeriod_s, 4);
  ReflexSupervisor::Config config;
  config.following_error_time_s = 0.01;
  config.torque_saturation_time_s = 0.01;
  ReflexSupervisor supervisor(config, &model);
  LoopDelayMeter meter;
  JointState state;
  ReflexInput in;
  in.torque_limit_Nm = {10.0, 5.0, 0.5};
  in.has_reference = true;
  in.loop_delay_ticks = 0;
  int trips = 0;
  bool seen[8] = {};
  const test::CountAllocations counter;
  for (int64_t k = 0; k < 20000; ++k) {
    const int phase = static_cast<int>(k / 1000) % 8;  // each phase provokes one reflex
    // Held by a 5 Hz PD law, swaying on joint 1; the inputs are then made to provoke the phase's reflex.
    const JointVector& q = state.position_rad;
    const JointVector& w = state.velocity_rad_s;
    const JointVector sway(0.3 * std::sin(0.005 * static_cast<double>(k)), 0.0, 0.0);
    const JointVector torque = model.massMatrix(q) * (987.0 * (sway - q) - 44.0 * w) + model.bias(q, w);
    model.step(state, torque);
    in.position_rad = state.position_rad;
    in.velocity_rad_s = state.velocity_rad_s;
    in.reference_position_rad = phase == 1 ? JointVector(state.position_rad + JointVector(0.3, 0, 0)) : state.position_rad;
    in.reference_velocity_rad_s = state.velocity_rad_s;
    if (phase == 2) in.velocity_rad_s[1] = 9.0;
    if (phase == 3) in.position_rad[2] = 9.0;
    if (phase == 5) in.reference_velocity_rad_s[0] -= swing(k, 2.0, 10.0);
    in.state_seq += (phase == 7 && k % 50 == 0) ? 5 : 1;
    in.loop_delay_ticks = phase == 6 ? 5 : meter.delayTicks(in.state_seq, k - 1);  // the last command answered
    in.applied_torque_Nm = torque;
    if (phase == 0) in.applied_torque_Nm[0] += 6.0;  // a torque the arm did not feel: the observer sees a push
    if (phase == 4) in.applied_torque_Nm[0] = in.torque_limit_Nm[0];
    const ReflexResult& r = supervisor.update(in);
    meter.sent(k, in.state_seq);
    if (r.tripped()) {
      ++trips;
      seen[static_cast<int>(r.reflex)] = true;
      supervisor.reset();
    }
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(trips, 8);
  for (const Reflex reflex : {Reflex::FollowingError, Reflex::JointVelocity, Reflex::JointLimit,
                              Reflex::TorqueSaturation, Reflex::Oscillation, Reflex::LoopDelay, Reflex::Collision}) {
    EXPECT_TRUE(seen[static_cast<int>(reflex)]) << reflexName(reflex) << " never tripped";
  }
}

}  // namespace
}  // namespace arm
