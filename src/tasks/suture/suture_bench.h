// Owns the running-suture benchmark (regrasp-bench --suture): seeded random wounds on the tissue
// pad from random starts (or given suture problems), each one trial's result with its field table
// (the results file "needle-regrasp-suture-bench/1" and the Python dicts), and its printed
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

// One random running suture (regrasp-bench --suture): every throw's choice, regrasp, drive, tip
// handoff and pull, and with execution each throw's errors measured in the executed run.
struct SutureTrialResult {
  int trial = 0;
  unsigned problem_seed = 0;
  std::string problem;  // the file it was read from, with --problems
  int throws = 0;       // asked for
  double bite_mm = 0, spacing_mm = 0;
  bool finished = false;  // false: not run (interrupted)
  // No (driver, puller) pair can make one of its throws (`infeasible_throw`, from 1; the reason
  // in `failure`): the wound is infeasible, not a planner miss.
  bool infeasible = false;
  int infeasible_throw = 0;
  bool solved = false;  // every throw's regrasp
  // Per throw planned, in order: its psi_out, the regrasp's handoffs, its planning time (choice,
  // regrasp, drive, tip handoff and pull).
  std::vector<double> psi_out, throw_time_s;
  std::vector<int> handoffs;
  std::vector<int> throw_regrips;  // per throw planned: its re-grips in the tissue
  int regrips = 0;                 // the whole suture's
  // The suture's planning time, by part; `time_s` is their sum.
  double choice_s = 0, regrasp_s = 0, drive_s = 0, pull_s = 0, time_s = 0;
  bool executed = false, verified = false;
  int throws_verified = 0;
  // Over its throws, as executed: the largest errors, and the lowest pulled height.
  double entry_error_mm = 0, exit_error_mm = 0, max_off_circle_mm = 0, pull_off_circle_mm = 0;
  double pulled_height_mm = 0;
  double tissue_hold_motion_mm = 0;  // the most the needle moved while the tissue alone held it
  std::string failure;
  static const FieldTable<SutureTrialResult>& fields();
};

// Where random running sutures go (docs/INTERFACES.md, "regrasp-bench --suture"): the wound's
// direction uniform over the pad's plane, its midpoint uniform over the disc of `within_m`
// about the pad's centre, the spacing between throws uniform in [min, max], the bite too.
struct SutureDrawParams {
  int throws = 4;
  double min_spacing_m = 0.004, max_spacing_m = 0.008;
  double min_bite_m = 0.008, max_bite_m = 0.012;
  double within_m = 0.015;
};

// From generator seed `seed`: a start drawn as for a stitch and a suture goal along a random
// wound on the pad (std::invalid_argument when the scene has none).
Problem drawSuture(const World& world, unsigned seed, const SutureDrawParams& params = {});

std::unique_ptr<TrialSet> sutureTrials(const World& world, const BenchSettings& s);
std::unique_ptr<Bench> sutureBench(const BenchOptions& o);

// Sutures and throws completed, psi_out and handoffs per throw, planning time per throw and per
// suture by part (median, mean, max), executed errors (max over throws), and every infeasible
// wound (which throw, why) and every miss.
void printSutureSummary(std::ostream& out, const std::vector<SutureTrialResult>& results,
                        bool executed);

}  // namespace nr
