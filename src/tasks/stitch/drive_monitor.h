// Owns what a stitch's and a suture's executed run is judged by beyond the standard checks
// (docs/INTERFACES.md, "Stitches", "Running suture"): in each drive, the executed tip passes
// within the tolerance of the entry and the exit; no needle point below the surface strays more
// than it from the drive's circle, in the drive or while the tip is taken and pulled; a throw's
// pull leaves every point `pulled_m` above the pad. Measured in the tissue stretches
// (simulation/tissue_stretches.h) of the plan and of any rest a supervisor gives.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "simulation/monitor.h"
#include "simulation/tissue_stretches.h"

namespace nr {

// One drive (a stitch's, or a suture's throw with its tip handoff and pull) as executed. Errors
// in mm; NaN where not measured (a drive without a pull has no pull figures).
struct DriveMeasure {
  int number = 0;  // a suture's throw, from 1; 0 for a stitch's drive
  double entry_error_mm = std::numeric_limits<double>::quiet_NaN();
  double exit_error_mm = std::numeric_limits<double>::quiet_NaN();
  double max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  double pull_max_off_circle_mm = std::numeric_limits<double>::quiet_NaN();
  double pulled_height_mm = std::numeric_limits<double>::quiet_NaN();
  // The most the needle moved while the tissue alone held it (a re-grip's), from where the
  // tissue took it: 0 with none.
  double tissue_hold_motion_mm = std::numeric_limits<double>::quiet_NaN();
  bool pulled_out = false;
  bool verified = false;  // none of its own checks failed
};

class DriveMonitor : public Monitor {
 public:
  // A needle the tissue alone holds moves at most this much (m) from where it was left.
  static constexpr double kTissueHoldM = 0.0002;
  explicit DriveMonitor(const Plan& plan, double tolerance_m = 0.0005, double pulled_m = 0.002)
      : stretches_(plan),
        measured_(stretches_.list().size()),
        tol_(tolerance_m),
        pulled_m_(pulled_m) {}
  void start(const StepView& v) override { saw_pad_ = v.scene.tissuePad().has_value(); }
  void step(const StepView& v) override;
  void replanned(const Plan& rest, double t0) override;
  void judge(Verdict& v) const override;
  // Every drive of the run, in order, as judged.
  std::vector<DriveMeasure> measures() const;

 private:
  struct Measured {
    double entry = std::numeric_limits<double>::infinity(), exit = entry;
    double off = 0, off_t = 0, pull_off = 0, pull_off_t = 0;
    double pulled_height = std::numeric_limits<double>::quiet_NaN();
    double tissue_hold = 0, tissue_hold_t = 0;
  };
  void measureInTissue(const TissueStretch& w, Measured& m, const Pose& needle,
                       const TissuePad& pad, double t) const;
  DriveMeasure judged(size_t i, std::vector<std::string>* failures) const;
  void measureTissueHold(const StepView& v, Measured& m, const Pose& needle, double t);
  std::optional<Pose> held_from_;  // where the needle was when the tissue last took it
  TissueStretches stretches_;
  std::vector<Measured> measured_;  // per stretch
  double tol_, pulled_m_;
  bool saw_pad_ = false;
};

}  // namespace nr
