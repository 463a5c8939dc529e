// Owns what the regrasp benchmark shows besides its results file: the printed table shaped like
// the paper's Table IV (plus median and p95), an OMPL benchmark log that ompl_benchmark_statistics
// reads, an SVG of the planning-time distributions, and a noise sweep's table and figure.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tasks/regrasp/regrasp_results.h"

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

// level, mode, executed and verified per case, misses, replans, drops and the planning time
// replanning added per trial and per replan.
void printNoiseSweep(std::ostream& out, const std::vector<NoiseSweepEntry>& sweep);

// Executed and verified (%) against the level, one line per case and mode (closed loop solid,
// open loop dashed).
std::string noiseSweepSvg(const std::vector<NoiseSweepEntry>& sweep);

}  // namespace nr
