#include "identified_config.hpp"

#include <fmt/format.h>

#include <sstream>

namespace arm::armctl {
namespace {

// A table header's name: "[dynamics.rigid_body]  # x" -> "dynamics.rigid_body"; "" when the line is no header.
std::string headerName(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t");
  if (first == std::string::npos || line[first] != '[') return "";
  const bool array = line.compare(first, 2, "[[") == 0;
  const size_t open = first + (array ? 2 : 1);
  const size_t close = line.find(']', open);
  if (close == std::string::npos) return "";
  std::string name = line.substr(open, close - open);
  const size_t a = name.find_first_not_of(" \t"), b = name.find_last_not_of(" \t");
  return a == std::string::npos ? "" : name.substr(a, b - a + 1);
}

bool isDynamics(const std::string& name) { return name == "dynamics" || name.rfind("dynamics.", 0) == 0; }

std::string triple(double a, double b, double c) { return fmt::format("[{}, {}, {}]", a, b, c); }

}  // namespace

std::string withoutDynamicsTables(const std::string& original) {
  std::istringstream in(original);
  std::string out, line;
  bool in_dynamics = false, at_root = true;
  while (std::getline(in, line)) {
    const std::string header = headerName(line);
    if (!header.empty()) {
      at_root = false;
      in_dynamics = isDynamics(header);
    }
    const size_t first = line.find_first_not_of(" \t");
    const bool root_dynamics_key = at_root && first != std::string::npos && line.compare(first, 9, "dynamics.") == 0;
    if (in_dynamics || root_dynamics_key) continue;
    out += line + "\n";
  }
  // No run of blank lines where the tables were.
  while (out.size() >= 2 && out.compare(out.size() - 2, 2, "\n\n") == 0) out.pop_back();
  return out;
}

std::string identifiedConfigText(const std::string& original, const RigidBodyParams& p, int substeps,
                                 const std::vector<std::string>& comments) {
  std::string text = withoutDynamicsTables(original);
  if (!text.empty()) text += "\n";
  for (const std::string& comment : comments) text += "# " + comment + "\n";
  const auto& l = p.links;
  text += "[dynamics]\nmodel = \"rigid_body\"\n";
  text += fmt::format("gravity_m_s2 = {}\n\n[dynamics.rigid_body]\n", p.gravity_m_s2);
  text += "link_mass_kg = " + triple(l[0].mass_kg, l[1].mass_kg, l[2].mass_kg) + "\n";
  text += fmt::format("link_com_m = [[{}, {}], [{}, {}], [{}, {}]]  # [along, across] the link\n", l[0].com_m,
                      l[0].com_y_m, l[1].com_m, l[1].com_y_m, l[2].com_m, l[2].com_y_m);
  text += "link_inertia_kg_m2 = " + triple(l[0].inertia_kg_m2, l[1].inertia_kg_m2, l[2].inertia_kg_m2) +
          "  # about each centre of mass\n";
  auto joints = [](const JointVector& v) { return triple(v[0], v[1], v[2]); };
  text += "armature_kg_m2 = " + joints(p.armature_kg_m2) + "\n";
  text += "viscous_friction_Nm_s_rad = " + joints(p.viscous_Nm_s_rad) + "\n";
  text += "coulomb_friction_Nm = " + joints(p.coulomb_Nm) + "\n";
  text += fmt::format("coulomb_smoothing_rad_s = {}\nintegrator = \"rk4\"\nsubsteps = {}\n", p.coulomb_smoothing_rad_s,
                      substeps);
  return text;
}

}  // namespace arm::armctl
