#include "program_file.hpp"

#include <arm/pose_target_t.hpp>
#include <arm/program_move_t.hpp>
#include <toml++/toml.h>

#include <cmath>
#include <numbers>
#include <set>
#include <fstream>
#include <sstream>

namespace arm::armctl {
namespace {

const std::set<std::string> kTopKeys = {"name", "angles", "speed", "blend_radius", "move"};
const std::set<std::string> kMoveKeys = {"pose", "joints", "arc", "via", "elbow", "speed", "blend_radius", "dwell"};

class Reader {
 public:
  Reader(std::string source, bool rad) : source_(std::move(source)), rad_(rad) {}

  arm::program_t read(const toml::table& top);

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw ProgramFileError(source_ + ": " + where + ": " + why);
  }
  void checkKeys(const toml::table& table, const std::set<std::string>& known, const std::string& where) const {
    for (const auto& [key, value] : table) {
      if (!known.count(std::string(key.str()))) fail(where + std::string(key.str()), "unknown key");
    }
  }
  double number(const toml::node& node, const std::string& where) const {
    const auto value = node.value<double>();
    if (!value || !std::isfinite(*value)) fail(where, "must be a finite number");
    return *value;
  }
  // An array of exactly n numbers.
  void numbers(const toml::node& node, size_t n, double* out, const std::string& where) const {
    const toml::array* array = node.as_array();
    if (!array || array->size() != n) fail(where, "must be an array of " + std::to_string(n) + " numbers");
    for (size_t i = 0; i < n; ++i) out[i] = number(*array->get(i), where + "[" + std::to_string(i) + "]");
  }
  double angle(double value) const { return rad_ ? value : value * std::numbers::pi / 180.0; }
  arm::program_move_t move(const toml::table& table, const std::string& where, double speed, double blend) const;

  std::string source_;
  bool rad_;
};

arm::program_move_t Reader::move(const toml::table& table, const std::string& where, double speed,
                                 double blend) const {
  checkKeys(table, kMoveKeys, where);
  arm::program_move_t m{};
  m.elbow = arm::pose_target_t::ELBOW_DEFAULT;
  m.speed = speed;
  m.blend_radius = blend;
  int targets = 0;
  for (const char* key : {"pose", "joints", "arc"}) targets += table.contains(key) ? 1 : 0;
  if (targets != 1) fail(where.substr(0, where.size() - 1), "needs exactly one of pose, joints or arc");
  if (const toml::node* pose = table.get("pose")) {
    m.kind = arm::program_move_t::POSE;
    numbers(*pose, 3, m.target, where + "pose");
    m.target[2] = angle(m.target[2]);
  } else if (const toml::node* joints = table.get("joints")) {
    m.kind = arm::program_move_t::JOINT;
    numbers(*joints, 3, m.target, where + "joints");
    for (double& q : m.target) q = angle(q);
  } else {
    m.kind = arm::program_move_t::ARC;
    numbers(*table.get("arc"), 3, m.target, where + "arc");
    m.target[2] = angle(m.target[2]);
    const toml::node* via = table.get("via");
    if (!via) fail(where + "via", "an arc needs a via point [x, y] it passes through");
    numbers(*via, 2, m.via, where + "via");
  }
  if (table.contains("via") && m.kind != arm::program_move_t::ARC) fail(where + "via", "only an arc has a via point");
  if (const toml::node* elbow = table.get("elbow")) {
    const auto name = elbow->value<std::string>();
    if (name == "up") m.elbow = arm::pose_target_t::ELBOW_UP;
    else if (name == "down") m.elbow = arm::pose_target_t::ELBOW_DOWN;
    else if (name == "nearest") m.elbow = arm::pose_target_t::ELBOW_NEAREST;
    else if (name != "default") fail(where + "elbow", "must be \"default\", \"up\", \"down\" or \"nearest\"");
  }
  if (const toml::node* s = table.get("speed")) m.speed = number(*s, where + "speed");
  if (const toml::node* b = table.get("blend_radius")) m.blend_radius = number(*b, where + "blend_radius");
  if (const toml::node* d = table.get("dwell")) m.dwell_s = number(*d, where + "dwell");
  if (!(m.speed > 0.0 && m.speed <= 1.0)) fail(where + "speed", "must be in (0, 1], a share of the top speed");
  if (m.blend_radius < 0.0) fail(where + "blend_radius", "must be >= 0");
  if (m.dwell_s < 0.0) fail(where + "dwell", "must be >= 0 seconds");
  return m;
}

arm::program_t Reader::read(const toml::table& top) {
  checkKeys(top, kTopKeys, "");
  arm::program_t program{};
  program.utime = 0;
  if (const toml::node* name = top.get("name")) {
    const auto text = name->value<std::string>();
    if (!text) fail("name", "must be a string");
    program.name = *text;
  }
  if (const toml::node* angles = top.get("angles")) {
    const auto unit = angles->value<std::string>();
    if (unit != "deg" && unit != "rad") fail("angles", "must be \"deg\" or \"rad\"");
    if (rad_ && unit == "deg") fail("angles", "the file says \"deg\", and --rad says radians: drop one");
    rad_ = unit == "rad";
  }
  const double speed = top.contains("speed") ? number(*top.get("speed"), "speed") : 1.0;
  const double blend = top.contains("blend_radius") ? number(*top.get("blend_radius"), "blend_radius") : 0.0;
  const toml::array* moves = top.get_as<toml::array>("move");
  if (!moves || moves->empty()) fail("move", "a program needs at least one [[move]]");
  if (moves->size() > static_cast<size_t>(arm::program_t::MAX_MOVES)) {
    fail("move", "at most " + std::to_string(arm::program_t::MAX_MOVES) + " moves, not " + std::to_string(moves->size()));
  }
  for (size_t i = 0; i < moves->size(); ++i) {
    const toml::table* table = moves->get(i)->as_table();
    const std::string where = "move " + std::to_string(i + 1) + ".";
    if (!table) fail(where, "must be a table ([[move]])");
    program.moves.push_back(move(*table, where, speed, blend));
  }
  program.moves.back().blend_radius = 0.0;  // the program ends at rest
  program.num_moves = static_cast<int32_t>(program.moves.size());
  return program;
}

}  // namespace

arm::program_t parseProgram(const std::string& text, const std::string& source, bool rad) {
  toml::table top;
  try {
    top = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << source << ": line " << e.source().begin.line << ": " << e.description();
    throw ProgramFileError(out.str());
  }
  return Reader(source, rad).read(top);
}

arm::program_t readProgramFile(const std::string& path, bool rad) {
  std::ifstream file(path);
  if (!file) throw ProgramFileError(path + ": cannot read it");
  std::stringstream text;
  text << file.rdbuf();
  return parseProgram(text.str(), path, rad);
}

}  // namespace arm::armctl
