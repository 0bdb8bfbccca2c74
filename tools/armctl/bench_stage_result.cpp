#include "bench_stage_result.hpp"

namespace arm::armctl::bench {

using nlohmann::json;

StageResult skippedStage(const std::string& name, const std::string& why) {
  StageResult r;
  r.name = name;
  r.skipped = why;
  return r;
}

json toJson(const StageResult& r) {
  if (!r.skipped.empty()) return {{"skipped", r.skipped}};
  return {{"round_trip_p50_us", r.rt_p50_us}, {"round_trip_p99_us", r.rt_p99_us}, {"round_trip_max_us", r.rt_max_us},
          {"round_trips", r.round_trips}, {"ticks_on_time", r.on_time}, {"ticks_late", r.late},
          {"ticks_missed", r.missed}, {"wakeup_jitter_p50_us", r.jitter_p50_us},
          {"wakeup_jitter_p99_us", r.jitter_p99_us}, {"wakeup_jitter_max_us", r.jitter_max_us},
          {"overruns", r.overruns}, {"targets_accepted", r.targets_accepted},
          {"controller_handler_p50_us", r.handler_p50_us}, {"controller_handler_p99_us", r.handler_p99_us}};
}

StageResult stageFromJson(const std::string& name, const json& j) {
  if (j.contains("skipped")) return skippedStage(name, j.at("skipped").get<std::string>());
  StageResult r;
  r.name = name;
  r.rt_p50_us = j.at("round_trip_p50_us");
  r.rt_p99_us = j.at("round_trip_p99_us");
  r.rt_max_us = j.at("round_trip_max_us");
  r.round_trips = j.at("round_trips");
  r.on_time = j.at("ticks_on_time");
  r.late = j.at("ticks_late");
  r.missed = j.at("ticks_missed");
  r.jitter_p50_us = j.at("wakeup_jitter_p50_us");
  r.jitter_p99_us = j.at("wakeup_jitter_p99_us");
  r.jitter_max_us = j.at("wakeup_jitter_max_us");
  r.overruns = j.at("overruns");
  r.targets_accepted = j.at("targets_accepted");
  r.handler_p50_us = j.at("controller_handler_p50_us");
  r.handler_p99_us = j.at("controller_handler_p99_us");
  return r;
}

}  // namespace arm::armctl::bench
