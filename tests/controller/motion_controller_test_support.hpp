#pragma once
// What the MotionController tests share: the defaults, a reachable pose and the move there, and a pose check that
// says how far off it is. MotionController closed over the seed model in-process, stepped at 1 ms of simulated
// time (closed_loop_sim.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "arm_config/config.hpp"
#include "arm_math/angles.hpp"
#include "closed_loop_sim.hpp"
#include "motion_controller.hpp"

namespace arm {

inline const double kNaN = std::numeric_limits<double>::quiet_NaN();
inline const double kInf = std::numeric_limits<double>::infinity();

inline SystemConfig defaults() { return parseConfig("", "defaults"); }

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

inline ::testing::AssertionResult poseNear(const Pose2d& got, const Pose2d& want, double tol_m, double tol_rad) {
  const double dp = std::hypot(got.x - want.x, got.y - want.y);
  const double da = std::abs(wrapToPi(got.alpha - want.alpha));
  if (dp <= tol_m && da <= tol_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pose (" << got.x << ", " << got.y << ", " << got.alpha << ") vs target ("
                                       << want.x << ", " << want.y << ", " << want.alpha << "): position error "
                                       << dp << " m, angle error " << da << " rad";
}

inline const Pose2d kReachable{0.3, 0.1, degToRad(30.0)};

// Drives the arm from q = 0 to kReachable with the default elbow and waits until it holds.
inline void moveToReachable(Sim& sim, int64_t id = 1) {
  sim.run(0.01);
  const TargetDecision d = sim.controller().setPoseTarget(kReachable, ElbowChoice::Default, id);
  ASSERT_TRUE(d.accepted) << d.message;
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0) << "never reached the target";
  sim.run(1.0);
}

}  // namespace arm
