// Owns what a run reports, as plain data: the planning numbers, the verdict of the executed
// simulation (measured errors and every failed check in words), the frames written. The tools
// fill it; io writes it as report.json.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace nr {

// The judgement of one executed plan. Numbers are measured in the simulation; NaN where a
// quantity could not be measured (written as null).
struct Verdict {
  bool verified = false;
  bool needle_dropped = false;
  double max_tracking_error_mm = 0, max_needle_error_mm = 0, max_needle_error_deg = 0;
  double final_grasp_error_mm = 0, final_grasp_error_deg = 0;
  int unexpected_contacts = 0;
  double sim_time_s = 0;
  std::vector<std::string> failures;  // one sentence per failed check
};

struct Report {
  bool solved = false;
  double planning_time_s = 0;
  int handoffs = 0, motions = 0, tree_nodes = 0;
  int handoffs_needed = 0;  // Table I's count between the start and goal holders
  long state_checks = 0, motion_checks = 0;
  std::optional<Verdict> execution;  // absent when nothing was executed
  long plan_samples_checked = 0;
  std::vector<std::string> frames;
  std::vector<std::string> failures;
};

}  // namespace nr
