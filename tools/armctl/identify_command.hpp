#pragma once
// armctl identify: from an arm of unknown dynamics to a config for computed torque (docs/model.md, "Identifying a
// real arm"). It plans an excitation and a second one for validation, plays both on the arm through the
// controller, logs the run, estimates the rigid body's parameters, validates them on the second run, and writes
// the config (--out), the report (--json) and a picture (--plot). --from-log does the estimation again offline.
#include <cstdint>
#include <optional>
#include <string>

#include "armctl.hpp"

namespace CLI {
class App;  // declared only: CLI11 costs seconds in every file that includes it
}  // namespace CLI

namespace arm::armctl {

inline constexpr int kExitNotIdentified = 5;  // the run or the fit gave nothing usable: no config written

struct IdentifyOptions {
  std::string out_path;       // --out: the identified config
  std::string plot_path;      // --plot: measured against predicted torque on the validation run
  std::string log_path;       // --log: where the run is logged (default: identify-DATE.lcmlog here)
  std::string from_log;       // --from-log: identify from this log instead of moving the arm
  bool plan_only = false;     // --plan: print the excitations and stop
  bool json = false;
  double base_frequency_hz = 0.1;
  int harmonics = 5;
  int periods = 2;
  double amplitude = 1.0;      // share of what the limits allow
  double speed = 0.8;          // share of the velocity limits
  double cutoff_hz = 5.0;      // the zero-phase low-pass
  // Where a state's torque acts, in periods from the state: arm-plant and arm-bridge publish the torque of the tick
  // that ended at the state, which acts half a tick before it.
  double torque_lag_periods = -0.5;
  double report_lag_periods = 0.0;  // of the drives' torque reports
  std::uint64_t seed = 1;
  double silence_timeout_s = 5.0;  // no state for this long: the arm is gone
  double max_gap_periods = 10.0;   // states lost for longer than this refuse the run
  CLI::App* command = nullptr;
};

void addIdentifyCommand(CLI::App& app, IdentifyOptions& options);
std::optional<int> runIdentifyCommand(const Options& options, const IdentifyOptions& identify);

}  // namespace arm::armctl
