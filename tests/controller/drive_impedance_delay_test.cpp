// Drive-side impedance against actuation delay, on the physical arm in-process (arm-sim's batch run: the plant's
// and the controller's nodes on memq://): computed torque with its PD closed in the controller, and the same law
// with its PD handed to the drives (controller.computed_torque.drive_impedance). The drives close their part on
// the true state at the plant's substeps, so only the smooth feed-forward is late. Each delay is a run of its
// own: a joint move from the stretched arm, then a second of holding.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "arm_math/angles.hpp"
#include "batch_run.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

const JointVector kJointTarget(degToRad(45.0), degToRad(-60.0), degToRad(30.0));
constexpr double kHeldTolerance_rad = 0.2 * 3.141592653589793 / 180.0;  // 0.2 degrees
constexpr double kAtRest_rad_s = 0.01;
constexpr int kMaxDelayTicks = 40;

struct DelayRun {
  std::vector<JointVector> path;  // every state, the move and the hold
  bool reached = false;
  double error_rad = 0.0;  // after the second of holding, the worst joint
  double speed_rad_s = 0.0;  // the fastest joint over that second: a limit cycle never comes to rest
  bool tolerated() const { return reached && error_rad <= kHeldTolerance_rad && speed_rad_s <= kAtRest_rad_s; }
};

DelayRun runWithDelay(int delay_ticks, bool drive_impedance) {
  SystemConfig config = loadConfigFile(ARM_PHYSICAL_CONFIG);
  config.plant.deviations.actuation_delay_us = 1000.0 * delay_ticks;
  config.controller.computed_torque.drive_impedance = drive_impedance;
  SystemConfig controller = config;
  controller.plant.deviations = {};
  sim::BatchRun batch(config, controller, "");
  sim::ScenarioMove move;
  move.kind = sim::ScenarioMove::Kind::Joints;
  move.q_rad = kJointTarget;
  move.timeout_s = 20.0;
  DelayRun run;
  JointVector q = JointVector::Zero();
  bool holding = false;
  batch.observe([&](const arm::joint_state_t& state, const arm::joint_command_t&) {
    q = JointVector(state.position[0], state.position[1], state.position[2]);
    run.path.push_back(q);
    const JointVector w(state.velocity[0], state.velocity[1], state.velocity[2]);
    if (holding) run.speed_rad_s = std::max(run.speed_rad_s, w.cwiseAbs().maxCoeff());
  });
  run.reached = batch.run(move).reached;
  holding = true;
  for (int i = 0; i < 1000; ++i) batch.tick();
  run.error_rad = (q - kJointTarget).cwiseAbs().maxCoeff();
  return run;
}

// The largest delay up to which every delay from 0 is tolerated.
int delayTolerated(bool drive_impedance, int up_to) {
  for (int d = 0; d <= up_to; ++d) {
    const DelayRun r = runWithDelay(d, drive_impedance);
    std::printf("%-16s delay %2d ticks: %s, error %.4f deg, fastest joint %.4f rad/s when held\n",
                drive_impedance ? "drive impedance" : "torque only", d, r.reached ? "reached" : "NOT reached",
                radToDeg(r.error_rad), r.speed_rad_s);
    if (!r.tolerated()) return d - 1;
  }
  return up_to;
}

TEST(DriveImpedance, ToleratesMuchMoreDelayThanTorqueAloneWithinTheVelocityLimits) {
  spdlog::set_level(spdlog::level::warn);
  const int torque_only = delayTolerated(false, kMaxDelayTicks);
  ASSERT_GE(torque_only, 2) << "computed torque must tolerate the two ticks of a real bus (DESIGN.md)";
  ASSERT_LT(torque_only, kMaxDelayTicks) << "the sweep must find the limit of torque alone";
  const int with_impedance = delayTolerated(true, 2 * torque_only + 2);
  std::printf("tolerated delay: torque only %d ticks, drive impedance %d ticks (swept to %d)\n", torque_only,
              with_impedance, 2 * torque_only + 2);
  // The drives close their part on fresh state; what still limits the delay is the late feed-forward, which at 17
  // ticks swings joint 3 (0.0002 kg m^2) past its 4 rad/s limit, where the joint_velocity reflex stops the arm.
  EXPECT_GE(4 * with_impedance, 7 * torque_only) << "at least 1.75 times the delay that torque alone tolerates";
}

TEST(DriveImpedance, WithoutDelayTheDrivesShareStaysNearThePathOfTorqueAlone) {
  spdlog::set_level(spdlog::level::warn);
  const DelayRun torque = runWithDelay(0, false);
  const DelayRun impedance = runWithDelay(0, true);
  ASSERT_TRUE(torque.tolerated() && impedance.tolerated());
  // Not bit for bit: the drives close their part at each substep, the controller once a tick, and the PD's coupling
  // through the off-diagonal inertia is the integrator's to take up, so the drives' share lags more while the arm
  // accelerates (4.1 degrees at most on this move, measured), and both end on the target.
  const size_t n = std::min(torque.path.size(), impedance.path.size());
  ASSERT_GT(n, 1000u);
  double worst = 0.0;
  for (size_t k = 0; k < n; ++k) worst = std::max(worst, (torque.path[k] - impedance.path[k]).cwiseAbs().maxCoeff());
  std::printf("no delay: the two paths differ by %.4f deg at most over %zu states\n", radToDeg(worst), n);
  EXPECT_LT(worst, degToRad(5.0));
}

}  // namespace
}  // namespace arm
