#pragma once
// armctl bench: the figures of one stage, and their JSON form (the --json report, and what stage 3 in the
// VM hands back to the host).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace arm::armctl::bench {

struct StageResult {
  std::string name;
  std::string skipped;  // why it did not run; empty when it ran
  double rt_p50_us = 0, rt_p99_us = 0, rt_max_us = 0;
  int64_t round_trips = 0, on_time = 0, late = 0, missed = 0;
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;
  int64_t overruns = 0;
  int64_t targets_accepted = 0;
  double handler_p50_us = 0, handler_p99_us = 0;  // the controller's state -> command (stages 2 and 3)
};

StageResult skippedStage(const std::string& name, const std::string& why);

nlohmann::json toJson(const StageResult& r);
StageResult stageFromJson(const std::string& name, const nlohmann::json& j);

}  // namespace arm::armctl::bench
