// Owns the stitch benchmark (regrasp-bench --stitch): seeded random stitches on the tissue pad from
// random starts (tasks/stitch/stitch_task.h draws them), each one trial's result with its field
// table (the results file "needle-regrasp-stitch-bench/1" and the Python dicts), and its printed
// summary. With one planner thread and no solve at the time limit, each result depends only on
// its seed, never on the schedule.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/field_table.h"
#include "tasks/task_bench.h"

namespace nr {

// One random stitch: the holder choice, the regrasp into its pre-drive state, the drive, and with
// execution the stitch errors measured in the executed run.
struct StitchTrialResult {
  int trial = 0;
  unsigned problem_seed = 0;
  double bite_mm = 0;
  bool finished = false;  // false: not run (interrupted)
  // No allowed holder can drive it (the best candidate's first failure in `failure`): the
  // stitch is infeasible, not a planner miss.
  bool infeasible = false;
  int holders_feasible = 0;  // of the 296
  int arm = 0, grasp = -1;
  double drive_margin = 0;
  int handoffs = 0, handoffs_needed = 0;
  bool solved = false;  // the regrasp into the pre-drive state
  // Planning time: choosing the holder, the regrasp, making the drive; `time_s` is their sum.
  double choice_s = 0, regrasp_s = 0, drive_s = 0, time_s = 0;
  bool executed = false, verified = false;
  double entry_error_mm = 0, exit_error_mm = 0, max_off_circle_mm = 0;
  std::string failure;
  static const FieldTable<StitchTrialResult>& fields();
};

// Where random stitches go: the bite drawn uniformly in [min, max], the direction uniformly over
// the pad's plane, and the midpoint uniformly over the disc that keeps both points within
// `within_m` of the pad's centre.
struct StitchDrawParams {
  double min_bite_m = 0.008, max_bite_m = 0.016;
  double within_m = 0.020;
};

// From generator seed `seed`: a start held by either arm (as the regrasp's are drawn) and a
// stitch goal on the scene's tissue pad (std::invalid_argument when it has none); arm and grasp
// left to the choice.
Problem drawStitch(const World& world, unsigned seed, const StitchDrawParams& params = {});

std::unique_ptr<TrialSet> stitchTrials(const World& world, const BenchSettings& s);
std::unique_ptr<Bench> stitchBench(const BenchOptions& o);

// Success, holders feasible per stitch, the chosen margin, planning time and executed errors
// (median and extremes), and every miss with its reason.
void printStitchSummary(std::ostream& out, const std::vector<StitchTrialResult>& results,
                        bool executed);

}  // namespace nr
