#pragma once
// armctl bench's report: the machine, every stage's figures, and the loop's round trip over the baseline's,
// as a table or as JSON.
#include <string>
#include <vector>

#include "bench_command.hpp"
#include "bench_stage_result.hpp"

namespace arm::armctl::bench {

void printReport(const std::vector<StageResult>& results, const BenchOptions& bench, double rate_hz,
                 const std::string& logs_dir);

}  // namespace arm::armctl::bench
