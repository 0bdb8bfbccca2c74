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
  bool turnaround = false;  // stage 2: the round_trip figures are state seen -> answer seen, from a third process
  // Named as in plant_status_t and bridge_status_t, so that latency_report.hpp fills them alike.
  double round_trip_p50_us = 0, round_trip_p99_us = 0, round_trip_max_us = 0;
  int64_t round_trips = 0, ticks_on_time = 0, ticks_late = 0, ticks_missed = 0;
  double wakeup_jitter_p50_us = 0, wakeup_jitter_p99_us = 0, wakeup_jitter_max_us = 0;
  int64_t overruns = 0;
  int64_t targets_accepted = 0;
  double handler_p50_us = 0, handler_p99_us = 0;  // the controller's state -> command (stages 2 and 3)
  double ticks_per_s = 0, floor_round_trips_per_s = 0;  // stage lockstep: its rate, and the LCM floor's
  double sim_ticks_per_s = 0, memq_floor_ticks_per_s = 0;  // stage batch: arm-sim's rate, and memq://'s floor
};

StageResult skippedStage(const std::string& name, const std::string& why);

// The real-time figures of a plant_status_t or bridge_status_t.
template <class Status>
void copyRoundTrip(StageResult& r, const Status& s) {
  r.round_trip_p50_us = s.round_trip_p50_us;
  r.round_trip_p99_us = s.round_trip_p99_us;
  r.round_trip_max_us = s.round_trip_max_us;
  r.round_trips = s.round_trips;
  r.ticks_on_time = s.ticks_on_time;
  r.ticks_late = s.ticks_late;
  r.ticks_missed = s.ticks_missed;
  r.wakeup_jitter_p50_us = s.wakeup_jitter_p50_us;
  r.wakeup_jitter_p99_us = s.wakeup_jitter_p99_us;
  r.wakeup_jitter_max_us = s.wakeup_jitter_max_us;
}

nlohmann::json toJson(const StageResult& r);
StageResult stageFromJson(const std::string& name, const nlohmann::json& j);

}  // namespace arm::armctl::bench
