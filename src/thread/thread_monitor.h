// Owns the suture thread in an executed run and what it is judged by (docs/INTERFACES.md, "The
// suture thread"): the thread (suture_thread.h) follows the needle's tail at every physics step,
// its holes made where the executed tip passes the pad's top. At the end, the thread must cross
// the pad's top only at the plan's holes, within the tolerance, entry then exit, throw by throw
// in order from its far end; each loop from one throw's exit to the next one's entry must lie
// snug; and over the run it must never stretch or pull harder than its
// limits, nor touch an instrument but the jaws that hold the needle (instrument_touch.h,
// checked every kTouchEverySteps steps). The holes it is judged against are the drives' of the plan
// (and of any rest a supervisor gives); only pulled throws draw the thread through.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/record.h"
#include "simulation/monitor.h"
#include "simulation/tissue_stretches.h"
#include "thread/instrument_touch.h"
#include "thread/suture_thread.h"

namespace nr {

struct ThreadThrow {
  int number = 0;  // the throw, from 1
  double entry_crossing_mm = std::numeric_limits<double>::quiet_NaN();
  double exit_crossing_mm = std::numeric_limits<double>::quiet_NaN();
  // The loop's length above the pad over the straight distance from the previous throw's exit
  // to this entry (NaN for the first throw, which has none).
  double snug_ratio = std::numeric_limits<double>::quiet_NaN();
};

struct ThreadReport {
  int segments = 0;
  double length_m = 0;
  double max_stretch = 0;  // a fraction: 0.02 is 2%
  double peak_tension_n = 0;
  double instrument_touch_t = std::numeric_limits<double>::quiet_NaN();  // the first; NaN: none
  std::string instrument_touched;                                        // its geom
  std::vector<ThreadThrow> throws;
  Record record() const;  // report.json's "thread"
};

class ThreadMonitor : public Monitor {
 public:
  static constexpr double kMaxStretch = 0.02, kTearTensionN = 2, kSnugRatio = 1.2;
  static constexpr double kCrossingToleranceM = 0.001;
  // The thread is checked against the instruments every this many steps (10 ms at 1 ms: at the
  // instruments' few millimetres a second, far less than the touch margin), within
  // kTouchMarginM of its axis beyond its radius.
  static constexpr int kTouchEverySteps = 10;
  static constexpr double kTouchMarginM = 0.00025;
  ThreadMonitor(const Plan& plan, const ThreadSettings& settings);
  void start(const StepView& v) override;
  void step(const StepView& v) override;
  void replanned(const Plan& rest, double t0) override;
  void finish(const StepView& v) override;
  void judge(Verdict& v) const override;
  // None before the run starts, and in a scene with no pad.
  const SutureThread* thread() const { return thread_.get(); }
  ThreadReport report() const;

 private:
  // The pulled throws' holes, in order.
  std::vector<const TissueStretch*> pulled() const;
  // For each pulled throw's entry and exit in turn, the crossing it is matched to (-1: none).
  std::vector<int> matched(const std::vector<const TissueStretch*>& p) const;
  // The first instrument the thread touches, once every kTouchEverySteps steps.
  void checkTouch(const StepView& v);
  // The throw (from 1; 0: none) of the motion in force at time `t`.
  int throwAt(double t) const;
  // Each motion's end time in the run and its throw, in order (`replanned` replaces the rest).
  struct MotionSpan {
    double end_t = 0;
    int throw_number = 0;
  };
  void addSpans(const Plan& plan, double t0);
  ThreadSettings settings_;
  TissueStretches stretches_;
  std::vector<MotionSpan> spans_;
  std::unique_ptr<SutureThread> thread_;
  std::optional<InstrumentGeoms> instruments_;
  long steps_ = 0;
  double touch_t_ = std::numeric_limits<double>::quiet_NaN();
  std::string touched_;
  int touch_throw_ = 0;
  double max_stretch_ = 0, max_stretch_t_ = 0, peak_tension_ = 0, peak_tension_t_ = 0;
  double nonfinite_t_ = std::numeric_limits<double>::quiet_NaN();  // when it first was
  std::vector<ThreadCrossing> crossings_;                          // at the end
};

}  // namespace nr
