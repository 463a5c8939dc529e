// Owns what a running suture reports (docs/INTERFACES.md, "Running suture"): each throw as planned
// (who drives and who pulls it, how far the tip comes out, how many regrasp handoffs came before,
// the best pairs and what each part cost) and as executed (the errors its drive monitor measured,
// whether it was pulled out and verified); and the suture's section of the report; each with its
// field table.
#pragma once

#include <limits>
#include <vector>

#include "core/field_table.h"
#include "tasks/stitch/stitch_report.h"

namespace nr {

struct ThrowReport {
  int number = 0;  // from 1
  Eigen::Vector3d entry = Eigen::Vector3d::Zero(), exit = Eigen::Vector3d::Zero();
  HolderRank driver, puller;
  double psi_out = 0;
  int handoffs_before = 0;
  bool planned = false;  // its regrasp was found and its motions made
  struct Pair {
    HolderRank driver, puller;
    double score = 0;  // min(drive margin, pull margin)
    static const FieldTable<Pair>& fields();
  };
  std::vector<Pair> ranking;  // the best five feasible pairs, best first
  double choice_time_s = 0, regrasp_time_s = 0, drive_time_s = 0, pull_time_s = 0;
  // As executed (NaN, false when it was not).
  double entry_error_mm = std::numeric_limits<double>::quiet_NaN();
  double exit_error_mm = std::numeric_limits<double>::quiet_NaN();
  double max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  double pull_max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  double pulled_height_mm = std::numeric_limits<double>::quiet_NaN();
  bool pulled_out = false, verified = false;
  static const FieldTable<ThrowReport>& fields();
};

struct SutureReport {
  int throws_planned = 0, throws_verified = 0;
  std::vector<ThrowReport> throws;
  static const FieldTable<SutureReport>& fields();
};

}  // namespace nr
