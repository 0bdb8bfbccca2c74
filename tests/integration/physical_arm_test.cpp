// The physical arm with the real processes, free-running at 1 kHz in real time: the rigid-body plant with a
// tick of actuation delay, and the computed-torque controller (config/physical-arm.toml). The real armctl
// drives the demo's targets. Time limits only bound a failure; nothing asserts on how fast the machine is.
#include <gtest/gtest.h>

#include "arm_system.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm::test {
namespace {

struct DemoStep {
  std::vector<std::string> args;
  int exit_status;  // 0 reached, 1 rejected
};

TEST(PhysicalArm, FreeRunningProcessesReachTheDemosTargets) {
  ArmSystem arm("physical-arm", 7851);
  arm.useConfig(ARM_PHYSICAL_CONFIG);
  arm.startPlant(/*lockstep=*/false, ArmSystem::patientPeers());
  arm.startController(ArmSystem::patientPeers());
  const std::vector<std::string> common{"--lcm-url", arm.url(), "--config", ARM_PHYSICAL_CONFIG, "--timeout", "120"};
  // tools/demo.sh's targets, in its order.
  const std::vector<DemoStep> steps = {
      {{"move", "0.30", "0.10", "30"}, 0},
      {{"move", "0.15", "0.25", "90"}, 0},
      {{"move", "0.45", "0.00", "0"}, 1},
      {{"move-joints", "45", "-60", "30"}, 0},
      {{"move", "0.25", "-0.15", "-45", "--elbow", "down"}, 0},
      {{"move", "0.35", "0.05", "0", "--elbow", "nearest"}, 0},
  };
  int n = 0;
  for (const DemoStep& step : steps) {
    std::vector<std::string> argv{ARM_ARMCTL_BIN};
    argv.insert(argv.end(), step.args.begin(), step.args.end());
    argv.insert(argv.end(), common.begin(), common.end());
    const RunResult r = runCommand(argv, std::chrono::seconds(150), arm.dir() + "/step" + std::to_string(++n) + ".log");
    EXPECT_EQ(r.exit_status, step.exit_status) << r.output << arm.diagnostics();
    EXPECT_NE(r.output.find(step.exit_status == 0 ? "reached" : "rejected"), std::string::npos) << r.output;
  }

  // The listener's newest status may predate the last "reached": wait for one that holds.
  EXPECT_TRUE(arm.waitFor([&] {
    return arm.listener().hasPlantStatus() && arm.listener().hasStatus() && arm.listener().status().mode == "holding";
  }));
  EXPECT_EQ(arm.listener().plantStatus().model, "rigid_body");
  EXPECT_FALSE(arm.listener().plantStatus().lockstep);
  EXPECT_GT(arm.listener().plantStatus().commands_received, 0);
  EXPECT_EQ(arm.listener().status().mode, "holding") << arm.listener().status().message;
}

// The lecture's gains on the rigid body, with the two ticks of delay a real bus has: the controller does
// not start, and says which joint, its loop gain and the limit.
TEST(PhysicalArm, TheControllerRefusesGainsItsStabilityCheckFindsUnstable) {
  ArmSystem arm("physical-arm-refused", 7852);
  const RunResult refused = runCommand({ARM_CONTROLLER_BIN, "--lcm-url", arm.url(), "--config", ARM_PHYSICAL_CONFIG,
                                        "--set", "controller.law = \"lecture\""},
                                       std::chrono::seconds(30), arm.dir() + "/refused.log");
  EXPECT_EQ(refused.exit_status, 2) << refused.output;
  EXPECT_NE(refused.output.find("joint 3's velocity loop is unstable with 2 ticks of delay"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("loop gain"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("limit"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("controller.allow_unstable"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace arm::test
