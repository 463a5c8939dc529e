// Owns what every task that drives the needle through the tissue (a stitch, a suture) does alike
// in execution: one drive monitor over the plan's drives and pulls, judging each at its entry,
// exit and circle (tasks/stitch/drive_monitor.h), the noise tolerances with the final grasp
// measured rather than judged (each drive is made for the grasp its driver got), and the drives
// as measured.
#pragma once

#include <memory>
#include <vector>

#include "tasks/stitch/drive_monitor.h"
#include "tasks/task.h"

namespace nr {

class DriveRun : public TaskRun {
 public:
  std::vector<Monitor*> monitors(const Plan& plan, const VerifyTolerances& tol) override {
    monitor_ = std::make_unique<DriveMonitor>(plan, tol.stitch_m);
    return {monitor_.get()};
  }
  VerifyTolerances tolerances(bool noisy) const override {
    if (!noisy) return {};
    VerifyTolerances t = VerifyTolerances::underNoise();
    t.judge_final_grasp = false;
    return t;
  }
  // The drives as executed (none before).
  std::vector<DriveMeasure> measured() const {
    return monitor_ ? monitor_->measures() : std::vector<DriveMeasure>{};
  }

 private:
  std::unique_ptr<DriveMonitor> monitor_;
};

}  // namespace nr
