// Smoke tests of the fault handling with the real processes over real LCM: a controller killed and restarted
// mid-move, a plant stopped and resumed, two controllers at once. The detailed checks of the same logic
// (bumpless restart, braking to the state, counters to the message) run in-process on a test clock in
// tests/nodes; here each test only shows that the processes do it too, waiting on conditions, never on time.
#include <arm/controller_status_t.hpp>
#include <arm/plant_status_t.hpp>
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <limits>

#include "arm_system.hpp"
#include "hostile_messages.hpp"

namespace arm::test {
namespace {

using namespace std::chrono_literals;

const std::vector<double> kFarTarget{0.6, 0.9, -0.7};
const std::vector<double> kNewTarget{0.2, -0.4, 0.3};

TEST(FaultInjection, ControllerKilledMidMoveRestartsIdleAndTheArmMovesAgain) {
  ArmSystem arm("kill-restart", 7840);
  arm.startPlant(/*lockstep=*/true);  // the plant freezes while no controller answers: nothing moves unseen
  arm.startController();
  const int64_t old_target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] {
    return arm.listener().status().mode == "moving" && std::abs(arm.listener().state().velocity[1]) > 0.02;
  })) << arm.diagnostics();
  arm.stopController(SIGKILL);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "timeout"; })) << arm.diagnostics();
  arm.startController();
  ASSERT_TRUE(arm.waitFor([&] {
    return arm.listener().plantStatus().command_link == "active" && arm.listener().status().mode == "idle";
  })) << arm.diagnostics();
  EXPECT_NE(arm.listener().status().target_utime, old_target) << "the killed controller's target is gone";
  EXPECT_EQ(arm.listener().plantStatus().command_conflicts, 0) << "a restart is one controller, not two";
  EXPECT_TRUE(arm.reachedJointTarget(kNewTarget)) << arm.diagnostics();
}

TEST(FaultInjection, StoppedPlantMakesTheControllerFaultStaleAndResumeItsMove) {
  ArmSystem arm("stop-plant", 7841);
  arm.startPlant(/*lockstep=*/true);
  arm.startController();
  const int64_t target = arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().state().position[1] > 0.1; }))
      << arm.diagnostics();
  arm.plant().signal(SIGSTOP);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().status().mode == "fault"; })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().message.rfind("stale state:", 0), 0u) << arm.listener().status().message;
  arm.plant().signal(SIGCONT);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().status().mode != "fault"; })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().status().target_utime, target) << "the target survives a stale fault";
  EXPECT_TRUE(arm.waitFor([&] { return arm.targetSettled(target); })) << arm.diagnostics();
  EXPECT_TRUE(arm.controller().running());
}

TEST(FaultInjection, TwoControllersMakeThePlantBrakeUntilBothStop) {
  ArmSystem arm("two-controllers", 7843);
  // Braked for the conflict, not for a loop late on a busy machine (which now latches loop_delay until recover).
  arm.startPlant(/*lockstep=*/false, ArmSystem::loopPatience());
  arm.startController(ArmSystem::loopPatience());
  arm.sendJointTarget(kFarTarget);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().hasState() && arm.listener().state().position[1] > 0.1; }))
      << arm.diagnostics();
  auto second = arm.startExtraController("second-controller");
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "conflict"; }))
      << arm.diagnostics() << "--- second controller ---\n" << second->log();
  // Braked: the states the plant publishes now are still, with no torque and no command applied.
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().state().command_seq == -1; })) << arm.diagnostics();
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(arm.listener().state().velocity[j], 0.0);
    EXPECT_EQ(arm.listener().state().torque[j], 0.0);
  }
  second->signal(SIGTERM);
  EXPECT_EQ(second->wait(10s), 0);
  arm.stopController(SIGTERM);
  ASSERT_TRUE(arm.waitFor([&] { return arm.listener().plantStatus().command_link == "waiting"; })) << arm.diagnostics();
  EXPECT_EQ(arm.listener().plantStatus().command_conflicts, 1);
  arm.startController(ArmSystem::loopPatience());
  EXPECT_TRUE(arm.reachedJointTarget(kNewTarget)) << arm.diagnostics();
  EXPECT_TRUE(arm.plant().running());
}

}  // namespace
}  // namespace arm::test
