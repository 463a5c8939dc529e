// Owns what a stitch reports (docs/INTERFACES.md, "Stitches"): a holder as ranked (its arm and
// grasp, its margin over its motion and its manipulability), and the stitch's section of the
// report (the holder chosen, the best five, how many could, what choosing and making the drive
// cost, and the errors measured in the executed run); each with its field table.
#pragma once

#include <limits>
#include <vector>

#include "core/field_table.h"
#include "motion/drive_check.h"

namespace nr {

// A holder's margin is the least normalised joint-limit margin over its motion (the drive; a
// puller's, the pull).
struct HolderRank {
  int arm = 0, grasp = -1;
  double margin = 0, manipulability = 0;
  static HolderRank of(const DriveCandidate& c) {
    return HolderRank{c.held.arm, c.held.grasp, c.margin, c.manipulability};
  }
  // The table names the margin after the motion: "drive_margin" or "pull_margin".
  static FieldTable<HolderRank> fields(const char* margin_name);
};

struct StitchReport {
  HolderRank chosen;
  int candidates_feasible = 0;
  std::vector<HolderRank> ranking;             // the best five feasible holders, best first
  double choice_time_s = 0, drive_time_s = 0;  // choosing the holder; making the drive
  // As executed: the tip's closest approach to the entry and the exit, and the furthest any needle
  // point below the surface strays from the drive circle (NaN when not executed).
  double entry_error_mm = std::numeric_limits<double>::quiet_NaN();
  double exit_error_mm = std::numeric_limits<double>::quiet_NaN();
  double max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  static const FieldTable<StitchReport>& fields();
};

}  // namespace nr
