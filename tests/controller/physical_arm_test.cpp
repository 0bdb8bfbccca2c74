// The physical arm in-process: both models, actuation delays of 0 to 2 ticks, and a controller whose model
// is exact, too light at the end (the plant carries 20 % more end mass) or off in friction by +-30 %.
// computed_torque must reach and hold the demo's targets, with the plant's and the controller's own nodes
// exchanging their messages on memq:// (arm-sim's batch run); the start-up stability check must be right:
// the gains it refuses oscillate in simulation, and the gains it accepts do not.
#include <arm/pose_target_t.hpp>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "arm_math/angles.hpp"
#include "batch_run.hpp"
#include "closed_loop_sim.hpp"
#include "velocity_loop_check.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

constexpr double kPositionTolerance_m = 1e-3;
constexpr double kAngleTolerance_rad = 0.2 * 3.141592653589793 / 180.0;  // 0.2 degrees
constexpr double kReversalDeadband_rad_s = 0.01;

struct Target {
  const char* name;
  bool joint;
  JointVector value;  // (x, y, alpha) or joint angles
  ElbowChoice elbow;
  bool reachable;
};

// tools/demo.sh's targets, in its order.
const std::vector<Target> kDemoTargets = {
    {"pose (0.30, 0.10) 30 deg", false, {0.30, 0.10, degToRad(30.0)}, ElbowChoice::Default, true},
    {"pose (0.15, 0.25) 90 deg", false, {0.15, 0.25, degToRad(90.0)}, ElbowChoice::Default, true},
    {"pose (0.45, 0.00): beyond reach", false, {0.45, 0.0, 0.0}, ElbowChoice::Default, false},
    {"joints (45, -60, 30) deg", true, {degToRad(45.0), degToRad(-60.0), degToRad(30.0)}, ElbowChoice::Default, true},
    {"pose (0.25, -0.15) -45 deg, elbow down", false, {0.25, -0.15, degToRad(-45.0)}, ElbowChoice::Down, true},
    {"pose (0.35, 0.05) 0 deg, nearest", false, {0.35, 0.05, 0.0}, ElbowChoice::Nearest, true},
};

enum class ModelError { Exact, HeavierEnd, FrictionLow, FrictionHigh };
const char* toString(ModelError e) {
  switch (e) {
    case ModelError::Exact: return "exact";
    case ModelError::HeavierEnd: return "end mass +20%";
    case ModelError::FrictionLow: return "friction -30%";
    case ModelError::FrictionHigh: return "friction +30%";
  }
  return "?";
}

SystemConfig physicalConfig(DynamicsModelKind model, double delay_us) {
  SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG);
  c.dynamics.model = model;
  c.plant.deviations.actuation_delay_us = delay_us;
  if (model == DynamicsModelKind::Seed) {
    // The lecture's model gets the lecture's 20 N m actuators: physical-arm.toml sizes them to the rigid
    // body, whose joint 3 moves 50 times less inertia than the seed model's M L.
    const SystemConfig lecture = parseConfig("", "defaults");
    c.plant.torque_limit_Nm = lecture.plant.torque_limit_Nm;
    c.controller.joint_control.velocity.torque_max_Nm = lecture.controller.joint_control.velocity.torque_max_Nm;
  }
  return c;
}

// The controller's model of the arm, wrong in the given way (the plant keeps the true arm).
SystemConfig withModelError(SystemConfig plant, ModelError error, SystemConfig& controller) {
  controller = plant;
  controller.plant.deviations = {};
  const double scale = error == ModelError::FrictionLow ? 0.7 : error == ModelError::FrictionHigh ? 1.3 : 1.0;
  controller.dynamics.seed.damping *= scale;
  controller.dynamics.rigid_body.viscous_Nm_s_rad *= scale;
  controller.dynamics.rigid_body.coulomb_Nm *= scale;
  if (error == ModelError::HeavierEnd) {
    plant.plant.deviations.payload_kg =
        0.2 * (plant.dynamics.model == DynamicsModelKind::Seed ? plant.dynamics.seed.end_mass_kg
                                                                : plant.dynamics.rigid_body.links[2].mass_kg);
  }
  return plant;
}

// Velocity reversals per joint: sign changes between |w| > deadband on either side.
class ReversalCounter {
 public:
  void add(const JointVector& w) {
    for (int i = 0; i < kNumJoints; ++i) {
      const int sign = w[i] > kReversalDeadband_rad_s ? 1 : w[i] < -kReversalDeadband_rad_s ? -1 : 0;
      if (sign != 0 && last_[i] != 0 && sign != last_[i]) ++count_[i];
      if (sign != 0) last_[i] = sign;
    }
  }
  int worst() const { return std::max({count_[0], count_[1], count_[2]}); }

 private:
  std::array<int, kNumJoints> last_{0, 0, 0};
  std::array<int, kNumJoints> count_{0, 0, 0};
};

struct TargetRun {
  bool accepted = false;
  double settle_s = -1.0;        // from the target to "holding"
  double position_error_m = 0.0;  // after a second of holding
  double angle_error_rad = 0.0;
  int reversals = 0;             // the worst joint's, over the move and the hold
  int ticks_on_limit = 0;        // any joint's torque within 1 % of its limit
  double hold_drift = 0.0;       // largest |q| change over the hold [rad]
};

sim::ScenarioMove toMove(const Target& target) {
  sim::ScenarioMove move;
  move.kind = target.joint ? sim::ScenarioMove::Kind::Joints : sim::ScenarioMove::Kind::Pose;
  move.q_rad = target.value;
  move.x_m = target.value.x();
  move.y_m = target.value.y();
  move.alpha_rad = target.value.z();
  move.elbow = target.elbow == ElbowChoice::Down      ? arm::pose_target_t::ELBOW_DOWN
               : target.elbow == ElbowChoice::Nearest ? arm::pose_target_t::ELBOW_NEAREST
                                                      : arm::pose_target_t::ELBOW_DEFAULT;
  move.timeout_s = 30.0;
  return move;
}

// The target as the operator sends it, over LCM to the controller node, which runs the plant node in lockstep.
TargetRun runTarget(sim::BatchRun& batch, const Target& target, const SystemConfig& controller_config) {
  TargetRun run;
  const JointVector& limit = controller_config.controller.joint_control.velocity.torque_max_Nm;
  ReversalCounter reversals;
  JointVector q = JointVector::Zero();
  batch.observe([&](const arm::joint_state_t& state, const arm::joint_command_t& command) {
    q = JointVector(state.position[0], state.position[1], state.position[2]);
    reversals.add(JointVector(state.velocity[0], state.velocity[1], state.velocity[2]));
    const JointVector torque(command.torque[0], command.torque[1], command.torque[2]);
    if ((torque.cwiseAbs() - 0.99 * limit).maxCoeff() >= 0.0) ++run.ticks_on_limit;
  });
  const sim::MoveOutcome outcome = batch.run(toMove(target));
  run.accepted = !outcome.rejected;
  if (!run.accepted) return run;
  run.settle_s = outcome.reached ? outcome.settle_s : -1.0;
  const JointVector held = q;
  double drift = 0.0;
  for (int i = 0; i < 1000; ++i) {
    batch.tick();
    drift = std::max(drift, (q - held).cwiseAbs().maxCoeff());
  }
  batch.observe(nullptr);
  run.hold_drift = drift;
  run.reversals = reversals.worst();
  if (target.joint) {
    run.angle_error_rad = (q - target.value).cwiseAbs().maxCoeff();
    run.position_error_m = 0.0;
  } else {
    const Pose2d tool = forwardKinematics(controller_config.geometry, q);
    run.position_error_m = std::hypot(tool.x - target.value.x(), tool.y - target.value.y());
    run.angle_error_rad = std::abs(wrapToPi(tool.alpha - target.value.z()));
  }
  return run;
}

struct Case {
  DynamicsModelKind model;
  double delay_us;
  ModelError error;
};

std::string caseName(const Case& c) {
  char text[96];
  std::snprintf(text, sizeof text, "%s, delay %.1f ticks, model %s", toString(c.model), c.delay_us / 1000.0,
                toString(c.error));
  return text;
}

std::vector<Case> matrix() {
  std::vector<Case> cases;
  for (const DynamicsModelKind model : {DynamicsModelKind::Seed, DynamicsModelKind::RigidBody}) {
    for (const double delay : {0.0, 500.0, 1000.0, 2000.0}) {
      for (const ModelError e : {ModelError::Exact, ModelError::HeavierEnd, ModelError::FrictionLow,
                                 ModelError::FrictionHigh}) {
        cases.push_back({model, delay, e});
      }
    }
  }
  return cases;
}

TEST(PhysicalArm, ComputedTorqueReachesAndHoldsTheDemoTargetsOnEveryModelDelayAndModelError) {
  spdlog::set_level(spdlog::level::warn);  // the nodes' log of every move, 32 times over, would hide the table
  std::printf("%-52s %-40s %9s %10s %10s %5s %5s\n", "case", "target", "settle_s", "err_mm", "err_deg", "rev",
              "limit");
  for (const Case& k : matrix()) {
    SCOPED_TRACE(caseName(k));
    SystemConfig controller;
    const SystemConfig plant = withModelError(physicalConfig(k.model, k.delay_us), k.error, controller);
    sim::BatchRun batch(plant, controller, "");
    for (int i = 0; i < 50; ++i) batch.tick();
    for (const Target& target : kDemoTargets) {
      SCOPED_TRACE(target.name);
      const TargetRun run = runTarget(batch, target, controller);
      std::printf("%-52s %-40s %9.3f %10.4f %10.4f %5d %5d\n", caseName(k).c_str(), target.name, run.settle_s,
                  run.position_error_m * 1e3, radToDeg(run.angle_error_rad), run.reversals, run.ticks_on_limit);
      EXPECT_EQ(run.accepted, target.reachable);
      if (!target.reachable) continue;
      EXPECT_GT(run.settle_s, 0.0) << "never reached";
      EXPECT_LE(run.position_error_m, kPositionTolerance_m);
      EXPECT_LE(run.angle_error_rad, kAngleTolerance_rad);
      EXPECT_LE(run.hold_drift, kAngleTolerance_rad) << "did not hold";
      // A smooth move turns each joint round a few times at most; a loop that rings turns it hundreds of times.
      EXPECT_LE(run.reversals, 4);
      EXPECT_LE(run.ticks_on_limit, 20) << "the torque sat on its limit";
    }
  }
}

// The largest joint speed over the last second of a hold after a joint move: zero for a loop that settles,
// large for one that rings or chatters.
struct Ringing {
  double max_speed_last_second = 0.0;
  int reversals_last_second = 0;
  bool oscillates() const { return reversals_last_second > 10 && max_speed_last_second > 0.01; }
};

Ringing holdAfterMove(const SystemConfig& config) {
  Sim sim(config);
  sim.run(0.05);
  sim.controller().setJointTarget({degToRad(20.0), degToRad(-30.0), degToRad(15.0)}, 1);
  sim.run(4.0);
  Ringing r;
  ReversalCounter reversals;
  for (int i = 0; i < 1000; ++i) {
    sim.step();
    reversals.add(sim.w());
    r.max_speed_last_second = std::max(r.max_speed_last_second, sim.w().cwiseAbs().maxCoeff());
  }
  r.reversals_last_second = reversals.worst();
  return r;
}

bool checkAccepts(const SystemConfig& config) {
  for (const VelocityLoopCheck& check : checkVelocityLoops(config)) {
    if (!check.stable) return false;
  }
  return true;
}

TEST(PhysicalArm, TheStabilityCheckRefusesExactlyTheGainsThatOscillate) {
  struct StabilityCase {
    const char* name;
    DynamicsModelKind model;
    ControlLaw law;
    int delay_ticks;
    double velocity_bandwidth_scale;  // computed torque: of the bandwidth at the check's own limit
  };
  // The limit bandwidth for computed torque with d ticks of delay, from the check itself.
  const std::vector<StabilityCase> cases = {
      {"lecture on seed, no delay", DynamicsModelKind::Seed, ControlLaw::Lecture, 0, 0.0},
      {"lecture on seed, 1 tick", DynamicsModelKind::Seed, ControlLaw::Lecture, 1, 0.0},
      {"lecture on seed, 2 ticks", DynamicsModelKind::Seed, ControlLaw::Lecture, 2, 0.0},
      {"lecture on rigid_body, no delay", DynamicsModelKind::RigidBody, ControlLaw::Lecture, 0, 0.0},
      {"computed_torque on rigid_body, 2 ticks, default gains", DynamicsModelKind::RigidBody,
       ControlLaw::ComputedTorque, 2, 0.0},
      {"computed_torque on rigid_body, 2 ticks, 0.8 of the limit", DynamicsModelKind::RigidBody,
       ControlLaw::ComputedTorque, 2, 0.8},
      {"computed_torque on rigid_body, 2 ticks, 1.2 of the limit", DynamicsModelKind::RigidBody,
       ControlLaw::ComputedTorque, 2, 1.2},
      {"computed_torque on seed, 1 tick, 0.8 of the limit", DynamicsModelKind::Seed, ControlLaw::ComputedTorque, 1,
       0.8},
      {"computed_torque on seed, 1 tick, 1.2 of the limit", DynamicsModelKind::Seed, ControlLaw::ComputedTorque, 1,
       1.2},
  };
  for (const StabilityCase& k : cases) {
    SCOPED_TRACE(k.name);
    SystemConfig config = physicalConfig(k.model, 1000.0 * k.delay_ticks);
    config.controller.law = k.law;
    config.controller.worst_case_delay_ticks = k.delay_ticks;
    if (k.velocity_bandwidth_scale > 0.0) {
      // Scale the velocity loop to a fraction of the check's limit, the integral corner kept in proportion.
      const VelocityLoopCheck check = checkVelocityLoops(config)[0];
      const double scale = k.velocity_bandwidth_scale * check.limit / check.loop_gain;
      config.controller.computed_torque.velocity_bandwidth_hz *= scale;
    }
    const bool accepted = checkAccepts(config);
    const Ringing r = holdAfterMove(config);
    std::printf("%-58s check %-8s last second: max |w| %.3g rad/s, %d reversals\n", k.name,
                accepted ? "accepts" : "refuses", r.max_speed_last_second, r.reversals_last_second);
    EXPECT_EQ(r.oscillates(), !accepted) << "max |w| " << r.max_speed_last_second << " rad/s, "
                                         << r.reversals_last_second << " reversals";
  }
}

TEST(PhysicalArm, TheControllerRefusesUnstableGainsAtStartUpUnlessAllowed) {
  SystemConfig config = physicalConfig(DynamicsModelKind::RigidBody, 1000.0);
  config.controller.law = ControlLaw::Lecture;
  config.controller.worst_case_delay_ticks = 2;
  try {
    enforceStableVelocityLoops(config);
    FAIL() << "the lecture's gains on the rigid body were accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("joint 3"), std::string::npos) << message;
    EXPECT_NE(message.find("loop gain"), std::string::npos) << message;
    EXPECT_NE(message.find("limit"), std::string::npos) << message;
    EXPECT_NE(message.find("allow_unstable"), std::string::npos) << message;
  }
  config.controller.allow_unstable = true;
  EXPECT_NE(enforceStableVelocityLoops(config).find("starting anyway"), std::string::npos);

  // A cascade whose outer loop is as fast as its inner one is refused too, naming the key.
  SystemConfig fast_outer = physicalConfig(DynamicsModelKind::RigidBody, 1000.0);
  fast_outer.controller.computed_torque.position_bandwidth_hz[1] = 15.0;
  try {
    enforceStableVelocityLoops(fast_outer);
    FAIL() << "a position bandwidth of 15 Hz inside a 20 Hz velocity loop was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.computed_torque.position_bandwidth_hz[1]"), std::string::npos)
        << e.what();
  }

  // The shipped configs both pass.
  EXPECT_NO_THROW(enforceStableVelocityLoops(loadConfigFile(ARM_PHYSICAL_CONFIG)));
  EXPECT_NO_THROW(enforceStableVelocityLoops(parseConfig("", "defaults")));
}

}  // namespace
}  // namespace arm
