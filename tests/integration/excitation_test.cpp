// An excitation (identification) played by the real processes: arm-plant --lockstep with the physical arm
// (config/physical-arm.toml, computed torque) and arm-controller. A joint target takes the arm to the excitation's
// start; the excitation then plays to its end on the states' own time, tracked closely, and the arm holds q_start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../controller/excitation_fixture.hpp"
#include "arm_system.hpp"
#include "excitation_message.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm::test {
namespace {

TEST(Excitation, TheLockstepPhysicalArmPlaysItAndHoldsItsStart) {
  ArmSystem arm("excitation", 7927);
  arm.useConfig(ARM_PHYSICAL_CONFIG);
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  const JointVector start{0.4, -0.5, 0.3};
  ASSERT_TRUE(arm.reachedJointTarget({start[0], start[1], start[2]})) << arm.diagnostics();

  const FourierTrajectory excitation = smallExcitation(start);
  const int64_t id = arm.sendExcitation(armctl::toExcitationMessage(excitation, "integration", 0));
  const ArmListener& l = arm.listener();
  ASSERT_EQ(l.status().target_utime, id) << l.status().last_rejection << arm.diagnostics();
  const int64_t started_utime = l.state().utime;

  double max_error = 0.0;
  int moving = 0;
  bool named = true;
  const auto ended = [&] {
    const auto& s = l.status();
    if (s.target_utime != id) return false;
    if (s.mode == "moving") {
      ++moving;
      named = named && s.target_type == arm::controller_status_t::TARGET_EXCITATION && s.program_name == "integration";
      for (const double e : s.q_error) max_error = std::max(max_error, std::abs(e));
    }
    return s.mode == "holding";
  };
  ASSERT_TRUE(arm.waitFor(ended, std::chrono::seconds(400))) << l.status().mode << ": " << l.status().message
                                                              << arm.diagnostics();
  const double played_s = static_cast<double>(l.state().utime - started_utime) * 1e-6;
  std::cout << "excitation: " << moving << " statuses while moving, max |q_ref - q| " << max_error << " rad, "
            << played_s << " s of the states' time\n";
  EXPECT_GE(played_s, excitation.duration_s() - 0.1) << "it ends only after its duration, on the states' own time";
  EXPECT_GT(moving, 20);
  EXPECT_TRUE(named) << "the status shows the excitation and its name while it plays";
  // Measured: 2.8e-6 to 1.2e-5 rad. The statuses come at 20 Hz of wall time, so which ticks they show depends on how
  // fast the lockstep chain runs, and the arm starts wherever within the reached tolerance (2e-3 rad) it held: the
  // bound is ten times what was seen, still a twentieth of that tolerance.
  EXPECT_LT(max_error, 1e-4);
  const auto& s = l.status();
  EXPECT_EQ(s.target_type, arm::controller_status_t::TARGET_EXCITATION);
  EXPECT_DOUBLE_EQ(s.trajectory_progress, 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.q[static_cast<size_t>(i)], start[i], 2e-3);
}

}  // namespace
}  // namespace arm::test
