#pragma once
// An arm-sim scenario: the targets to send the arm to, one after the other, from a TOML file.
//
//   [[move]]
//   pose = [0.30, 0.10, 30.0]   # x and y in m, alpha in degrees
//   elbow = "up"                # optional: default, up, down, nearest
//   [[move]]
//   joints = [0.0, 45.0, -30.0] # degrees
//   timeout_s = 10              # optional: simulated seconds it may take to settle (default 30)
//   dwell_s = 0.5               # optional: simulated seconds it holds there before the next move
//   expect = "rejected"         # optional: the controller must refuse it (an unreachable pose, say)
#include <cstdint>
#include <string>
#include <vector>

#include "arm_math/types.hpp"

namespace arm::sim {

struct ScenarioMove {
  enum class Kind { Pose, Joints };
  Kind kind = Kind::Pose;
  double x_m = 0, y_m = 0, alpha_rad = 0;  // a pose target
  int8_t elbow = 0;                        // arm.pose_target_t's ELBOW_* constants
  JointVector q_rad = JointVector::Zero(); // a joint target
  double timeout_s = 30.0;
  double dwell_s = 0.0;
  bool expect_rejection = false;
  std::string describe() const;  // as a log line names it
};

// Throws ConfigError naming the file, the move and the key when the file is not a scenario.
std::vector<ScenarioMove> loadScenario(const std::string& path);

}  // namespace arm::sim
