#include "identify_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace arm::armctl {
namespace {

std::vector<double> three(const JointVector& v) { return {v[0], v[1], v[2]}; }

// A bound met at no cost to the fit (the base parameters as fitted, to a thousandth of their standard deviation)
// sits where the config put a parameter the torques cannot see, such as a point mass's zero inertia: it is the
// config's value, not something the data pushed against.
constexpr double kFreeShiftStd = 1e-3;
bool boundsCostNothing(const Identification& id) { return id.consistent.largest_base_shift_std < kFreeShiftStd; }

std::vector<std::string> boundsInWords(const Identification& id) {
  std::vector<std::string> words;
  const char* why = boundsCostNothing(id) ? " (the config's value: the torques do not see it)" : "";
  for (const BoundName& b : id.consistent.active_bounds) words.push_back(describeBound(b) + why);
  return words;
}

std::vector<std::string> names(const std::vector<int>& indices) {
  std::vector<std::string> out;
  for (const int i : indices) out.emplace_back(baseParameterName(i));
  return out;
}

std::string percents(const JointVector& v) {
  return fmt::format("{:.2f} %, {:.2f} %, {:.2f} %", v[0] * 100.0, v[1] * 100.0, v[2] * 100.0);
}

std::string newtons(const JointVector& v) { return fmt::format("{:.4g}, {:.4g}, {:.4g} N m", v[0], v[1], v[2]); }

// Per joint: "drive_reports" (ARM_DRIVE_TORQUE), "commanded" (the bridge's command: its drives report none) or
// "state" (the states' own torque: the plant's, or drives that report it with each state, as MIT drives do).
std::vector<std::string> torqueSources(const Identification& id) {
  std::vector<std::string> sources;
  for (size_t j = 0; j < kNumJoints; ++j) {
    sources.emplace_back(id.torque.reported[j] ? "drive_reports" : id.torque_commanded[j] ? "commanded" : "state");
  }
  return sources;
}

std::string torqueSourceInWords(const Identification& id) {
  const std::vector<std::string> sources = torqueSources(id);
  if (std::all_of(sources.begin(), sources.end(), [](const std::string& s) { return s == "state"; })) {
    return "torque: the states' own (measured with each state)";
  }
  std::string text = "torque: ";
  bool commanded = false;
  for (size_t j = 0; j < kNumJoints; ++j) {
    text += fmt::format("{}joint {} ", j == 0 ? "" : ", ", j + 1);
    if (id.torque.reported[j]) {
      text += fmt::format("its drive's reports at {:.0f} Hz, at most {:.0f} ms apart", id.torque.rate_hz[j],
                          id.torque.longest_silence_s[j] * 1e3);
    } else if (id.torque_commanded[j]) {
      text += "the bridge's command (its ODrive drive reports none)";
      commanded = true;
    } else {
      text += "the states'";
    }
  }
  if (id.torque.cut_ticks > 0) text += fmt::format("; {} ticks at the ends outside the reports cut", id.torque.cut_ticks);
  if (commanded) {
    text += "; set axis.config.can.torques_msg_rate_ms = 10 on each drive: with the command, a drive's torque-constant "
            "error goes into the fit unseen";
  }
  return text;
}

}  // namespace

nlohmann::json identificationJson(const Identification& id, const std::string& source) {
  const RigidBodyParams& p = id.consistent.params;
  nlohmann::json links = nlohmann::json::array();
  for (const RigidLink& l : p.links) {
    links.push_back({{"mass_kg", l.mass_kg}, {"com_m", {l.com_m, l.com_y_m}}, {"inertia_kg_m2", l.inertia_kg_m2}});
  }
  nlohmann::json base = nlohmann::json::array();
  for (int i = 0; i < kBaseParameters; ++i) {
    base.push_back({{"name", baseParameterName(i)},
                    {"value", id.base.beta[i]},
                    {"std", id.base.std_dev[i]},
                    {"relative_std", id.base.relative_std[i]},
                    {"consistent_value", id.consistent.base[i]}});
  }
  return {{"source", source},
          {"condition_number", id.base.condition_number},
          {"parameters",
           {{"links", links},
            {"armature_kg_m2", three(p.armature_kg_m2)},
            {"viscous_friction_Nm_s_rad", three(p.viscous_Nm_s_rad)},
            {"coulomb_friction_Nm", three(p.coulomb_Nm)},
            {"coulomb_smoothing_rad_s", p.coulomb_smoothing_rad_s}}},
          {"base_parameters", base},
          {"validation_rms_Nm", three(id.validation.rms_Nm)},
          {"validation_nrms", three(id.validation.nrms)},
          {"duration_s", id.duration_s},
          {"samples", id.ticks},
          {"samples_fitted", id.base.samples},
          {"validation_samples", id.validation.samples()},
          {"torque_source", torqueSources(id)},
          {"torque_report_rate_hz", {id.torque.rate_hz[0], id.torque.rate_hz[1], id.torque.rate_hz[2]}},
          {"torque_longest_silence_s",
           {id.torque.longest_silence_s[0], id.torque.longest_silence_s[1], id.torque.longest_silence_s[2]}},
          {"torque_ticks_cut", id.torque.cut_ticks},
          {"torque_reports_out_of_order", id.torque.reports_out_of_order},
          {"bound_constraints", boundsInWords(id)},
          {"not_excited", names(id.base.not_excited)},
          {"poorly_determined", names(id.base.poorly_determined)}};
}

std::string identificationText(const Identification& id) {
  std::string text = fmt::format("identified from {} ticks ({:.1f} s): condition number {:.1f}, rank {}\n", id.ticks,
                                 id.duration_s, id.base.condition_number, id.base.rank);
  text += torqueSourceInWords(id) + "\n";
  text += "base parameters (value, standard deviation):\n";
  for (int i = 0; i < kBaseParameters; ++i) {
    if (std::isnan(id.base.std_dev[i])) {
      text += fmt::format("  {:<34} {:>12.6g}  (not seen: the config's value)\n", baseParameterName(i), id.base.beta[i]);
      continue;
    }
    text += fmt::format("  {:<34} {:>12.6g}  +- {:.2g} ({:.2g} %)\n", baseParameterName(i), id.base.beta[i],
                        id.base.std_dev[i], id.base.relative_std[i] * 100.0);
  }
  for (const std::string& name : names(id.base.not_excited)) text += "  not excited, taken from the config: " + name + "\n";
  for (const std::string& name : names(id.base.poorly_determined)) text += "  poorly determined: " + name + "\n";
  const auto bounds = boundsInWords(id);
  if (bounds.empty() || boundsCostNothing(id)) text += "physically consistent as fitted\n";
  if (!bounds.empty() && !boundsCostNothing(id)) {
    text += fmt::format("the fit was not physical as it was: the bounds below moved a base parameter by up to {:.2g} "
                        "standard deviations\n", id.consistent.largest_base_shift_std);
  }
  for (const std::string& bound : bounds) text += "bound: " + bound + "\n";
  const RigidBodyParams& p = id.consistent.params;
  for (size_t k = 0; k < p.links.size(); ++k) {
    const RigidLink& l = p.links[k];
    text += fmt::format("link {}: mass {:.4g} kg, centre of mass ({:.4g}, {:.4g}) m, inertia {:.4g} kg m^2\n", k + 1,
                        l.mass_kg, l.com_m, l.com_y_m, l.inertia_kg_m2);
  }
  text += fmt::format("armature {}; viscous {}; Coulomb {}\n",
                      fmt::format("{:.4g}, {:.4g}, {:.4g} kg m^2", p.armature_kg_m2[0], p.armature_kg_m2[1], p.armature_kg_m2[2]),
                      fmt::format("{:.4g}, {:.4g}, {:.4g} N m s/rad", p.viscous_Nm_s_rad[0], p.viscous_Nm_s_rad[1], p.viscous_Nm_s_rad[2]),
                      newtons(p.coulomb_Nm));
  text += "validation on the second run: torque RMS " + newtons(id.validation.rms_Nm) + "; NRMS " +
          percents(id.validation.nrms) + "\n";
  return text;
}

std::vector<std::string> identificationComments(const Identification& id, const std::string& source,
                                                const std::string& date) {
  std::vector<std::string> lines{
      fmt::format("[dynamics] identified by armctl identify on {} from {}", date, source),
      fmt::format("condition number {:.1f} over {} ticks ({:.1f} s)", id.base.condition_number, id.ticks, id.duration_s),
      "validation on a second excitation: torque RMS " + newtons(id.validation.rms_Nm) + ", NRMS " +
          percents(id.validation.nrms),
      torqueSourceInWords(id)};
  for (const std::string& bound : boundsInWords(id)) lines.push_back("bound: " + bound);
  for (const std::string& name : names(id.base.not_excited)) lines.push_back("not excited (from the config): " + name);
  return lines;
}

}  // namespace arm::armctl
