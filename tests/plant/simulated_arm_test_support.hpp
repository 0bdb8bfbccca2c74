#pragma once
// What the SimulatedArm tests share. SimulatedArm (plant/simulated_arm.hpp): the [dynamics] model, and the [plant]
// deviations that make the simulated arm differ from it: payload, actuation delay (a fraction of a tick too),
// encoder resolution and seeded measurement noise. Without deviations the arm is its model bit for bit; each
// deviation is checked against the model driven by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "arm_config/config.hpp"
#include "simulated_arm.hpp"

namespace arm {

inline SystemConfig configWith(const std::vector<std::string>& overrides) { return parseConfig("", "test", overrides); }

const std::vector<std::string> kSeed = {"plant.initial_position_rad = [0.3, -0.5, 0.8]"};
const std::vector<std::string> kRigidBody = {"dynamics.model = \"rigid_body\"",
                                             "plant.initial_position_rad = [0.3, -0.5, 0.8]"};

inline std::vector<std::string> plus(std::vector<std::string> lines, const std::string& line) {
  lines.push_back(line);
  return lines;
}

// A torque that changes every tick, of the size that roughly holds the lecture's arm against gravity.
inline JointVector torqueAt(int k) {
  return {5.0 + 2.0 * std::sin(0.05 * k), 2.0 + std::cos(0.07 * k), 0.1 + 0.05 * std::sin(0.11 * k)};
}

// The command of an arm in lockstep: the torque answering the state of the tick about to be simulated.
inline void driveOneTick(SimulatedArm& arm, const JointVector& torque_Nm) {
  arm.command(torque_Nm, arm.tick());
  arm.step();
}

inline void expectSameState(const JointState& actual, const JointState& expected, const std::string& where) {
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_EQ(actual.position_rad[i], expected.position_rad[i]) << where << ", joint " << i + 1;
    EXPECT_EQ(actual.velocity_rad_s[i], expected.velocity_rad_s[i]) << where << ", joint " << i + 1;
  }
}

inline void expectNearState(const JointState& actual, const JointState& expected, double tolerance,
                            const std::string& where) {
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_NEAR(actual.position_rad[i], expected.position_rad[i], tolerance) << where << ", joint " << i + 1;
    EXPECT_NEAR(actual.velocity_rad_s[i], expected.velocity_rad_s[i], tolerance) << where << ", joint " << i + 1;
  }
}

inline std::string atTick(int k) { return "tick " + std::to_string(k); }

}  // namespace arm
