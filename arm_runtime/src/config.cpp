#include "arm_runtime/config.hpp"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <sched.h>
#include <toml++/toml.h>

#include "arm_math/angles.hpp"
#include "arm_math/inertia_survey.hpp"

namespace arm {
namespace {

std::string show(const toml::node& node) {
  std::ostringstream out;
  if (const auto* s = node.as_string()) {
    out << '"' << s->get() << '"';
  } else if (const auto* a = node.as_array()) {
    out << *a;
  } else if (const auto* t = node.as_table()) {
    out << "a table";
    (void)t;
  } else if (const auto* f = node.as_floating_point()) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, f->get()).ptr;  // shortest exact form: -0.2
    const std::string_view shown(text, static_cast<size_t>(end - text));
    out << shown;
    if (shown.find_first_of(".eEni") == std::string_view::npos) out << ".0";  // 0.0, not 0: it was a float
  } else {
    node.visit([&out](const auto& value) { out << value; });
  }
  return out.str();
}

[[noreturn]] void fail(const std::string& key, const toml::node& node, const std::string& expected) {
  throw ConfigError("config key '" + key + "': expected " + expected + ", got " + show(node));
}

using Check = std::function<bool(double)>;
const Check kAny = [](double v) { return std::isfinite(v); };
const Check kPositive = [](double v) { return std::isfinite(v) && v > 0.0; };
const Check kNonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };

// Reads one table, remembering which keys were used so that any other key is reported.
class TableReader {
 public:
  TableReader(const toml::table* table, std::string path) : table_(table), path_(std::move(path)) {}

  TableReader section(const std::string& key) {
    const toml::node* node = find(key);
    if (node == nullptr) return TableReader(nullptr, name(key));
    if (!node->is_table()) fail(name(key), *node, "a table");
    return TableReader(node->as_table(), name(key));
  }

  void number(const std::string& key, double& out, const Check& check, const std::string& expected) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    out = toNumber(name(key), *node, check, expected);
  }

  void integer(const std::string& key, int& out, int min, int max) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const auto* value = node->as_integer();
    const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (value == nullptr || value->get() < min || value->get() > max) fail(name(key), *node, range);
    out = static_cast<int>(value->get());
  }

  void joints(const std::string& key, JointVector& out, const Check& check, const std::string& expected) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const auto* array = node->as_array();
    const std::string what = "an array of " + std::to_string(kNumJoints) + " numbers, each " + expected;
    if (array == nullptr || array->size() != static_cast<size_t>(kNumJoints)) fail(name(key), *node, what);
    for (int i = 0; i < kNumJoints; ++i) {
      out[i] = toNumber(name(key) + "[" + std::to_string(i) + "]", *array->get(static_cast<size_t>(i)), check,
                        expected);
    }
  }

  void integers(const std::string& key, std::array<int, kNumJoints>& out, const std::function<bool(int64_t)>& check,
                const std::string& expected) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    const auto* array = node->as_array();
    const std::string what = "an array of " + std::to_string(kNumJoints) + " integers, each " + expected;
    if (array == nullptr || array->size() != static_cast<size_t>(kNumJoints)) fail(name(key), *node, what);
    for (int i = 0; i < kNumJoints; ++i) {
      const toml::node& element = *array->get(static_cast<size_t>(i));
      const auto* value = element.as_integer();
      if (value == nullptr || !check(value->get())) fail(name(key) + "[" + std::to_string(i) + "]", element, expected);
      out[static_cast<size_t>(i)] = static_cast<int>(value->get());
    }
  }

  void joints(const std::string& key, std::array<double, kNumJoints>& out, const Check& check,
              const std::string& expected) {
    JointVector v(out[0], out[1], out[2]);
    joints(key, v, check, expected);
    out = {v[0], v[1], v[2]};
  }

  // A key that an older version read here: say where it went instead of only "not a known setting".
  void moved(const std::string& key, const std::string& new_key) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    throw ConfigError("config key '" + name(key) + "' (value " + show(*node) + ") has moved: it is now '" + new_key +
                      "'");
  }

  void flag(const std::string& key, bool& out) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_boolean()) fail(name(key), *node, "true or false");
    out = node->as_boolean()->get();
  }

  void text(const std::string& key, std::string& out) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    if (!node->is_string()) fail(name(key), *node, "a string");
    out = node->as_string()->get();
  }

  template <class Enum>
  void choice(const std::string& key, Enum& out, const std::vector<std::pair<std::string, Enum>>& options) {
    const toml::node* node = find(key);
    if (node == nullptr) return;
    std::string expected = "one of";
    for (const auto& [label, value] : options) {
      expected += " \"" + label + "\"";
      if (node->is_string() && node->as_string()->get() == label) {
        out = value;
        return;
      }
    }
    fail(name(key), *node, expected);
  }

  // Every key of this table must have been read.
  void rejectUnknownKeys() const {
    if (table_ == nullptr) return;
    for (const auto& [key, node] : *table_) {
      const std::string k(key.str());
      if (used_.count(k) == 0) {
        throw ConfigError("config key '" + name(k) + "' is not a known setting (value " + show(node) + ")");
      }
    }
  }

  std::string name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const toml::node* find(const std::string& key) {
    used_.insert(key);
    return table_ == nullptr ? nullptr : table_->get(key);
  }

  static double toNumber(const std::string& key, const toml::node& node, const Check& check,
                         const std::string& expected) {
    double value = 0.0;
    if (const auto* i = node.as_integer()) {
      value = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      value = f->get();
    } else {
      fail(key, node, expected);
    }
    if (!check(value)) fail(key, node, expected);
    return value;
  }

  const toml::table* table_;
  std::string path_;
  std::set<std::string> used_;
};

void mergeInto(toml::table& target, const toml::table& source) {
  for (const auto& [key, node] : source) {
    auto* existing = target.get(key);
    if (existing != nullptr && existing->is_table() && node.is_table()) {
      mergeInto(*existing->as_table(), *node.as_table());
    } else {
      target.insert_or_assign(key, node);
    }
  }
}

std::string text(double value) {
  char out[32];
  std::snprintf(out, sizeof out, "%.6g", value);
  return out;
}

// The rigid body must be simulable: M(q) invertible in every configuration, and the friction no stiffer than
// RK4 takes at the substep (it is stable on the real axis for h lambda < 2.78).
void checkRigidBody(const DynamicsConfig& d) {
  const auto model = makeDynamicsModel(d);
  const InertiaSurvey survey = surveyInertia(*model);
  const std::string where = "q2 " + text(survey.worst_q[1] * 180.0 / kPi) + " deg, q3 " +
                            text(survey.worst_q[2] * 180.0 / kPi) + " deg";
  if (!survey.positiveDefinite()) {
    throw ConfigError("config section 'dynamics.rigid_body' (link_mass_kg, link_com_m, link_inertia_kg_m2, "
                      "armature_kg_m2): the mass matrix is singular at " + where + " (smallest eigenvalue " +
                      text(survey.smallest_eigenvalue) + " kg m^2): some joint moves no inertia there; give it "
                      "armature, or the links beyond it an inertia or a mass off the joint's axis");
  }
  const RigidBodyParams& r = d.rigid_body;
  const double h = d.period_s / d.substeps;
  for (int i = 0; i < kNumJoints; ++i) {
    const double stiffness = (r.viscous_Nm_s_rad[i] + r.coulomb_Nm[i] / r.coulomb_smoothing_rad_s) *
                             survey.largest_inverse_inertia[i];
    if (h * stiffness > 2.0) {
      throw ConfigError("config keys 'dynamics.rigid_body.coulomb_smoothing_rad_s' (" +
                        text(r.coulomb_smoothing_rad_s) + ") and 'substeps' (" + std::to_string(d.substeps) +
                        "): joint " + std::to_string(i + 1) + "'s friction changes its speed at " + text(stiffness) +
                        " /s, too stiff for RK4 at a substep of " + text(h * 1e6) +
                        " us (needs h * rate < 2); raise the smoothing or the substeps");
    }
  }
}

// Explicit Euler on the seed model's damping term is stable for b L dT / M < 2.
void checkSeed(const SeedModelConfig& seed) {
  const SeedModel model(seed);
  for (int i = 0; i < kNumJoints; ++i) {
    const double factor = seed.damping * seed.link_lengths_m[static_cast<size_t>(i)] * seed.period_s /
                          model.lumpedMass_kg()[i];
    if (factor >= 2.0) {
      throw ConfigError("config key 'dynamics.seed.damping': " + text(seed.damping) + " makes joint " +
                        std::to_string(i + 1) + "'s explicit Euler step unstable (b L dT / M = " + text(factor) +
                        ", must be below 2)");
    }
  }
}

// [dynamics]: the model and the arm's physical parameters. Lengths come from [arm], the period from [loop].
void readDynamics(TableReader dynamics, SystemConfig& config) {
  const std::string positive = "a positive number";
  const std::string non_negative = "a number >= 0";
  DynamicsConfig& d = config.dynamics;
  dynamics.choice<DynamicsModelKind>("model", d.model,
                                     {{"seed", DynamicsModelKind::Seed}, {"rigid_body", DynamicsModelKind::RigidBody}});
  double gravity = d.seed.gravity_m_s2;
  dynamics.number("gravity_m_s2", gravity, kAny, "a finite number");

  TableReader seed = dynamics.section("seed");
  seed.number("link2_mass_kg", d.seed.link2_mass_kg, kPositive, positive);
  seed.number("link3_mass_kg", d.seed.link3_mass_kg, kPositive, positive);
  seed.number("end_mass_kg", d.seed.end_mass_kg, kPositive, positive);
  seed.number("damping", d.seed.damping, kNonNegative, non_negative);
  seed.rejectUnknownKeys();

  TableReader rigid = dynamics.section("rigid_body");
  RigidBodyParams& r = d.rigid_body;
  const auto& lengths = config.geometry.link_lengths_m;
  // By default each link's mass sits at its end: the lecture's point masses.
  JointVector mass(r.links[0].mass_kg, r.links[1].mass_kg, r.links[2].mass_kg);
  JointVector com(lengths[0], lengths[1], lengths[2]);
  JointVector inertia(r.links[0].inertia_kg_m2, r.links[1].inertia_kg_m2, r.links[2].inertia_kg_m2);
  rigid.joints("link_mass_kg", mass, kNonNegative, non_negative);
  rigid.joints("link_com_m", com, kNonNegative, non_negative);
  rigid.joints("link_inertia_kg_m2", inertia, kNonNegative, non_negative);
  rigid.joints("armature_kg_m2", r.armature_kg_m2, kNonNegative, non_negative);
  rigid.joints("viscous_friction_Nm_s_rad", r.viscous_Nm_s_rad, kNonNegative, non_negative);
  rigid.joints("coulomb_friction_Nm", r.coulomb_Nm, kNonNegative, non_negative);
  rigid.number("coulomb_smoothing_rad_s", r.coulomb_smoothing_rad_s, kPositive, positive);
  rigid.choice<RigidBodyIntegrator>("integrator", d.integrator, {{"rk4", RigidBodyIntegrator::RungeKutta4}});
  rigid.integer("substeps", d.substeps, 1, 1000);
  rigid.rejectUnknownKeys();
  dynamics.rejectUnknownKeys();
  for (int i = 0; i < kNumJoints; ++i) {
    r.links[static_cast<size_t>(i)] = {mass[i], com[i], inertia[i]};
    if (com[i] > lengths[static_cast<size_t>(i)]) {
      throw ConfigError("config key 'dynamics.rigid_body.link_com_m[" + std::to_string(i) + "]': expected at most the " +
                        "link's length " + std::to_string(lengths[static_cast<size_t>(i)]) + " m, got " +
                        std::to_string(com[i]));
    }
  }
  d.period_s = config.loop.period_s();
  d.seed.period_s = d.period_s;
  d.seed.link_lengths_m = lengths;
  d.seed.gravity_m_s2 = gravity;
  r.link_lengths_m = lengths;
  r.gravity_m_s2 = gravity;
  if (d.model == DynamicsModelKind::RigidBody) checkRigidBody(d);
  if (d.model == DynamicsModelKind::Seed) checkSeed(d.seed);
}

void readConfig(const toml::table& root, SystemConfig& config) {
  TableReader top(&root, "");
  const std::string positive = "a positive number";
  const std::string non_negative = "a number >= 0";
  const std::string finite = "a finite number";

  TableReader lcm = top.section("lcm");
  lcm.text("url", config.lcm.url);
  lcm.text("channel_prefix", config.lcm.channel_prefix);
  lcm.rejectUnknownKeys();

  TableReader loop = top.section("loop");
  loop.number("rate_hz", config.loop.rate_hz, kPositive, positive);
  loop.rejectUnknownKeys();

  TableReader arm = top.section("arm");
  arm.joints("link_lengths_m", config.geometry.link_lengths_m, kPositive, positive);
  arm.number("tcp_offset_m", config.geometry.tcp_offset_m, kNonNegative, non_negative);
  arm.joints("joint_min_rad", config.limits.min_rad, kAny, finite);
  arm.joints("joint_max_rad", config.limits.max_rad, kAny, finite);
  arm.joints("joint_velocity_max_rad_s", config.limits.velocity_max_rad_s, kPositive, positive);
  for (int i = 0; i < kNumJoints; ++i) {
    if (!(config.limits.min_rad[i] < config.limits.max_rad[i])) {
      throw ConfigError("config keys 'arm.joint_min_rad' and 'arm.joint_max_rad': joint " + std::to_string(i + 1) +
                        " has min " + std::to_string(config.limits.min_rad[i]) + " >= max " +
                        std::to_string(config.limits.max_rad[i]));
    }
  }
  arm.rejectUnknownKeys();

  readDynamics(top.section("dynamics"), config);

  TableReader plant = top.section("plant");
  plant.moved("model", "dynamics.model");
  plant.moved("gravity_m_s2", "dynamics.gravity_m_s2");
  for (const char* key : {"link2_mass_kg", "link3_mass_kg", "end_mass_kg", "damping"}) {
    plant.moved(key, std::string("dynamics.seed.") + key);
  }
  plant.joints("initial_position_rad", config.plant.initial_position_rad, kAny, finite);
  plant.joints("torque_limit_Nm", config.plant.torque_limit_Nm, kPositive, positive);
  plant.number("command_timeout_ms", config.plant.command_timeout_ms, kPositive, positive);
  plant.number("lockstep_resend_ms", config.plant.lockstep_resend_ms, kPositive, positive);
  plant.number("status_rate_hz", config.plant.status_rate_hz, kPositive, positive);
  PlantDeviations& deviations = config.plant.deviations;
  plant.number("payload_kg", deviations.payload_kg, kNonNegative, non_negative);
  plant.number("actuation_delay_us", deviations.actuation_delay_us, kNonNegative, non_negative);
  plant.integer("encoder_counts_per_turn", deviations.encoder_counts_per_turn, 0, 1 << 30);
  plant.number("position_noise_rad", deviations.position_noise_rad, kNonNegative, non_negative);
  plant.number("velocity_noise_rad_s", deviations.velocity_noise_rad_s, kNonNegative, non_negative);
  plant.integer("noise_seed", deviations.noise_seed, 0, std::numeric_limits<int>::max());
  const double max_delay_us = kMaxActuationDelayTicks * config.loop.period_s() * 1e6;
  if (deviations.actuation_delay_us > max_delay_us) {
    throw ConfigError("config key 'plant.actuation_delay_us': expected at most " +
                      std::to_string(kMaxActuationDelayTicks) + " ticks (" +
                      std::to_string(max_delay_us) + " us), got " + std::to_string(deviations.actuation_delay_us));
  }
  TableReader emulator = plant.section("can");
  emulator.number("heartbeat_rate_hz", config.plant.can.heartbeat_rate_hz, kPositive, positive);
  emulator.number("encoder_rate_hz", config.plant.can.encoder_rate_hz, kPositive, positive);
  emulator.number("watchdog_timeout_ms", config.plant.can.watchdog_timeout_ms, kPositive, positive);
  emulator.rejectUnknownKeys();
  plant.rejectUnknownKeys();

  TableReader controller = top.section("controller");
  controller.choice<ControlLaw>("law", config.controller.law,
                                {{"lecture", ControlLaw::Lecture}, {"computed_torque", ControlLaw::ComputedTorque}});
  controller.integer("worst_case_delay_ticks", config.controller.worst_case_delay_ticks, 0, 50);
  controller.flag("allow_unstable", config.controller.allow_unstable);
  TableReader computed_torque = controller.section("computed_torque");
  ComputedTorqueConfig& ct = config.controller.computed_torque;
  computed_torque.joints("position_bandwidth_hz", ct.position_bandwidth_hz, kPositive, positive);
  computed_torque.joints("velocity_bandwidth_hz", ct.velocity_bandwidth_hz, kPositive, positive);
  computed_torque.joints("integral_bandwidth_hz", ct.integral_bandwidth_hz, kPositive, positive);
  computed_torque.rejectUnknownKeys();
  JointControlConfig& jc = config.controller.joint_control;
  controller.joints("velocity_kp", jc.velocity.kp, kNonNegative, non_negative);
  controller.joints("velocity_ki", jc.velocity.ki, kNonNegative, non_negative);
  controller.joints("torque_max_Nm", jc.velocity.torque_max_Nm, kPositive, positive);
  controller.joints("position_kp", jc.position_kp, kNonNegative, non_negative);
  controller.joints("velocity_max_rad_s", jc.velocity_max_rad_s, kPositive, positive);
  controller.choice<ElbowChoice>("elbow", config.controller.default_elbow,
                                 {{"up", ElbowChoice::Up}, {"down", ElbowChoice::Down},
                                  {"nearest", ElbowChoice::Nearest}});
  controller.number("status_rate_hz", config.controller.status_rate_hz, kPositive, positive);
  controller.number("rejected_display_s", config.controller.rejected_display_s, kNonNegative, non_negative);
  controller.integer("path_check_samples", config.controller.path_check_samples, 2, 100000);
  controller.number("state_timeout_ms", config.controller.state_timeout_ms, kPositive, positive);
  if (!(config.controller.state_timeout_ms > config.plant.lockstep_resend_ms)) {
    throw ConfigError("config key 'controller.state_timeout_ms': " + std::to_string(config.controller.state_timeout_ms) +
                      " must exceed plant.lockstep_resend_ms (" + std::to_string(config.plant.lockstep_resend_ms) +
                      "), or a lockstep plant waiting for a lost command would look stale");
  }
  for (const auto& [key, limits] : {std::pair{"pose_trajectory", &config.controller.pose_trajectory},
                                    std::pair{"joint_trajectory", &config.controller.joint_trajectory}}) {
    TableReader trajectory = controller.section(key);
    trajectory.number("max_velocity", limits->max_velocity, kPositive, positive);
    trajectory.number("acceleration", limits->acceleration, kPositive, positive);
    trajectory.number("deceleration", limits->deceleration, kPositive, positive);
    trajectory.rejectUnknownKeys();
  }
  TableReader reached = controller.section("reached");
  reached.number("position_tolerance_m", config.controller.reached.position_m, kPositive, positive);
  reached.number("angle_tolerance_rad", config.controller.reached.angle_rad, kPositive, positive);
  reached.number("velocity_tolerance_rad_s", config.controller.reached.velocity_rad_s, kPositive, positive);
  reached.rejectUnknownKeys();
  controller.rejectUnknownKeys();

  TableReader can = top.section("can");
  can.text("interface", config.can.interface);
  can.number("bitrate_bps", config.can.bitrate_bps, kPositive, positive);
  can.choice<std::string>("protocol", config.can.protocol, {{"odrive", "odrive"}});
  can.integers("node_ids", config.can.node_ids, [](int64_t v) { return v >= 0 && v <= 0x3F; },
               "a node id in [0, 63]");
  can.joints("gear_ratios", config.can.gear_ratios, kPositive, positive);
  can.integers("directions", config.can.directions, [](int64_t v) { return v == 1 || v == -1; }, "1 or -1");
  can.joints("zero_offsets_turns", config.can.zero_offsets_turns, kAny, finite);
  can.joints("torque_limits_Nm", config.can.torque_limits_Nm, kPositive, positive);
  for (int i = 0; i < kNumJoints; ++i) {
    for (int j = i + 1; j < kNumJoints; ++j) {
      if (config.can.node_ids[static_cast<size_t>(i)] == config.can.node_ids[static_cast<size_t>(j)]) {
        throw ConfigError("config key 'can.node_ids': joints " + std::to_string(i + 1) + " and " +
                          std::to_string(j + 1) + " share node id " +
                          std::to_string(config.can.node_ids[static_cast<size_t>(i)]) + "; each needs its own");
      }
    }
  }
  can.rejectUnknownKeys();

  TableReader bridge = top.section("bridge");
  bridge.number("command_timeout_ms", config.bridge.command_timeout_ms, kPositive, positive);
  bridge.number("idle_timeout_ms", config.bridge.idle_timeout_ms, kPositive, positive);
  bridge.number("encoder_timeout_ms", config.bridge.encoder_timeout_ms, kPositive, positive);
  bridge.number("heartbeat_timeout_ms", config.bridge.heartbeat_timeout_ms, kPositive, positive);
  bridge.number("startup_timeout_ms", config.bridge.startup_timeout_ms, kPositive, positive);
  bridge.number("status_rate_hz", config.bridge.status_rate_hz, kPositive, positive);
  bridge.rejectUnknownKeys();

  TableReader safety = top.section("safety");
  safety.choice<LimitPolicy>("on_limit", config.safety.on_limit,
                             {{"clamp", LimitPolicy::Clamp}, {"refuse", LimitPolicy::Refuse}});
  safety.number("conflict_window_ms", config.safety.conflict_window_ms, kPositive, positive);
  safety.rejectUnknownKeys();
  TableReader realtime = top.section("realtime");
  realtime.flag("enabled", config.realtime.enabled);
  realtime.integer("priority", config.realtime.priority, 1, 99);
  realtime.integer("cpu", config.realtime.cpu, -1, CPU_SETSIZE - 1);
  realtime.rejectUnknownKeys();

  top.rejectUnknownKeys();
}

}  // namespace

const char* toString(ControlLaw law) {
  switch (law) {
    case ControlLaw::Lecture: return "lecture";
    case ControlLaw::ComputedTorque: return "computed_torque";
  }
  return "unknown";
}

SystemConfig parseConfig(const std::string& toml_text, const std::string& source_name,
                         const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw ConfigError(out.str());
  }
  for (const std::string& line : overrides) {
    try {
      mergeInto(root, toml::parse(line, std::string_view{"--set"}));
    } catch (const toml::parse_error& e) {
      throw ConfigError("--set '" + line + "': expected key = value in TOML, e.g. loop.rate_hz = 500 (" +
                        std::string(e.description()) + ")");
    }
  }
  SystemConfig config;
  readConfig(root, config);
  return config;
}

SystemConfig loadConfigFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream file(path);
  if (!file) throw ConfigError("--config '" + path + "': cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  return parseConfig(text.str(), path, overrides);
}

}  // namespace arm
