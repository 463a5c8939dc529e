// Owns what a benchmark run says: per-case statistics like the paper's Table IV (plus median
// and p95), the printed table, the results JSON ("needle-regrasp-bench/1"), an OMPL benchmark
// log that ompl_benchmark_statistics reads, and an SVG of the planning-time distributions.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "benchmark/bench_runner.h"

namespace nr {

struct CaseStats {
  std::string config;
  int handoffs = 0, trials = 0, successes = 0;
  double mean_s = 0, std_s = 0, min_s = 0, median_s = 0, p95_s = 0, max_s = 0;
  double mean_tree_nodes = 0, mean_validity_checks = 0, mean_queries = 0;
  int executed_ok = 0, executed = 0;
  int extra_handoff_plans = 0;  // solved plans with more handoffs than Table I's N
};

// Over the finished trials of one (config, case); times of solved trials only.
std::vector<CaseStats> summarize(const std::vector<TrialResult>& results);

void printTable(std::ostream& out, const std::vector<CaseStats>& stats, bool executed);

std::string benchJson(const std::vector<CaseStats>& stats, const std::vector<TrialResult>& results,
                      const std::string& configs, unsigned seed, const std::string& machine,
                      double query_us);

struct OmplLogInfo {
  std::string host, cpu, setup, start_time;
  unsigned seed = 1;
  double time_limit_s = 60, total_s = 0;
  int runs_per_planner = 0;
};
std::string omplBenchmarkLog(const std::vector<TrialResult>& results, const OmplLogInfo& info);

std::string planningTimeSvg(const std::vector<TrialResult>& results, double time_limit_s);

}  // namespace nr
