// Owns the verifier's checks, one small class each, watching every step of a run:
//   NeedleMonitor      the needle stays within 1 mm / 2 deg of where the plan puts it (FK of the
//                      commanded holder joints times its grasp: the grasp really caught, under
//                      a grasp-error model, out of the moments it settles there), else it was
//                      dropped;
//   HoldMonitor        a weld holds the needle at every instant (a grasp's, or in a re-grip
//                      the tissue's), every planned grasp takes, and never two grippers in
//                      one arc sector;
//   ContactMonitor     no contact but the needle with the jaws of an arm that holds it or is in
//                      its grasp zone;
//   SaturationMonitor  no servo at its force limit;
//   TrackingMonitor    the commanded against the simulated tool tips (measured, not judged);
//   FinalGraspMonitor  at the end, the goal arm holds the needle in the goal grasp, within
//                      0.5 mm / 1 deg, and the needle is at the goal pose, within as much
//                      (under a grasp-error model: 1 mm along the wire and 5 deg of roll, in
//                      the goal's sector, and the needle within 1.5 mm / 7 deg);
//   TissueMonitor      in a scene with a tissue pad: the needle in the pad only in a drive, a
//                      tip handoff or a pull (and after a stitch's last drive). (Instruments
//                      touching the pad are contacts, above; what a drive must do is its task's.)
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/report.h"
#include "grasps/grasp_capture.h"
#include "grasps/handoff_rules.h"
#include "simulation/monitor.h"
#include "simulation/tissue_stretches.h"

namespace nr {

struct VerifyTolerances {
  double needle_m = 0.001, needle_deg = 2.0;
  double final_m = 0.0005, final_deg = 1.0;
  // Under a grasp-error model the final grasp is judged along the wire and in roll, as a grasp
  // error is drawn, and the needle's pose within what such a grasp allows: a 5 deg roll at the
  // jaws moves the needle's centre 12 mm x sin 5 deg = 1.05 mm, a 1 mm slide turns it 4.8 deg.
  bool along_wire = false;
  double final_slide_m = 0.001, final_roll_deg = 5.0;
  // A stitch's drive is made for the grasp its driver got: that grasp is measured, not judged.
  bool judge_final_grasp = true;
  // The stitch's entry, exit and off-circle limit.
  double stitch_m = 0.0005;
  static VerifyTolerances underNoise() {
    VerifyTolerances t;
    t.along_wire = true;
    t.final_m = 0.0015;
    t.final_deg = 7.0;
    t.stitch_m = 0.001;
    return t;
  }
};

class NeedleMonitor : public Monitor {
 public:
  explicit NeedleMonitor(const VerifyTolerances& tol) : tol_(tol) {}
  void step(const StepView& v) override;
  void judge(Verdict& v) const override;

 private:
  VerifyTolerances tol_;
  double max_m_ = 0, max_rad_ = 0, worst_t_ = 0;
  // A weld settling the needle into a caught grasp moves it there over this long.
  static constexpr double kSettleS = 0.15;
};

class HoldMonitor : public Monitor {
 public:
  void step(const StepView& v) override;
  void weldFailed(int arm, double t) override;
  void judge(Verdict& v) const override;

 private:
  double without_s_ = 0, first_without_ = -1;
  double shared_sector_t_ = -1;  // when both held one sector first
  std::vector<std::string> failed_;
};

class ContactMonitor : public Monitor {
 public:
  void step(const StepView& v) override;
  void judge(Verdict& v) const override;

 private:
  struct Event {
    double t;
    std::string body1, body2;
  };
  std::vector<Event> events_;  // the first instant of every distinct pair
  std::set<std::pair<std::string, std::string>> seen_;
};

class SaturationMonitor : public Monitor {
 public:
  void step(const StepView& v) override;
  void judge(Verdict& v) const override;

 private:
  long steps_ = 0;
  std::string first_;
};

class TrackingMonitor : public Monitor {
 public:
  void step(const StepView& v) override;
  void judge(Verdict& v) const override;

 private:
  double max_m_ = 0;
};

// Where a run must end: the holder, and the needle's pose in the world when it is known (a plan
// checked against nothing but its own goal holder leaves it open).
struct VerifyGoal {
  VerifyGoal(const HeldBy& h) : held(h) {}  // NOLINT: a holder alone is a goal
  VerifyGoal(const HybridState& s) : held(s.held), needle(s.needle) {}  // NOLINT: so is a state
  HeldBy held;
  std::optional<Pose> needle;
};

class FinalGraspMonitor : public Monitor {
 public:
  explicit FinalGraspMonitor(const VerifyTolerances& tol) : tol_(tol), goal_(HeldBy{}) {}
  void step(const StepView&) override {}
  void finish(const StepView& v) override;
  void judge(Verdict& v) const override;
  void setGoal(const VerifyGoal& goal, const Pose& needle_in_tip) {
    goal_ = goal;
    want_ = needle_in_tip;
  }

 private:
  void judgeAlongWire(Verdict& v) const;
  VerifyTolerances tol_;
  VerifyGoal goal_;
  Pose want_ = Pose::Identity();
  // At the end, per arm (PSM1's first): whether it holds, the needle in its tool tip; and the
  // needle in the world.
  PerArm<bool> holding_;
  PerArm<Pose> got_;
  Pose needle_ = Pose::Identity();
};

class TissueMonitor : public Monitor {
 public:
  explicit TissueMonitor(const Plan& plan) : stretches_(plan) {}
  void step(const StepView& v) override;
  void replanned(const Plan& rest, double t0) override { stretches_.replanned(rest, t0); }
  void judge(Verdict& v) const override;

 private:
  TissueStretches stretches_;
  double deepest_ = 0, deepest_t_ = -1;  // the needle in the pad outside the stretches
};

}  // namespace nr
