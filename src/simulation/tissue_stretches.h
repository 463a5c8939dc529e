// Owns the stretches of a run in which the needle may be in the tissue pad: each drive of a plan
// opens one (on the drive's circle), the tip handoff and pull that follow it extend it, and a
// stitch's last drive (no pull after it) leaves it open to the end of the run, since the needle
// stays in the tissue. A rest a supervisor gives replaces the stretches whose drive is not over.
// The tissue monitor (needle kept out of the pad elsewhere) and a task's drive monitor (errors
// measured in the stretches) read the same stretches.
#pragma once

#include <optional>
#include <vector>

#include "core/plan.h"
#include "kinematics/needle_drive.h"

namespace nr {

struct TissueStretch {
  int throw_number = 0;  // a suture's throw, from 1; 0 for a stitch's drive
  std::optional<NeedleDrive> drive;
  double drive_from = 0, drive_to = 0, pull_from = 0, pull_to = -1;
  bool pulled = false;  // it has a pull (a suture's throw)
};

class TissueStretches {
 public:
  explicit TissueStretches(const Plan& plan) { add(plan, 0); }
  // A rest that starts at run time t0: the stretches whose drive is not over by then give way
  // (a drive it replaces may be due to begin at that very instant); returns how many are kept.
  size_t replanned(const Plan& rest, double t0);
  const std::vector<TissueStretch>& list() const { return list_; }
  // The stretch in which the needle may be in the pad at run time t; none outside them.
  const TissueStretch* at(double t) const;
  // Whether the stretch is the run's last and has no pull: open to the end.
  bool openEnded(size_t i) const { return !list_[i].pulled && i + 1 == list_.size(); }
  // A drive of the plan is not one the needle can make (the plan checker says why).
  bool badDrive() const { return bad_drive_; }

 private:
  void add(const Plan& plan, double t0);
  std::vector<TissueStretch> list_;
  bool bad_drive_ = false;
};

}  // namespace nr
