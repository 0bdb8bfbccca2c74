#pragma once
// What armctl identify tells: the report for people, the --json report, and the comments above the identified
// tables in the --out config.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "identify_estimate.hpp"

namespace arm::armctl {

// Keys: condition_number, parameters, validation_rms_Nm (3), validation_nrms (3), duration_s, samples (the ticks
// recorded), samples_fitted (after the filter's edges, every decimation-th), validation_samples; and
// base_parameters, bound_constraints, not_excited, poorly_determined, source, torque_source (3: drive_reports,
// commanded or state), torque_report_rate_hz (3, 0 where none), torque_ticks_cut and torque_reports_out_of_order.
nlohmann::json identificationJson(const Identification& id, const std::string& source);
std::string identificationText(const Identification& id);
std::vector<std::string> identificationComments(const Identification& id, const std::string& source,
                                                const std::string& date);

}  // namespace arm::armctl
