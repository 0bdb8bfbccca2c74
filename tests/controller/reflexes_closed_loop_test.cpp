// The reflexes on real closed-loop runs (MotionController over the plant's SimulatedArm, closed_loop_sim.hpp):
// the demo's moves, their settling and holds on both models, with delays of 0 to 2 ticks and a payload the
// controller does not know, trip nothing; the gains that the start-up check refuses, which oscillate, trip the
// oscillation reflex. Each run prints its figures: the largest following error, external torque estimate, and
// when and what tripped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "arm_math/angles.hpp"
#include "closed_loop_sim.hpp"
#include "reflexes.hpp"
#include "velocity_loop_check.hpp"

#ifndef ARM_PHYSICAL_CONFIG
#error "ARM_PHYSICAL_CONFIG must be the path of config/physical-arm.toml"
#endif

namespace arm {
namespace {

// The supervisor as the controller would configure it from its config: its limits, worst-case delay and model.
ReflexSupervisor::Config supervisorConfig(const SystemConfig& c) {
  ReflexSupervisor::Config config;
  config.period_s = c.loop.period_s();
  config.limits = c.limits;
  config.loop_delay.worst_case_delay_ticks = c.controller.worst_case_delay_ticks;
  return config;
}

struct Watched {
  ReflexResult result;
  double trip_s = -1.0;
  double max_following_error_rad = 0.0;
  double max_external_Nm = 0.0;
};

// A Sim watched by a supervisor after every tick: the state it made, the controller's reference (of the tick
// before, which the state answers), and the torque that acted over the tick (with whole ticks of actuation
// delay, the one the state before reported).
class WatchedSim {
 public:
  WatchedSim(const SystemConfig& plant, const SystemConfig& controller, const ReflexSupervisor::Config& config)
      : sim(plant, controller, JointVector::Zero()),
        model_(makeDynamicsModel(controller.dynamics)),
        supervisor_(config, model_.get()),
        delay_ticks_(static_cast<int>(std::lround(plant.plant.deviations.actuation_delay_us * 1e-6 / plant.loop.period_s()))),
        torque_limit_(controller.controller.joint_control.velocity.torque_max_Nm) {
    sim.observe([this] { watch(); });
  }
  const Watched& watched() const { return watched_; }
  Sim sim;

 private:
  void watch() {
    MotionController& c = sim.controller();
    ReflexInput in;
    in.position_rad = sim.q();  // the state the tick just made (no noise configured: the measured one)
    in.velocity_rad_s = sim.w();
    in.has_reference = c.mode() == ControllerMode::Moving || c.mode() == ControllerMode::Holding;
    in.reference_position_rad = c.qRef();
    in.reference_velocity_rad_s = c.reference().velocity_rad_s;
    in.applied_torque_Nm = delay_ticks_ == 0 ? sim.applied() : previous_applied_;
    in.torque_limit_Nm = torque_limit_;
    in.state_seq = ++seq_;
    in.loop_delay_ticks = delay_ticks_;
    previous_applied_ = sim.applied();
    const bool was_tripped = supervisor_.tripped();
    const ReflexResult& r = supervisor_.update(in);
    if (in.has_reference) {
      watched_.max_following_error_rad =
          std::max(watched_.max_following_error_rad, (in.position_rad - in.reference_position_rad).cwiseAbs().maxCoeff());
    }
    if (seq_ > 1) watched_.max_external_Nm = std::max(watched_.max_external_Nm, r.external_torque_Nm.cwiseAbs().maxCoeff());
    if (r.tripped() && !was_tripped) watched_.trip_s = sim.time();
    watched_.result = r;
  }

  std::unique_ptr<DynamicsModel> model_;
  ReflexSupervisor supervisor_;
  int delay_ticks_;
  JointVector torque_limit_;
  JointVector previous_applied_ = JointVector::Zero();
  int64_t seq_ = 0;
  Watched watched_;
};

SystemConfig physicalConfig(double delay_us) {
  SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG);
  c.plant.deviations.actuation_delay_us = delay_us;
  return c;
}

void print(const char* name, const Watched& w) {
  std::printf("%-56s max |q - q_ref| %.4f rad, max |tau_ext estimate| %.3g N m, %s%s", name,
              w.max_following_error_rad, w.max_external_Nm, w.result.tripped() ? "tripped: " : "nothing tripped",
              w.result.tripped() ? reflexName(w.result.reflex) : "");
  if (w.result.tripped()) {
    std::printf(" joint %d value %.4g threshold %.4g at %.3f s", w.result.joint, w.result.value, w.result.threshold,
                w.trip_s);
  }
  std::printf("\n");
}

// tools/demo.sh's reachable targets, each held for a second.
void runDemo(WatchedSim& w) {
  Sim& sim = w.sim;
  sim.run(0.05);
  MotionController& c = sim.controller();
  const std::vector<Pose2d> poses = {{0.30, 0.10, degToRad(30.0)}, {0.15, 0.25, degToRad(90.0)}};
  int64_t id = 0;
  for (const Pose2d& pose : poses) {
    ASSERT_TRUE(c.setPoseTarget(pose, ElbowChoice::Default, ++id).accepted);
    ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
    sim.run(1.0);
  }
  ASSERT_TRUE(c.setJointTarget({degToRad(45.0), degToRad(-60.0), degToRad(30.0)}, ++id).accepted);
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
  sim.run(1.0);
  ASSERT_TRUE(c.setPoseTarget({0.25, -0.15, degToRad(-45.0)}, ElbowChoice::Down, ++id).accepted);
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
  sim.run(1.0);
  ASSERT_TRUE(c.setPoseTarget({0.35, 0.05, 0.0}, ElbowChoice::Nearest, ++id).accepted);
  ASSERT_GT(sim.runUntilHolding(10.0), 0.0);
  sim.run(1.0);
}

TEST(ReflexesClosedLoop, TheDemoTripsNothingOnTheLectureArm) {
  const SystemConfig c = parseConfig("", "defaults");
  WatchedSim w(c, c, supervisorConfig(c));
  runDemo(w);
  print("seed, lecture law, no delay", w.watched());
  EXPECT_FALSE(w.watched().result.tripped());
  EXPECT_EQ(w.watched().max_external_Nm, 0.0) << "the observer's model is the plant's";
}

TEST(ReflexesClosedLoop, TheDemoTripsNothingOnThePhysicalArmWithDelaysAndAPayload) {
  for (const double delay_us : {0.0, 1000.0, 2000.0}) {
    for (const double payload_fraction : {0.0, 0.2}) {
      SystemConfig plant = physicalConfig(delay_us);
      const SystemConfig controller = plant;
      plant.plant.deviations.payload_kg = payload_fraction * plant.dynamics.rigid_body.links[2].mass_kg;
      WatchedSim w(plant, controller, supervisorConfig(controller));
      char name[96];
      std::snprintf(name, sizeof name, "rigid_body, computed_torque, delay %.0f ticks, payload %.0f %% of Mend",
                    delay_us / 1000.0, 100.0 * payload_fraction);
      SCOPED_TRACE(name);
      runDemo(w);
      print(name, w.watched());
      EXPECT_FALSE(w.watched().result.tripped());
      // The observer steps the plant's own model: with no payload its estimate is 0 bit for bit.
      if (payload_fraction == 0.0) {
        EXPECT_EQ(w.watched().max_external_Nm, 0.0);
      } else {
        EXPECT_LT(w.watched().max_external_Nm, supervisorConfig(controller).contact_threshold_Nm.minCoeff());
      }
    }
  }
}

bool checkAccepts(const SystemConfig& config) {
  for (const VelocityLoopCheck& check : checkVelocityLoops(config)) {
    if (!check.stable) return false;
  }
  return true;
}

// Every reflex's threshold out of reach but the oscillation's.
ReflexSupervisor::Config oscillationOnly(ReflexSupervisor::Config config) {
  config.following_error_limit_rad.setConstant(1e9);
  config.limits.velocity_max_rad_s.setConstant(1e9);
  config.joint_limit_margin_rad.setConstant(1e9);
  config.torque_saturation_fraction = 1e9;
  config.collision_threshold_Nm.setConstant(1e9);
  config.contact_threshold_Nm.setConstant(1e9);
  return config;
}

// physical_arm_test.cpp's table of gains and delays, whose oscillation the start-up check predicts. Where it accepts
// them, the demo trips nothing, even at 0.8 of the check's limit (the least margin, the longest ringing). Where it
// refuses them (they oscillate), the oscillation reflex alone sees it after a joint move, and with every reflex on
// something trips (which one first is printed).
TEST(ReflexesClosedLoop, TheReflexesTripExactlyOnTheGainsTheStabilityCheckRefuses) {
  struct Gains {
    const char* name;
    bool physical;  // config/physical-arm.toml (rigid body), or the defaults (seed)
    ControlLaw law;
    int delay_ticks;
    double bandwidth_scale;  // computed torque: of the check's limit
  };
  const std::vector<Gains> table = {
      {"lecture on seed, 1 tick", false, ControlLaw::Lecture, 1, 0.0},
      {"lecture on seed, 2 ticks", false, ControlLaw::Lecture, 2, 0.0},
      {"lecture on rigid_body, no delay", true, ControlLaw::Lecture, 0, 0.0},
      {"computed_torque on rigid_body, 2 ticks, default gains", true, ControlLaw::ComputedTorque, 2, 0.0},
      {"computed_torque on rigid_body, 2 ticks, 0.8 of the limit", true, ControlLaw::ComputedTorque, 2, 0.8},
      {"computed_torque on rigid_body, 2 ticks, 1.2 of the limit", true, ControlLaw::ComputedTorque, 2, 1.2},
      {"computed_torque on seed, 1 tick, 0.8 of the limit", false, ControlLaw::ComputedTorque, 1, 0.8},
      {"computed_torque on seed, 1 tick, 1.2 of the limit", false, ControlLaw::ComputedTorque, 1, 1.2},
  };
  for (const Gains& k : table) {
    SCOPED_TRACE(k.name);
    SystemConfig c = k.physical ? physicalConfig(1000.0 * k.delay_ticks) : parseConfig("", "defaults");
    c.plant.deviations.actuation_delay_us = 1000.0 * k.delay_ticks;
    c.controller.law = k.law;
    c.controller.worst_case_delay_ticks = k.delay_ticks;
    if (k.bandwidth_scale > 0.0) {
      const VelocityLoopCheck check = checkVelocityLoops(c)[0];
      c.controller.computed_torque.velocity_bandwidth_hz *= k.bandwidth_scale * check.limit / check.loop_gain;
    }
    if (checkAccepts(c)) {
      WatchedSim w(c, c, supervisorConfig(c));
      runDemo(w);
      std::printf("accepted: ");
      print(k.name, w.watched());
      EXPECT_FALSE(w.watched().result.tripped());
      continue;
    }
    for (const bool only : {true, false}) {
      const ReflexSupervisor::Config config = only ? oscillationOnly(supervisorConfig(c)) : supervisorConfig(c);
      WatchedSim w(c, c, config);
      w.sim.run(0.05);
      w.sim.controller().setJointTarget({degToRad(20.0), degToRad(-30.0), degToRad(15.0)}, 1);
      for (int i = 0; i < 5000 && !w.watched().result.tripped(); ++i) w.sim.step();
      std::printf("refused%s: ", only ? ", oscillation only" : ", every reflex");
      print(k.name, w.watched());
      if (only) {
        EXPECT_EQ(w.watched().result.reflex, Reflex::Oscillation);
        EXPECT_GT(w.watched().result.value, config.oscillation.floor_rad_s);
      } else {
        EXPECT_TRUE(w.watched().result.tripped());
      }
    }
  }
}

}  // namespace
}  // namespace arm
