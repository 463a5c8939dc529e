// Owns what a benchmark run shows besides its results file: the printed table shaped like the
// paper's Table IV (plus median and p95), an OMPL benchmark log that ompl_benchmark_statistics
// reads, and an SVG of the planning-time distributions.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/bench_results.h"

namespace nr {

void printTable(std::ostream& out, const std::vector<CaseStats>& stats, bool executed);

struct OmplLogInfo {
  std::string host, cpu, setup, start_time;
  unsigned seed = 1;
  double time_limit_s = 60, total_s = 0;
  int runs_per_planner = 0;
};
std::string omplBenchmarkLog(const std::vector<TrialResult>& results, const OmplLogInfo& info);

std::string planningTimeSvg(const std::vector<TrialResult>& results, double time_limit_s);

}  // namespace nr
