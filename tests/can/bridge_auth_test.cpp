// arm-bridge with a key ([security] key_file): it signs its states, takes signed commands and bridge commands,
// and refuses, counts and ignores what is not signed with the key (the fixture: bridge_fixture.hpp).
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "arm_signing/message_auth.hpp"
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

class BridgeAuthTest : public BridgeTest {
 protected:
  BridgeAuthTest() {
    const auto folder = std::filesystem::temp_directory_path() / ("arm-bridge-auth-" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    key_ = (folder / "arm.key").string();
    wrong_ = (folder / "wrong.key").string();
    for (const std::string* k : {&key_, &wrong_}) {
      std::filesystem::remove(*k);
      writeNewKeyFile(*k);
    }
    useKey(key_);
  }
  ~BridgeAuthTest() override { std::filesystem::remove_all(std::filesystem::path(key_).parent_path()); }
  // The one in-process bus signs and checks with this key from now on: what is published meanwhile carries it.
  void useKey(const std::string& key) {
    SystemConfig config = config_;
    config.security.key_file = key;
    lcm_.setSigning(nullptr);
    authenticateBus(lcm_, config, clock_);
  }
  std::string key_;
  std::string wrong_;
};

TEST_F(BridgeAuthTest, SignedCommandsDriveTheMotorsAndForgedOnesAreCountedAndIgnored) {
  armWithEmulator();
  command_ = JointVector(0.5, 0.5, 0.5);
  std::vector<CanFrame> sent;
  for (int i = 0; i < 20; ++i) sent = tick();
  ASSERT_FALSE(framesOf(sent, 1, odrive::Cmd::SetInputTorque).empty()) << "the signed commands were refused";
  EXPECT_GT(states_received_, 10) << "the bridge's own signed states were refused";
  const int64_t commands_before = status().commands_received;

  // A forger with another key asks for a disarm and a large torque; one without a key does the same, unsigned.
  command_.reset();
  useKey(wrong_);
  publishBridgeCommand("disarm");
  publishCommand(JointVector(9.0, 9.0, 9.0));
  lcm_.setSigning(nullptr);
  publishBridgeCommand("disarm");
  publishCommand(JointVector(9.0, 9.0, 9.0));
  useKey(key_);
  sent = tick();
  EXPECT_EQ(bridge_.state(), BridgeState::Armed) << "a forged disarm was acted on: " << bridge_.message();
  for (const CanFrame& frame : framesOf(sent, 1, odrive::Cmd::SetInputTorque)) {
    EXPECT_LT(odrive::decodeSetInputTorque(frame).value_or(99.0f), 5.0f) << "a forged torque reached the motor";
  }
  const arm::bridge_status_t s = status();
  EXPECT_EQ(s.auth, "authenticated");
  EXPECT_EQ(s.auth_rejected_bad_mac, 2);
  EXPECT_EQ(s.auth_rejected_unsigned, 2);
  EXPECT_EQ(s.commands_received, commands_before) << "a forged command reached the command gate";
  EXPECT_EQ(s.command_conflicts, 0);
}

}  // namespace
}  // namespace arm::test
