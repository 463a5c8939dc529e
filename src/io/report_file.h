// Owns report.json (format "needle-regrasp-report/1", INTERFACES.md), written whole or not at all.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "simulation/verifier.h"

namespace nr {

struct Report {
  bool solved = false;
  double planning_time_s = 0;
  int handoffs = 0, motions = 0, tree_nodes = 0;
  long state_checks = 0, motion_checks = 0;
  std::optional<Verdict> execution;  // absent when nothing was executed
  long plan_samples_checked = 0;
  std::vector<std::string> frames;
  std::vector<std::string> failures;
};

std::string reportToJson(const Report& r);
void saveReport(const std::string& path, const Report& r);

}  // namespace nr
