#include "bench_stage_result.hpp"

#include <type_traits>

namespace arm::armctl::bench {
namespace {

using nlohmann::json;

// Every figure of a stage with its JSON key, listed once for both directions.
template <class Result, class Visit>
void forEachFigure(Result& r, Visit&& visit) {
  visit("round_trip_p50_us", r.round_trip_p50_us);
  visit("round_trip_p99_us", r.round_trip_p99_us);
  visit("round_trip_max_us", r.round_trip_max_us);
  visit("round_trips", r.round_trips);
  visit("ticks_on_time", r.ticks_on_time);
  visit("ticks_late", r.ticks_late);
  visit("ticks_missed", r.ticks_missed);
  visit("wakeup_jitter_p50_us", r.wakeup_jitter_p50_us);
  visit("wakeup_jitter_p99_us", r.wakeup_jitter_p99_us);
  visit("wakeup_jitter_max_us", r.wakeup_jitter_max_us);
  visit("overruns", r.overruns);
  visit("targets_accepted", r.targets_accepted);
  visit("controller_handler_p50_us", r.handler_p50_us);
  visit("controller_handler_p99_us", r.handler_p99_us);
  visit("lockstep_ticks_per_s", r.ticks_per_s);
  visit("floor_round_trips_per_s", r.floor_round_trips_per_s);
  visit("sim_ticks_per_s", r.sim_ticks_per_s);
  visit("memq_floor_ticks_per_s", r.memq_floor_ticks_per_s);
}

}  // namespace

StageResult skippedStage(const std::string& name, const std::string& why) {
  StageResult r;
  r.name = name;
  r.skipped = why;
  return r;
}

json toJson(const StageResult& r) {
  if (!r.skipped.empty()) return {{"skipped", r.skipped}};
  json j = json::object();
  forEachFigure(r, [&j](const char* key, const auto& value) { j[key] = value; });
  return j;
}

StageResult stageFromJson(const std::string& name, const json& j) {
  if (j.contains("skipped")) return skippedStage(name, j.at("skipped").get<std::string>());
  StageResult r;
  r.name = name;
  forEachFigure(r, [&j](const char* key, auto& value) { value = j.at(key).get<std::decay_t<decltype(value)>>(); });
  return r;
}

}  // namespace arm::armctl::bench
