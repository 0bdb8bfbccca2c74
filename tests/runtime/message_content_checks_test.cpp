// Message checks: check() on decoded messages: seq and utime ranges, the number of joints, non-finite values.
#include "arm_lcm/message_checks.hpp"
#include "arm_lcm/message_conversions.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>

#include "message_checks_test_support.hpp"

namespace arm {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// makeState/makeCommand carry negative seqs to test the wire layout's signs; a valid message does not.
arm::joint_state_t validState() {
  arm::joint_state_t m = makeState(3);
  m.command_seq = -1;
  return m;
}
arm::joint_command_t validCommand() {
  arm::joint_command_t m = makeCommand(3);
  m.state_seq = 41;
  return m;
}

TEST(Check, AcceptsWellFormedMessages) {
  EXPECT_EQ(check(validState()), std::nullopt);
  EXPECT_EQ(check(validCommand()), std::nullopt);
  EXPECT_EQ(check(makeJointTarget(3)), std::nullopt);
  EXPECT_EQ(check(makePoseTarget()), std::nullopt);
  arm::pose_target_t far = makePoseTarget();
  far.x = 1e300;  // finite: reachability is the controller's business
  EXPECT_EQ(check(far), std::nullopt);
}

TEST(Check, SeqAndUtimeOutOfRangeAreRefused) {
  arm::joint_state_t state = validState();
  state.seq = -1;
  EXPECT_EQ(check(state), DropReason::OutOfRange);
  state = validState();
  state.command_seq = -2;  // -1 means "none"; below that is nothing
  EXPECT_EQ(check(state), DropReason::OutOfRange);
  state = validState();
  state.utime = -5;
  EXPECT_EQ(check(state), DropReason::OutOfRange);

  arm::joint_command_t command = validCommand();
  command.seq = -1;
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.state_seq = -1;  // answers no state
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.stiffness[2] = -1.0;  // a negative stiffness pushes the joint away from its reference
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.damping[0] = -0.1;
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.stiffness[1] = 1e300;  // finite, but its effort would not be
  EXPECT_EQ(check(command), DropReason::OutOfRange);
  command = validCommand();
  command.velocity_ref[2] = -1e10;
  EXPECT_EQ(check(command), DropReason::OutOfRange);

  arm::joint_target_t joint = makeJointTarget(3);
  joint.utime = 0;  // 0 is "no target" in the controller's status
  EXPECT_EQ(check(joint), DropReason::OutOfRange);
  arm::pose_target_t pose = makePoseTarget();
  pose.utime = 0;
  EXPECT_EQ(check(pose), DropReason::OutOfRange);
  for (const int8_t elbow : std::initializer_list<int8_t>{-1, 4, 127}) {
    pose = makePoseTarget();
    pose.elbow = elbow;
    EXPECT_EQ(check(pose), DropReason::OutOfRange) << int{elbow};
  }
}

TEST(Check, WrongNumberOfJointsIsWrongSize) {
  for (int n : {0, 1, 2, 4, 5, 64}) {
    SCOPED_TRACE(n);
    EXPECT_EQ(check(makeState(n)), DropReason::WrongSize);
    EXPECT_EQ(check(makeCommand(n)), DropReason::WrongSize);
    EXPECT_EQ(check(makeJointTarget(n)), DropReason::WrongSize);
  }
}

TEST(Check, ZeroJointsDecodedIntoAWarmMessageIsWrongSize) {
  // lcm-gen's decoder leaves the arrays alone for num_joints 0, so the stale values stay behind.
  arm::joint_state_t warm;
  const Bytes three = encode(makeState(3));
  const Bytes zero = encode(makeState(0));
  ASSERT_TRUE(decodeChecked(warm, three.data(), three.size()));
  ASSERT_TRUE(decodeChecked(warm, zero.data(), zero.size()));
  EXPECT_EQ(warm.num_joints, 0);
  EXPECT_EQ(check(warm), DropReason::WrongSize);
}

TEST(Check, NonFiniteInAnyArrayElementIsNonFinite) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    for (size_t i = 0; i < 3; ++i) {
      SCOPED_TRACE("value " + std::to_string(bad) + " at index " + std::to_string(i));
      arm::joint_state_t s1 = makeState(3);
      s1.position[i] = bad;
      EXPECT_EQ(check(s1), DropReason::NonFinite);
      arm::joint_state_t s2 = makeState(3);
      s2.velocity[i] = bad;
      EXPECT_EQ(check(s2), DropReason::NonFinite);
      arm::joint_state_t s3 = makeState(3);
      s3.torque[i] = bad;
      EXPECT_EQ(check(s3), DropReason::NonFinite);
      for (auto field : {&arm::joint_command_t::torque, &arm::joint_command_t::position_ref,
                         &arm::joint_command_t::velocity_ref, &arm::joint_command_t::stiffness,
                         &arm::joint_command_t::damping}) {
        arm::joint_command_t c = makeCommand(3);
        (c.*field)[i] = bad;
        EXPECT_EQ(check(c), DropReason::NonFinite);
      }
      arm::joint_target_t t = makeJointTarget(3);
      t.position[i] = bad;
      EXPECT_EQ(check(t), DropReason::NonFinite);
    }
  }
}

TEST(Check, NonFinitePoseIsNonFinite) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    SCOPED_TRACE(bad);
    arm::pose_target_t px = makePoseTarget();
    px.x = bad;
    EXPECT_EQ(check(px), DropReason::NonFinite);
    arm::pose_target_t py = makePoseTarget();
    py.y = bad;
    EXPECT_EQ(check(py), DropReason::NonFinite);
    arm::pose_target_t pa = makePoseTarget();
    pa.alpha = bad;
    EXPECT_EQ(check(pa), DropReason::NonFinite);
  }
}

TEST(Check, NonFiniteSurvivesTheWireAndIsCaughtAfterDecoding) {
  arm::joint_state_t s = makeState(3);
  s.velocity[2] = kNaN;
  const Bytes bytes = encode(s);
  arm::joint_state_t decoded;
  ASSERT_TRUE(decodeChecked(decoded, bytes.data(), bytes.size()));
  EXPECT_EQ(check(decoded), DropReason::NonFinite);
}

arm::drive_torque_t validDriveTorque() {
  arm::drive_torque_t m{};
  m.utime = 1'700'000'000'000'000;
  m.state_seq = 41;
  m.joint = 2;
  m.torque = -0.75;
  m.torque_target = -0.8;
  return m;
}

TEST(Check, ADriveTorqueReportIsFiniteForAJointOfTheArmAfterAStateOrNone) {
  EXPECT_EQ(check(validDriveTorque()), std::nullopt);
  arm::drive_torque_t m = validDriveTorque();
  m.state_seq = -1;  // before the first state
  m.joint = 0;
  EXPECT_EQ(check(m), std::nullopt);
  for (const double bad : {kNaN, kInf, -kInf}) {
    m = validDriveTorque();
    m.torque = bad;
    EXPECT_EQ(check(m), DropReason::NonFinite);
    m = validDriveTorque();
    m.torque_target = bad;
    EXPECT_EQ(check(m), DropReason::NonFinite);
  }
  for (const int32_t joint : {-1, 3, std::numeric_limits<int32_t>::max()}) {
    m = validDriveTorque();
    m.joint = joint;
    EXPECT_EQ(check(m), DropReason::OutOfRange) << joint;
  }
  m = validDriveTorque();
  m.state_seq = -2;
  EXPECT_EQ(check(m), DropReason::OutOfRange);
  m = validDriveTorque();
  m.utime = -1;
  EXPECT_EQ(check(m), DropReason::OutOfRange);
}

TEST(Check, ADriveTorqueReportDecodesOnlyFromExactlyItsBytes) {
  Bytes bytes = encode(validDriveTorque());
  arm::drive_torque_t decoded;
  ASSERT_EQ(decodeAndCheck(decoded, bytes.data(), bytes.size()), std::nullopt);
  EXPECT_EQ(decoded.torque, -0.75);
  EXPECT_EQ(decoded.joint, 2);
  EXPECT_EQ(decodeAndCheck(decoded, bytes.data(), bytes.size() - 1), DropReason::Undecodable);
  bytes.push_back(0);
  EXPECT_EQ(decodeAndCheck(decoded, bytes.data(), bytes.size()), DropReason::Undecodable);
}

TEST(Check, ToJointVectorCopiesTheFirstThree) {
  EXPECT_EQ(toJointVector({1.0, -2.0, 3.5}), JointVector(1.0, -2.0, 3.5));
}

}  // namespace
}  // namespace arm
