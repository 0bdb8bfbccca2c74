// Drive-side impedance over ODrive CAN Simple: the bridge switches an axis to position control and sends the
// impedance as ODrive's cascade (Set_Vel_Gains, Set_Pos_Gain, Set_Input_Pos), gains only when they change, back
// to torque control for a pure torque; what ODrive cannot carry is refused whole. Bytes worked out by hand.
#include "bridge_fixture.hpp"

namespace arm::test {
namespace {

class BridgeImpedanceTest : public BridgeTest {
 protected:
  // The torque limit leaves the impedance's effort at rest (K pi/4 = 63 N m) unscaled.
  BridgeImpedanceTest()
      : BridgeTest("[can]\ngear_ratios = [2.0, 1.0, 1.0]\ntorque_limit_Nm = [100.0, 20.0, 20.0]\n", /*emulate=*/false) {}

  // Joint 1 (gear 2): K 80 N m/rad and D 4 N m s/rad are, per motor turn, 80 2 pi / 4 and 4 2 pi / 4.
  static ActuatorCommand joint1Impedance() {
    ActuatorCommand c;
    c.position_ref_rad[0] = kPi / 4.0;      // 0.25 turn of the motor behind the 2:1 gear
    c.velocity_ref_rad_s[0] = kPi / 2.0;    // 0.5 turn/s
    c.torque_Nm[0] = -2.0;                  // -1 N m at the motor
    c.stiffness_Nm_rad[0] = 80.0;
    c.damping_Nm_s_rad[0] = 4.0;
    return c;
  }
};

TEST_F(BridgeImpedanceTest, AnImpedanceGoesOutAsOdrivesPositionCascadeAndItsGainsOnlyWhenTheyChange) {
  armByHand();
  tickWithFeedback();
  publishCommand(joint1Impedance());
  bridge_can_.clearSent();
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  const auto gains = framesOf(sent, 1, odrive::Cmd::SetVelGains);
  const auto pos_gain = framesOf(sent, 1, odrive::Cmd::SetPosGain);
  const auto input = framesOf(sent, 1, odrive::Cmd::SetInputPos);
  const auto mode = framesOf(sent, 1, odrive::Cmd::SetControllerMode);
  ASSERT_EQ(gains.size(), 1u);
  ASSERT_EQ(pos_gain.size(), 1u);
  ASSERT_EQ(input.size(), 1u);
  ASSERT_EQ(mode.size(), 1u);
  // vel_gain = 4 2 pi / 4 = 2 pi = 6.2831855f (0x40C90FDB), integrator 0; pos_gain = K / D = 20 (0x41A00000).
  expectFrame(gains[0], 0x03B, 8, {0xDB, 0x0F, 0xC9, 0x40, 0, 0, 0, 0});
  expectFrame(pos_gain[0], 0x03A, 4, {0x00, 0x00, 0xA0, 0x41, 0, 0, 0, 0});
  // 0.25 turn (0x3E800000), 0.5 turn/s as 500 thousandths (0x01F4), -1 N m as -1000 (0xFC18).
  expectFrame(input[0], 0x02C, 8, {0x00, 0x00, 0x80, 0x3E, 0xF4, 0x01, 0x18, 0xFC});
  expectFrame(mode[0], 0x02B, 8, {0x03, 0, 0, 0, 0x01, 0, 0, 0});  // POSITION_CONTROL 3, PASSTHROUGH 1
  EXPECT_LT(std::find_if(sent.begin(), sent.end(), [](const CanFrame& f) { return f.id == 0x02C; }) - sent.begin(),
            std::find_if(sent.begin(), sent.end(), [](const CanFrame& f) { return f.id == 0x02B; }) - sent.begin())
      << "the input first: the axis must not enter position control towards an old input";
  // The other joints carry no impedance: plain torque frames.
  EXPECT_EQ(framesOf(sent, 2, odrive::Cmd::SetInputTorque).size(), 1u);

  ActuatorCommand next = joint1Impedance();
  next.stiffness_Nm_rad[0] *= 1.01;  // within the 2 % deadband
  tickWithFeedback();
  publishCommand(next);
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> steady = bridge_can_.takeSent();
  EXPECT_EQ(framesOf(steady, 1, odrive::Cmd::SetInputPos).size(), 1u);
  EXPECT_TRUE(framesOf(steady, 1, odrive::Cmd::SetPosGain).empty()) << "1 % is no change worth a frame";
  EXPECT_TRUE(framesOf(steady, 1, odrive::Cmd::SetControllerMode).empty());

  tickWithFeedback();
  publishCommand(ActuatorCommand::pureTorque(JointVector(2.0, 0.0, 0.0)));
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> back = bridge_can_.takeSent();
  const auto torque_mode = framesOf(back, 1, odrive::Cmd::SetControllerMode);
  ASSERT_EQ(torque_mode.size(), 1u);
  expectFrame(torque_mode[0], 0x02B, 8, kTorquePassthrough);
  EXPECT_EQ(framesOf(back, 1, odrive::Cmd::SetInputTorque).size(), 1u);
}

TEST_F(BridgeImpedanceTest, AFrameTheInterfaceRefusedMakesTheNextCommandSayTheModeAndGainsAgain) {
  armByHand();
  tickWithFeedback();
  publishCommand(joint1Impedance());
  network_.setDown(true);  // ENOBUFS: every frame refused
  bridge_.handleLcm(now_);
  network_.setDown(false);
  tickWithFeedback();
  publishCommand(joint1Impedance());
  bridge_can_.clearSent();
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  EXPECT_EQ(framesOf(sent, 1, odrive::Cmd::SetVelGains).size(), 1u) << "the gains were never heard";
  EXPECT_EQ(framesOf(sent, 1, odrive::Cmd::SetPosGain).size(), 1u);
  EXPECT_EQ(framesOf(sent, 1, odrive::Cmd::SetControllerMode).size(), 1u) << "nor the mode";
  EXPECT_EQ(framesOf(sent, 2, odrive::Cmd::SetControllerMode).size(), 1u) << "joint 2's torque mode is said again";
}

TEST_F(BridgeImpedanceTest, WhatOdriveCannotCarryIsRefusedWholeCountedAndZeroTorqueSent) {
  armByHand();
  tickWithFeedback();
  ActuatorCommand stiff_only = joint1Impedance();
  stiff_only.damping_Nm_s_rad[0] = 0.0;  // ODrive's position loop acts through its velocity loop
  stiff_only.torque_Nm[2] = 1.0;
  publishCommand(stiff_only);
  bridge_can_.clearSent();
  bridge_.handleLcm(now_);
  const std::vector<CanFrame> sent = bridge_can_.takeSent();
  EXPECT_TRUE(framesOf(sent, 1, odrive::Cmd::SetInputPos).empty());
  const auto torque3 = framesOf(sent, 3, odrive::Cmd::SetInputTorque);
  ASSERT_EQ(torque3.size(), 1u);
  expectFrame(torque3[0], 0x06E, 4, kZeroTorque);  // not even the part it could carry
  EXPECT_EQ(status().commands_unexpressible, 1);

  tickWithFeedback();
  ActuatorCommand too_fast = joint1Impedance();
  too_fast.velocity_ref_rad_s[0] = 120.0;  // 38 motor turns/s: beyond int16 thousandths
  publishCommand(too_fast);
  bridge_.handleLcm(now_);
  EXPECT_EQ(status().commands_unexpressible, 2);
}

TEST_F(BridgeTest, TheOdriveEmulatorRunsThePositionCascadeAsAnImpedance) {
  armWithEmulator();
  ASSERT_TRUE(other_host_.send(odrive::encodeSetVelGains(1, {2.0f, 0.0f})));
  ASSERT_TRUE(other_host_.send(odrive::encodeSetPosGain(1, 10.0f)));
  ASSERT_TRUE(other_host_.send(odrive::encodeSetInputPos(1, {0.25f, 0.5f, -1.0f})));
  ASSERT_TRUE(other_host_.send(odrive::encodeSetControllerMode(1, odrive::ControlMode::PositionControl,
                                                               odrive::InputMode::Passthrough)));
  CanFrame frame;
  while (drive_can_.receive(frame)) drives_.onFrame(frame, now_);
  const ActuatorCommand a = drives_.actuation(now_);
  // Joint side, direct drive: K = 2 x 10 N m/turn = 20 / 2 pi N m/rad, D = 2 / 2 pi, q_ref = pi / 2.
  EXPECT_NEAR(a.stiffness_Nm_rad[0], 20.0 / (2 * kPi), 1e-6);
  EXPECT_NEAR(a.damping_Nm_s_rad[0], 2.0 / (2 * kPi), 1e-6);
  EXPECT_NEAR(a.position_ref_rad[0], kPi / 2.0, 1e-6);
  EXPECT_NEAR(a.velocity_ref_rad_s[0], kPi, 1e-6);
  EXPECT_NEAR(a.torque_Nm[0], -1.0, 1e-6);
}

}  // namespace
}  // namespace arm::test
