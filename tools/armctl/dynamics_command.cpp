// armctl dynamics: the terms of the config's dynamic model at one state, M(q) a + C(q, w) w + g(q) + f(w) = tau,
// and the acceleration a given torque produces. For people, or as JSON in SI units.
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "arm_math/angles.hpp"
#include "arm_math/dynamics_config.hpp"
#include "armctl.hpp"

namespace arm::armctl {
namespace {

struct DynamicsTerms {
  std::string model;
  JointMatrix mass_matrix = JointMatrix::Zero();
  JointVector coriolis = JointVector::Zero();  // C(q, w) w
  JointVector gravity = JointVector::Zero();   // g(q)
  JointVector friction = JointVector::Zero();  // f(w)
};

// Through the model's own interface, so that every model answers the same way: gravity is the bias at rest,
// the velocity terms are what the speed adds to it (C(q, w) w), friction apart.
DynamicsTerms termsOf(const DynamicsModel& model, const JointVector& q, const JointVector& w) {
  DynamicsTerms t;
  t.model = model.name();
  t.mass_matrix = model.massMatrix(q);
  t.gravity = model.motionBias(q, JointVector::Zero());
  t.coriolis = model.motionBias(q, w) - t.gravity;
  t.friction = model.friction(w);
  return t;
}

JointVector tripleArg(const std::vector<double>& values, double scale) {
  if (values.empty()) return JointVector::Zero();
  return JointVector(values[0], values[1], values[2]) * scale;
}

// Keys in the order a reader wants them: the state, then the terms, then the result.
using Json = nlohmann::ordered_json;

Json jsonOf(const JointVector& v) { return {v[0], v[1], v[2]}; }

std::string row(const JointVector& v, const char* format = "{:12.6g}") {
  std::string out;
  for (int i = 0; i < kNumJoints; ++i) out += fmt::format(fmt::runtime(format), v[i]);
  return out;
}

}  // namespace

int dynamics(const Options& options) {
  const SystemConfig config = resolveConfig(options.common);
  const std::unique_ptr<DynamicsModel> model = makeDynamicsModel(config.dynamics);
  const double angle_unit = angleArg(options, 1.0);  // 1 with --rad, pi / 180 without
  const JointVector q{angleArg(options, options.values[0]), angleArg(options, options.values[1]),
                      angleArg(options, options.values[2])};
  const JointVector w = tripleArg(options.velocity, angle_unit);
  const JointVector torque = tripleArg(options.torque, 1.0);  // N m, whatever the angle unit
  const DynamicsTerms t = termsOf(*model, q, w);
  const JointVector acceleration = t.mass_matrix.llt().solve(torque - t.coriolis - t.gravity - t.friction);

  if (options.json) {
    Json mass = Json::array();
    for (int i = 0; i < kNumJoints; ++i) mass.push_back(jsonOf(t.mass_matrix.row(i).transpose()));
    const Json out = {{"model", t.model},
                      {"q", jsonOf(q)},
                      {"velocity", jsonOf(w)},
                      {"torque", jsonOf(torque)},
                      {"mass_matrix", mass},
                      {"coriolis", jsonOf(t.coriolis)},
                      {"gravity", jsonOf(t.gravity)},
                      {"friction", jsonOf(t.friction)},
                      {"acceleration", jsonOf(acceleration)}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const JointVector q_deg = q * (180.0 / kPi);
  const JointVector w_deg = w * (180.0 / kPi);
  std::cout << fmt::format("Dynamics of the '{}' model (M(q) a + C(q, w) w + g(q) + f(w) = tau):\n", t.model);
  std::cout << fmt::format("  {:<28}{:>12}{:>12}{:>12}\n", "", "joint 1", "joint 2", "joint 3");
  std::cout << fmt::format("  {:<28}{}\n", "q [deg]", row(q_deg));
  std::cout << fmt::format("  {:<28}{}\n", "q [rad]", row(q));
  std::cout << fmt::format("  {:<28}{}\n", "w [deg/s]", row(w_deg));
  std::cout << fmt::format("  {:<28}{}\n", "tau [N m]", row(torque));
  for (int i = 0; i < kNumJoints; ++i) {
    std::cout << fmt::format("  {:<28}{}\n", i == 0 ? "M(q) [N m per rad/s^2]" : "",
                             row(t.mass_matrix.row(i).transpose()));
  }
  std::cout << fmt::format("  {:<28}{}\n", "C(q, w) w [N m]", row(t.coriolis));
  std::cout << fmt::format("  {:<28}{}\n", "g(q) [N m]", row(t.gravity));
  std::cout << fmt::format("  {:<28}{}\n", "friction f(w) [N m]", row(t.friction));
  std::cout << fmt::format("  {:<28}{}\n", "a [rad/s^2]", row(acceleration));
  std::cout << fmt::format("  {:<28}{}\n", "a [deg/s^2]", row(acceleration * (180.0 / kPi)));
  if (t.model == "seed") {
    std::cout << "  (seed: the lecture's per-joint model; M is diag(M_i L_i), not an inertia, and C is 0)\n";
  }
  return 0;
}

}  // namespace arm::armctl
