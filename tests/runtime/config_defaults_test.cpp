// arm_config: the built-in defaults, the shipped config/arm.toml equal to them field by field, and
// config/physical-arm.toml.
#include "arm_config/config.hpp"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>

#include "config_test_support.hpp"

namespace arm {
namespace {

constexpr double kPiLiteral = 3.141592653589793;

TEST(ConfigDefaults, AreTheCourseValues) {
  const SystemConfig c = defaults();
  EXPECT_EQ(c.lcm.url, "");
  EXPECT_EQ(c.lcm.channel_prefix, "");
  EXPECT_DOUBLE_EQ(c.loop.rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(c.loop.period_s(), 0.001);
  EXPECT_EQ(c.geometry.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  EXPECT_EQ(c.geometry.tcp_offset_m, 0.0);
  EXPECT_EQ(c.limits.min_rad, JointVector::Constant(-kPiLiteral));
  EXPECT_EQ(c.limits.max_rad, JointVector::Constant(kPiLiteral));

  EXPECT_EQ(c.limits.velocity_max_rad_s, JointVector::Constant(4.0));

  // [dynamics]: the lecture's model, with the lecture's arm also as the rigid body.
  const DynamicsConfig& d = c.dynamics;
  EXPECT_EQ(d.model, DynamicsModelKind::Seed);
  EXPECT_DOUBLE_EQ(d.period_s, 0.001);
  EXPECT_DOUBLE_EQ(d.seed.period_s, 0.001);
  EXPECT_EQ(d.seed.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  EXPECT_EQ(d.seed.link2_mass_kg, 0.5);
  EXPECT_EQ(d.seed.link3_mass_kg, 0.5);
  EXPECT_EQ(d.seed.end_mass_kg, 0.5);
  EXPECT_EQ(d.seed.damping, 0.8);
  EXPECT_EQ(d.seed.gravity_m_s2, 9.81);
  EXPECT_EQ(d.rigid_body.link_lengths_m, (std::array<double, 3>{0.2, 0.2, 0.02}));
  for (int i = 0; i < kNumJoints; ++i) {
    SCOPED_TRACE("link " + std::to_string(i + 1));
    const RigidLink& link = d.rigid_body.links[static_cast<size_t>(i)];
    EXPECT_EQ(link.mass_kg, 0.5);
    EXPECT_EQ(link.com_m, c.geometry.link_lengths_m[static_cast<size_t>(i)]);  // a point mass at the link's end
    EXPECT_EQ(link.inertia_kg_m2, 0.0);
  }
  EXPECT_EQ(d.rigid_body.armature_kg_m2, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.viscous_Nm_s_rad, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.coulomb_Nm, JointVector::Zero());
  EXPECT_EQ(d.rigid_body.coulomb_smoothing_rad_s, 0.01);
  EXPECT_EQ(d.rigid_body.gravity_m_s2, 9.81);
  EXPECT_EQ(d.integrator, RigidBodyIntegrator::RungeKutta4);
  EXPECT_EQ(d.substeps, 4);
  // The default rigid body is the lecture's arm read as point masses (RigidBodyParams::lectureArm).
  const RigidBodyParams lecture = RigidBodyParams::lectureArm({0.2, 0.2, 0.02}, 0.5, 0.5, 0.5, 9.81);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.rigid_body.links[i].mass_kg, lecture.links[i].mass_kg);
    EXPECT_EQ(d.rigid_body.links[i].com_m, lecture.links[i].com_m);
    EXPECT_EQ(d.rigid_body.links[i].inertia_kg_m2, lecture.links[i].inertia_kg_m2);
  }

  EXPECT_EQ(c.plant.initial_position_rad, JointVector::Zero());
  EXPECT_EQ(c.plant.torque_limit_Nm, JointVector::Constant(20.0));
  EXPECT_EQ(c.plant.command_timeout_ms, 50.0);
  EXPECT_EQ(c.plant.lockstep_resend_ms, 20.0);
  EXPECT_EQ(c.plant.status_rate_hz, 10.0);
  // Every deviation is off: the plant is its model exactly.
  const PlantDeviations& dev = c.plant.deviations;
  EXPECT_EQ(dev.payload_kg, 0.0);
  EXPECT_EQ(dev.actuation_delay_us, 0.0);
  EXPECT_EQ(dev.encoder_counts_per_turn, 0);
  EXPECT_EQ(dev.position_noise_rad, 0.0);
  EXPECT_EQ(dev.velocity_noise_rad_s, 0.0);
  EXPECT_EQ(dev.noise_seed, 1);

  const JointControlConfig& jc = c.controller.joint_control;
  EXPECT_EQ(jc.velocity.kp, JointVector(400.0, 300.0, 10.0));
  EXPECT_EQ(jc.velocity.ki, JointVector(100.0, 100.0, 4.0));
  EXPECT_EQ(jc.velocity.torque_max_Nm, JointVector::Constant(20.0));
  EXPECT_EQ(jc.position_kp, JointVector::Constant(50.0));
  EXPECT_EQ(jc.velocity_max_rad_s, JointVector::Constant(2.0));
  for (const ProfileLimits* p : {&c.controller.pose_trajectory, &c.controller.joint_trajectory}) {
    EXPECT_EQ(p->max_velocity, 1.0);
    EXPECT_EQ(p->acceleration, 0.5);
    EXPECT_EQ(p->deceleration, 0.5);
  }
  EXPECT_EQ(c.controller.default_elbow, ElbowChoice::Up);
  EXPECT_EQ(c.controller.reached.position_m, 0.001);
  EXPECT_EQ(c.controller.reached.angle_rad, 0.002);
  EXPECT_EQ(c.controller.reached.velocity_rad_s, 0.01);
  EXPECT_EQ(c.controller.status_rate_hz, 20.0);
  EXPECT_EQ(c.controller.rejected_display_s, 1.0);
  EXPECT_EQ(c.controller.path_check_samples, 200);
  EXPECT_EQ(c.controller.state_timeout_ms, 50.0);
  EXPECT_EQ(c.controller.law, ControlLaw::Lecture);
  EXPECT_STREQ(toString(c.controller.law), "lecture");
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 0);
  EXPECT_FALSE(c.controller.allow_unstable);
  EXPECT_EQ(c.controller.computed_torque.position_bandwidth_hz, JointVector::Constant(4.0));
  EXPECT_EQ(c.controller.computed_torque.velocity_bandwidth_hz, JointVector::Constant(20.0));
  EXPECT_EQ(c.controller.computed_torque.integral_bandwidth_hz, JointVector::Constant(2.0));
  EXPECT_EQ(c.safety.on_limit, LimitPolicy::Clamp);
  EXPECT_EQ(c.safety.conflict_window_ms, 100.0);
  // Off without the key, as in config/arm.toml: the deployments and config/physical-arm.toml ask for "auto".
  EXPECT_EQ(c.realtime.mode, RealtimeMode::Off);
  EXPECT_EQ(c.realtime.priority, 80);
  EXPECT_EQ(c.realtime.cpu, -1);
  EXPECT_EQ(c.realtime.plant_cpu, -1);
  EXPECT_EQ(c.realtime.controller_cpu, -1);
  EXPECT_EQ(c.realtime.bridge_cpu, -1);
}

TEST(ConfigDefaults, ShippedFileEqualsBuiltInDefaultsFieldByField) {
  const SystemConfig from_file = loadConfigFile(ARM_DEFAULT_CONFIG);
  EXPECT_EQ(differences(from_file, defaults()), std::set<std::string>{})
      << "fields that differ: " << joined(differences(from_file, defaults()));
}

TEST(ConfigDefaults, FieldComparisonSeesEveryOverride) {
  // The comparison above is only as good as its field list: a change to one key shows up as that field.
  SystemConfig changed = defaults();
  changed.controller.reached.velocity_rad_s = 0.5;
  changed.dynamics.seed.gravity_m_s2 = 1.62;
  changed.dynamics.rigid_body.links[2].inertia_kg_m2 = 1e-6;
  changed.plant.deviations.noise_seed = 9;
  EXPECT_EQ(differences(changed, defaults()),
            (std::set<std::string>{"controller.reached.velocity_rad_s", "dynamics.seed.gravity_m_s2",
                                   "dynamics.rigid_body.links[2].inertia_kg_m2", "plant.deviations.noise_seed"}));
}

TEST(ConfigDefaults, PhysicalArmFileParses) {
  const SystemConfig c = loadConfigFile(ARM_PHYSICAL_CONFIG);
  EXPECT_EQ(c.dynamics.model, DynamicsModelKind::RigidBody);
  EXPECT_STREQ(toString(c.dynamics.model), "rigid_body");
  EXPECT_EQ(c.controller.law, ControlLaw::ComputedTorque);
  EXPECT_STREQ(toString(c.controller.law), "computed_torque");
  EXPECT_EQ(c.plant.deviations.actuation_delay_us, 1000.0);
  EXPECT_EQ(c.controller.worst_case_delay_ticks, 2);
  // Its friction is the lecture's damping read as a joint torque, b L^2, and a little Coulomb friction.
  const DynamicsConfig& d = c.dynamics;
  for (int i = 0; i < kNumJoints; ++i) {
    const double length = c.geometry.link_lengths_m[static_cast<size_t>(i)];
    EXPECT_DOUBLE_EQ(d.rigid_body.viscous_Nm_s_rad[i], d.seed.damping * length * length) << "joint " << i + 1;
  }
  EXPECT_EQ(d.rigid_body.coulomb_Nm, JointVector(0.02, 0.02, 0.0005));
  // Actuators sized to the arm, the same in the plant, the bridge and the controller.
  EXPECT_EQ(c.plant.torque_limit_Nm, JointVector(10.0, 5.0, 0.5));
  EXPECT_EQ(c.can.torque_limits_Nm, c.plant.torque_limit_Nm);
  EXPECT_EQ(c.controller.joint_control.velocity.torque_max_Nm, c.plant.torque_limit_Nm);
  // Everything else is the default: the file says only what makes it the physical arm.
  EXPECT_EQ(differences(c, defaults()),
            (std::set<std::string>{"dynamics.model", "dynamics.rigid_body.viscous_Nm_s_rad",
                                   "dynamics.rigid_body.coulomb_Nm", "plant.deviations.actuation_delay_us",
                                   "controller.law", "controller.worst_case_delay_ticks", "plant.torque_limit_Nm",
                                   "can.torque_limits_Nm", "controller.joint_control.velocity.torque_max_Nm",
                                   "realtime.mode", "realtime.plant_cpu", "realtime.controller_cpu"}))
      << joined(differences(c, defaults()));
  EXPECT_EQ(c.realtime.mode, RealtimeMode::Auto);  // real time where the machine allows it
  EXPECT_EQ(c.realtime.forProcess("arm-plant").cpu, 0);  // the plant (or the bridge) and the controller apart
  EXPECT_EQ(c.realtime.forProcess("arm-controller").cpu, 1);
  EXPECT_EQ(c.realtime.forProcess("arm-bridge").cpu, -1);
}

}  // namespace
}  // namespace arm
