// Owns what a run under a grasp-error model met and did (docs/INTERFACES.md, "Uncertainty"): the
// noise, closures and misses, replans and corrective cycles and what they cost, how far the
// belief was from the truth, and the final grasp's error along the wire and in roll; and its
// field table, which makes report.json's "uncertainty" section.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/field_table.h"
#include "simulation/observer.h"

namespace nr {

// One look as the report gives it (docs/INTERFACES.md, "Seeing the needle"): when, at whom,
// whether it was seen; how far the true grasp and the estimate are from the grasp the closure
// meant (slide along the wire and roll about it, as magnitudes); the estimate's error from the
// truth (slide, roll, and at the needle's tip, middle and base); the observer's residual and
// time. The estimate's fields are NaN (null) for a look not seen.
struct ObservationReport {
  double t = 0;
  int arm = 0;
  bool seen = true;
  double true_slide_mm = 0, true_roll_deg = 0;
  double est_slide_mm = 0, est_roll_deg = 0, error_mm = 0, error_deg = 0;
  double tip_error_mm = 0, middle_error_mm = 0, base_error_mm = 0;
  double residual_px = 0, time_s = 0;
  static const FieldTable<ObservationReport>& fields();
};

struct UncertaintyReport {
  std::string observer = "oracle";                            // "oracle" | "camera"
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
  std::vector<ObservationReport> observations;
  // Over the looks seen: the tip error's median and 95th percentile, and the time of a look.
  double observation_tip_error_mm_median = std::numeric_limits<double>::quiet_NaN();
  double observation_tip_error_mm_p95 = std::numeric_limits<double>::quiet_NaN();
  double observation_time_s_median = std::numeric_limits<double>::quiet_NaN();
  int observations_refused = 0;
  int detours = 0;  // the holder taken to a view and back to see a grasp not seen
  static const FieldTable<UncertaintyReport>& fields();
};

// A look of the observer's as the report gives it.
ObservationReport observationReport(const LookRecord& look);
// The observations' summary fields, from r.observations.
void summariseObservations(UncertaintyReport& r);

}  // namespace nr
