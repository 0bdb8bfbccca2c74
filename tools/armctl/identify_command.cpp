// armctl identify: plan, play, log, estimate, validate, write (identify_command.hpp).
#include "identify_command.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "arm_config/config.hpp"
#include "arm_identify/excitation_planner.hpp"
#include "identified_config.hpp"
#include "identify_estimate.hpp"
#include "identify_plot.hpp"
#include "identify_recordings.hpp"
#include "identify_report.hpp"
#include "identify_run.hpp"

namespace arm::armctl {
namespace {

constexpr const char* kIdentifyRun = "identify";
constexpr const char* kValidateRun = "validate";

std::string utcNow(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[64];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}

std::string fileText(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the config file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void printPlan(const char* what, const ExcitationPlan& plan) {
  const FourierExtremes& e = plan.extremes;
  std::cout << fmt::format(
      "{} excitation: condition number {:.1f} (a random start's: {:.1f}), {:.1f} s ({} x {:.1f} s), start "
      "({:.3f}, {:.3f}, {:.3f}) rad\n  peak speed {:.2f}, {:.2f}, {:.2f} rad/s; peak model torque {:.3g}, {:.3g}, "
      "{:.3g} N m\n",
      what, plan.condition_number, plan.start_condition_number, plan.duration_s, plan.trajectory.periods,
      plan.trajectory.period_s(), plan.trajectory.q_start[0], plan.trajectory.q_start[1], plan.trajectory.q_start[2],
      e.max_speed_rad_s[0], e.max_speed_rad_s[1], e.max_speed_rad_s[2], plan.peak_torque_Nm[0], plan.peak_torque_Nm[1],
      plan.peak_torque_Nm[2]);
  for (const int i : plan.unexcited_parameters) {
    std::cout << "  no motion of this arm shows " << baseParameterName(i) << ": it keeps the config's value\n";
  }
}

// Plans both runs; false having said why not.
bool planRuns(const SystemConfig& config, const IdentifyOptions& o, ExcitationPlan& identify,
              ExcitationPlan& validate) {
  ExcitationLimits limits = excitationLimitsOf(motionControllerConfig(config));
  // The torque the arm can get is the least of what the controller asks, the plant gives and the bridge sends.
  limits.torque_limit_Nm = limits.torque_limit_Nm.cwiseMin(config.plant.torque_limit_Nm).cwiseMin(config.can.torque_limits_Nm);
  ExcitationOptions options;
  options.base_frequency_hz = o.base_frequency_hz;
  options.harmonics = o.harmonics;
  options.periods = o.periods;
  options.amplitude_scale = o.amplitude;
  options.margins.speed_share = o.speed;
  options.seed = o.seed;
  identify = planExcitation(limits, options);
  if (!identify.ok()) {
    std::cout << "no identification excitation fits the limits: " << identify.reason() << "\n";
    return false;
  }
  options.variant = 1;
  options.periods = 1;
  validate = planExcitation(limits, options);
  if (!validate.ok()) {
    std::cout << "no validation excitation fits the limits: " << validate.reason() << "\n";
    return false;
  }
  printPlan("identification", identify);
  printPlan("validation", validate);
  return true;
}

// Plays both excitations on the arm, logging into `log_path`. 0, or the exit status of the run that failed.
int runOnArm(const Options& options, const IdentifyOptions& o, const ExcitationPlan& identify,
             const ExcitationPlan& validate, const std::string& log_path) {
  LcmLogWriter log(log_path);  // outlives the session, whose handlers write into it
  Options recorder = options;
  recorder.common.lcm_url = recorderUrl(resolveConfig(options.common).lcm.url);
  ArmSession session(recorder, ArmSession::CtrlC::Catch);
  std::cout << "logging the run into " << log_path << "\n" << std::flush;
  std::string write_error;
  logArmTraffic(session, log, write_error);
  for (const auto& [plan, name] : {std::pair{&identify, kIdentifyRun}, std::pair{&validate, kValidateRun}}) {
    if (const int code = playExcitation(session, log, plan->trajectory, name, o.silence_timeout_s, write_error);
        code != 0) {
      std::cout << "no config written; the run so far is logged in " << log_path << "\n";
      return code;
    }
  }
  return 0;
}

// The picture first, the config last: nothing is written unless everything held. The config goes to a file beside
// it and is renamed into place, so that an interrupted write never leaves half a config.
int writeOutputs(const Options& options, const IdentifyOptions& o, const SystemConfig& config,
                 const Identification& id, const std::string& source) {
  if (!o.plot_path.empty()) {
    TorqueComparison c{id.validation.t_s, id.validation.measured_Nm, id.validation.predicted_Nm, id.validation.rms_Nm,
                       id.validation.nrms};
    if (plotTorqueComparison(c, o.plot_path, "validation: measured and identified torque") != 0) return 1;
  }
  if (o.out_path.empty()) return 0;
  if (!options.common.overrides.empty()) {
    std::cerr << "armctl: the --set overrides are not written into " << o.out_path
              << ": it is the --config file with [dynamics] replaced\n";
  }
  const std::string text = identifiedConfigText(fileText(options.common.config_path), id.consistent.params,
                                                config.dynamics.substeps,
                                                identificationComments(id, source, utcNow("%Y-%m-%d %H:%M UTC")));
  parseConfig(text, o.out_path);  // it must load as it is written, or it is not written
  const std::string partial = o.out_path + ".partial";
  {
    std::ofstream out(partial);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write '" + partial + "'");
  }
  std::filesystem::rename(partial, o.out_path);
  std::cerr << "wrote " << o.out_path << "\n";
  return 0;
}

// With --json, stdout holds only the report: what the run prints on the way goes to stderr meanwhile.
class ProgressToStderr {
 public:
  explicit ProgressToStderr(bool active) : saved_(active ? std::cout.rdbuf(std::cerr.rdbuf()) : nullptr) {}
  ~ProgressToStderr() { restore(); }
  void restore() {
    if (saved_ != nullptr) std::cout.rdbuf(saved_);
    saved_ = nullptr;
  }

 private:
  std::streambuf* saved_;
};

int identify(const Options& options, const IdentifyOptions& o) {
  const SystemConfig config = resolveConfig(options.common);
  ProgressToStderr progress(options.json);
  std::string log_path = o.from_log;
  if (log_path.empty()) {
    ExcitationPlan identify_plan, validate_plan;
    if (!planRuns(config, o, identify_plan, validate_plan)) return kExitRejected;
    if (o.plan_only) return 0;
    log_path = o.log_path.empty() ? utcNow("identify-%Y%m%d-%H%M%S.lcmlog") : o.log_path;
    if (const int code = runOnArm(options, o, identify_plan, validate_plan, log_path); code != 0) return code;
  }
  const IdentifyLog log = readIdentifyLog(log_path, Channels::withPrefix(config.lcm.channel_prefix),
                                          o.report_lag_periods * config.loop.period_s(),
                                          o.max_gap_periods * config.loop.period_s());
  const ExcitationRecording* identify_run = findExcitation(log, kIdentifyRun);
  const ExcitationRecording* validate_run = findExcitation(log, kValidateRun);
  if (identify_run == nullptr || validate_run == nullptr) {
    std::cout << fmt::format("{}: no {} excitation on {} ({} events read): not a log of armctl identify?\n", log_path,
                             identify_run == nullptr ? kIdentifyRun : kValidateRun,
                             Channels::withPrefix(config.lcm.channel_prefix).excitation, log.events);
    return kExitNotIdentified;
  }
  FilterOptions filter;
  filter.period_s = config.loop.period_s();
  filter.cutoff_hz = o.cutoff_hz;
  filter.torque_lag_periods = o.torque_lag_periods;
  Identification id = identifyArm(*identify_run, *validate_run, config.dynamics.rigid_body, filter, o.max_gap_periods);
  for (int j = 0; j < kNumJoints; ++j) {
    id.torque_commanded[static_cast<size_t>(j)] = !id.torque.reported[static_cast<size_t>(j)] && log.bridge_protocol == "odrive";
  }
  if (!id.ok()) {
    std::cout << "not identified: " << id.error << "\nno config written\n";
    return kExitNotIdentified;
  }
  progress.restore();
  if (options.json) {
    std::cout << identificationJson(id, log_path).dump(2) << "\n";
  } else {
    std::cout << identificationText(id);
  }
  return writeOutputs(options, o, config, id, log_path);
}

}  // namespace

void addIdentifyCommand(CLI::App& app, IdentifyOptions& o) {
  CLI::App* c = app.add_subcommand(
      "identify", "Identify the arm's dynamics: play an excitation and a second one to validate on, log the run, fit "
                  "the rigid body's parameters, and write a config for computed torque (docs/model.md, \"Identifying "
                  "a real arm\"); exit 0 when identified, 1 refused or stopped, 3 timeout, 4 reflex, 5 not identified");
  c->add_option("--out", o.out_path, "Write the identified config here: the --config file with [dynamics] replaced");
  c->add_option("--plot", o.plot_path, "Draw measured against identified torque on the validation run (PNG)");
  c->add_option("--log", o.log_path, "Log the run here (default: identify-DATE.lcmlog in this folder)");
  c->add_option("--from-log", o.from_log, "Identify from this log of an earlier run instead of moving the arm")
      ->check(CLI::ExistingFile);
  c->add_flag("--plan", o.plan_only, "Plan and check the excitations, print them, and stop");
  c->add_option("--base-frequency", o.base_frequency_hz, "Of the Fourier series [Hz] (default 0.1)")
      ->check(CLI::PositiveNumber);
  c->add_option("--harmonics", o.harmonics, "Harmonics per joint, 1 to 8 (default 5)")->check(CLI::Range(1, 8));
  c->add_option("--periods", o.periods, "Periods of the identification run (default 2)")->check(CLI::Range(1, 60));
  c->add_option("--amplitude", o.amplitude, "Share of the amplitude the limits allow, (0, 1] (default 1)")
      ->check(CLI::Range(1e-3, 1.0));
  c->add_option("--speed", o.speed, "Share of the velocity limits, (0, 1] (default 0.8)")->check(CLI::Range(1e-3, 1.0));
  c->add_option("--cutoff", o.cutoff_hz, "Zero-phase low-pass of q, q' and the torque [Hz] (default 5)")
      ->check(CLI::PositiveNumber);
  c->add_option("--torque-lag", o.torque_lag_periods, "Where a state's torque acts, in periods from it (default -0.5: "
                 "the tick that ended at the state, as arm-plant and arm-bridge publish it; 0: sampled with the state)")
      ->check(CLI::Range(-2.0, 2.0));
  c->add_option("--report-lag", o.report_lag_periods, "Where a drive's torque report (ARM_DRIVE_TORQUE) acts, in "
                 "periods from its arrival (default 0: a real drive's estimate, sampled as it is sent; -0.5: arm-plant's "
                 "emulated drives, whose reports hold the torque of the tick that ended)")
      ->check(CLI::Range(-20.0, 20.0));
  c->add_option("--seed", o.seed, "Of the excitation's search (default 1)");
  c->add_option("--max-gap", o.max_gap_periods, "States lost for up to this many periods are interpolated over, and "
                 "so are the drives' torque reports (at least four lost in a row); a longer gap refuses the run "
                 "(default 10)")
      ->check(CLI::Range(1.0, 1000.0));
  c->add_option("--silence-timeout", o.silence_timeout_s, "No state for this long ends the run [s] (default 5)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--json", o.json, "Print the report as JSON (the progress goes to stderr)");
  o.command = c;
}

std::optional<int> runIdentifyCommand(const Options& options, const IdentifyOptions& identify_options) {
  if (identify_options.command == nullptr || !*identify_options.command) return std::nullopt;
  Options with_json = options;
  with_json.json = options.json || identify_options.json;
  return identify(with_json, identify_options);
}

}  // namespace arm::armctl
