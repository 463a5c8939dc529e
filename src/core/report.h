// Owns what a run reports, as plain data: the planning numbers, the verdict of the executed
// simulation (measured errors and every failed check in words), the frames written, and the
// sections that a task or the grasp-error model adds (each a record its own field table made).
// The tools fill it; io writes it as report.json.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/field_table.h"
#include "core/record.h"

namespace nr {

// The judgement of one executed plan. Numbers are measured in the simulation; NaN where a
// quantity could not be measured (written as null).
struct Verdict {
  bool verified = false;
  bool needle_dropped = false;
  double max_tracking_error_mm = 0, max_needle_error_mm = 0, max_needle_error_deg = 0;
  double final_grasp_error_mm = 0, final_grasp_error_deg = 0;
  // The executed needle's pose at the end against the goal's (NaN when the goal gave none).
  double final_needle_error_mm = std::numeric_limits<double>::quiet_NaN();
  double final_needle_error_deg = std::numeric_limits<double>::quiet_NaN();
  int unexpected_contacts = 0;
  double sim_time_s = 0;
  std::vector<std::string> failures;  // one sentence per failed check
};

// The verdict's numbers as report.json's "execution" gives them (its failures are the report's).
const FieldTable<Verdict>& verdictFields();

struct Report {
  bool solved = false;
  double planning_time_s = 0;
  int handoffs = 0, motions = 0, tree_nodes = 0;
  int handoffs_needed = 0;  // Table I's count between the start and goal holders
  long state_checks = 0, motion_checks = 0;
  std::optional<Verdict> execution;  // absent when nothing was executed
  long plan_samples_checked = 0;
  std::vector<std::string> frames;
  // Every file of the run's output folder, relative to it (report.json among them).
  std::vector<std::string> files;
  std::vector<std::string> failures;
  // Named sections beside the above: a task's ("stitch", "suture") and the grasp-error model's
  // ("uncertainty").
  std::vector<std::pair<std::string, Record>> sections;
  // The planning numbers as report.json's "planning" gives them.
  static const FieldTable<Report>& planningFields();
  // The section named `name`; null when the report has none.
  const Record* section(const std::string& name) const {
    for (const auto& [key, r] : sections)
      if (key == name) return &r;
    return nullptr;
  }
};

}  // namespace nr
