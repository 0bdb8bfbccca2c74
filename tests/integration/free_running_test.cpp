// One end-to-end run in real time at 1 kHz, driven by the real armctl. It asserts only that the
// target is reached eventually: the time limit is generous and only bounds a failure.
#include <gtest/gtest.h>

#include "arm_system.hpp"

namespace arm::test {
namespace {

TEST(FreeRunning, ArmctlMoveReachesAPoseAndReportsARejection) {
  ArmSystem arm("free-running", 7831);
  arm.startPlant(/*lockstep=*/false, ArmSystem::patientPeers());
  arm.startController(ArmSystem::patientPeers());
  const std::vector<std::string> common{"--lcm-url", arm.url(), "--config", ARM_DEFAULT_CONFIG, "--timeout", "120"};

  std::vector<std::string> move{ARM_ARMCTL_BIN, "move", "0.3", "-0.1", "-20"};
  move.insert(move.end(), common.begin(), common.end());
  const RunResult reached = runCommand(move, std::chrono::seconds(150), arm.dir() + "/move.log");
  EXPECT_EQ(reached.exit_status, 0) << reached.output << arm.diagnostics();
  EXPECT_NE(reached.output.find("reached"), std::string::npos) << reached.output;

  std::vector<std::string> unreachable{ARM_ARMCTL_BIN, "move", "0", "0.45", "0"};
  unreachable.insert(unreachable.end(), common.begin(), common.end());
  const RunResult rejected = runCommand(unreachable, std::chrono::seconds(150), arm.dir() + "/rejected.log");
  EXPECT_EQ(rejected.exit_status, 1) << rejected.output;
  EXPECT_NE(rejected.output.find("rejected: out of reach"), std::string::npos) << rejected.output;

  std::vector<std::string> joints{ARM_ARMCTL_BIN, "move-joints", "--rad", "0.5", "0.5", "-1.0"};
  joints.insert(joints.end(), common.begin(), common.end());
  const RunResult joint_move = runCommand(joints, std::chrono::seconds(150), arm.dir() + "/joints.log");
  EXPECT_EQ(joint_move.exit_status, 0) << joint_move.output << arm.diagnostics();

  // A status after the moves: the listener may still hold one from before the first command.
  ASSERT_TRUE(arm.waitFor([&] {
    return arm.listener().hasPlantStatus() && arm.listener().plantStatus().commands_received > 0;
  })) << "the plant never counted a command";
  EXPECT_FALSE(arm.listener().plantStatus().lockstep);
}

TEST(FreeRunning, ArmctlMoveTimesOutWithoutAController) {
  ArmSystem arm("no-controller", 7832);
  const RunResult result = runCommand({ARM_ARMCTL_BIN, "move", "0.3", "0.1", "0", "--lcm-url", arm.url(),
                                       "--timeout", "1"},
                                      std::chrono::seconds(30), arm.dir() + "/move.log");
  EXPECT_EQ(result.exit_status, 3) << result.output;
  EXPECT_NE(result.output.find("is arm-controller running"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace arm::test
