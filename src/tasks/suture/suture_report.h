// Owns what a running suture reports (docs/INTERFACES.md, "Running suture"): each throw as planned
// (who drives and who pulls it, how far the tip comes out, how many regrasp handoffs came before,
// the best pairs and what each part cost) and as executed (the errors its drive monitor measured,
// whether it was pulled out and verified); and the suture's section of the report; each with its
// field table.
#pragma once

#include <vector>

#include "core/field_table.h"
#include "tasks/stitch/drive_monitor.h"
#include "tasks/stitch/stitch_report.h"

namespace nr {

// Its number (from 1) and, as executed, its errors (NaN, false when it was not), as the drive
// monitor measured them.
struct ThrowReport : DriveMeasure {
  Eigen::Vector3d entry = Eigen::Vector3d::Zero(), exit = Eigen::Vector3d::Zero();
  HolderRank driver, puller;
  double psi_out = 0;
  int handoffs_before = 0;
  int regrips = 0;  // its re-grips in the tissue (docs/INTERFACES.md, "Regrasps in the tissue")
  bool planned = false;  // its regrasp was found and its motions made
  struct Pair {
    HolderRank driver, puller;
    double score = 0;  // min(drive margin, pull margin)
    static const FieldTable<Pair>& fields();
  };
  std::vector<Pair> ranking;  // the best five feasible pairs, best first
  double choice_time_s = 0, regrasp_time_s = 0, drive_time_s = 0, pull_time_s = 0;
  static const FieldTable<ThrowReport>& fields();
};

struct SutureReport {
  int throws_planned = 0, throws_verified = 0;
  std::vector<ThrowReport> throws;
  static const FieldTable<SutureReport>& fields();
};

}  // namespace nr
