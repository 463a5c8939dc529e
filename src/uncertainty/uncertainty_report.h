// Owns what a run under a grasp-error model met and did (docs/INTERFACES.md, "Uncertainty"): the
// noise, closures and misses, replans and corrective cycles and what they cost, how far the
// belief was from the truth, and the final grasp's error along the wire and in roll; and its
// field table, which makes report.json's "uncertainty" section.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "core/field_table.h"

namespace nr {

struct UncertaintyReport {
  double grasp_noise[2] = {0, 0}, observe_noise[2] = {0, 0};  // mm, deg
  std::optional<double> perturbation_rad;
  bool closed_loop = true;
  int closures = 0, misses = 0, replans = 0, corrections = 0;
  int looks = 0;  // observations taken: one after every closure, more before a use in the tissue
  int replans_failed = 0;  // no rest could be made (the plan in force went on, or the loop gave up)
  double replan_time_s = 0;
  double max_belief_error_mm = 0, max_belief_error_deg = 0;
  double final_grasp_error_mm = std::numeric_limits<double>::quiet_NaN();
  double final_grasp_error_deg = std::numeric_limits<double>::quiet_NaN();
  bool dropped = false;
  std::string gave_up;  // why the loop stopped short ("" when it did not)
  static const FieldTable<UncertaintyReport>& fields();
};

}  // namespace nr
