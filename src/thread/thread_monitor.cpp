#include "thread/thread_monitor.h"

#include <algorithm>
#include <cmath>

#include "core/number_text.h"
#include "core/report.h"
#include "grasps/grasp_set.h"

namespace nr {

Record ThreadReport::record() const {
  ValueList list;
  for (const ThreadThrow& t : throws)
    list.emplace_back(Record{{"throw", t.number},
                             {"entry_crossing_mm", t.entry_crossing_mm},
                             {"exit_crossing_mm", t.exit_crossing_mm},
                             {"snug_ratio", t.snug_ratio}});
  return {{"segments", segments},
          {"length_m", length_m},
          {"max_stretch", max_stretch},
          {"peak_tension_n", peak_tension_n},
          {"instrument_touch_t", instrument_touch_t},
          {"instrument_touched", instrument_touched.empty() ? Value() : Value(instrument_touched)},
          {"throws", std::move(list)}};
}

ThreadMonitor::ThreadMonitor(const Plan& plan, const ThreadSettings& settings)
    : settings_(settings), stretches_(plan) {
  addSpans(plan, 0);
}

void ThreadMonitor::replanned(const Plan& rest, double t0) {
  stretches_.replanned(rest, t0);
  while (!spans_.empty() && spans_.back().end_t > t0) spans_.pop_back();
  addSpans(rest, t0);
}

void ThreadMonitor::addSpans(const Plan& plan, double t0) {
  for (const Motion& m : plan.motions)
    if (!m.trajectory.empty()) spans_.push_back({t0 + m.trajectory.back().t, m.throw_number});
}

int ThreadMonitor::throwAt(double t) const {
  for (const MotionSpan& s : spans_)
    if (t <= s.end_t + 1e-12) return s.throw_number;
  return spans_.empty() ? 0 : spans_.back().throw_number;
}

std::vector<const TissueStretch*> ThreadMonitor::pulled() const {
  std::vector<const TissueStretch*> out;
  for (const TissueStretch& w : stretches_.list()) {
    if (!w.pulled || !w.drive) continue;
    if (!out.empty() && out.back()->throw_number == w.throw_number) continue;  // a staged drive
    out.push_back(&w);
  }
  return out;
}

void ThreadMonitor::start(const StepView& v) {
  const std::optional<TissuePad>& pad = v.scene.tissuePad();
  if (!pad) return;
  const Pose needle = bodyPose(v.d, v.scene.needleBody());
  thread_ = std::make_unique<SutureThread>(settings_, *pad, SutureThread::tailOf(needle));
  thread_->tipAt(SutureThread::tipOf(needle));
  instruments_.emplace(v.scene);
}

void ThreadMonitor::checkTouch(const StepView& v) {
  if (!std::isnan(touch_t_) || ++steps_ % kTouchEverySteps != 0) return;
  const std::array<bool, 2> holding{v.welds.on(1), v.welds.on(2)};
  const std::optional<InstrumentTouch> touch =
      instruments_->touch(v.m, v.d, thread_->points(), settings_.radius_m + kTouchMarginM, holding,
                          bodyPose(v.d, v.scene.needleBody()));
  if (!touch) return;
  touch_t_ = v.d->time;
  touch_throw_ = throwAt(touch_t_);
  const char* name = mj_id2name(v.m, mjOBJ_GEOM, touch->geom);
  touched_ = name ? name : "geom " + std::to_string(touch->geom);
}

void ThreadMonitor::step(const StepView& v) {
  if (!thread_) return;
  const Pose needle = bodyPose(v.d, v.scene.needleBody());
  thread_->follow(v.m->opt.timestep, needle);
  const double s = thread_->stretch(), t = thread_->tension();
  if (!std::isfinite(s) && std::isnan(nonfinite_t_)) nonfinite_t_ = v.d->time;
  if (s > max_stretch_) max_stretch_ = s, max_stretch_t_ = v.d->time;
  if (t > peak_tension_) peak_tension_ = t, peak_tension_t_ = v.d->time;
  checkTouch(v);
}

void ThreadMonitor::finish(const StepView&) {
  if (thread_) crossings_ = thread_->crossings();
}

std::vector<int> ThreadMonitor::matched(const std::vector<const TissueStretch*>& p) const {
  // In order from the far end, each planned hole (entry, exit, throw by throw) takes the nearest
  // crossing of its kind after the one the hole before took: a crossing missing or extra does
  // not shift the holes after it.
  std::vector<int> out;
  size_t next = 0;
  for (const TissueStretch* w : p)
    for (const bool entry : {true, false}) {
      const Eigen::Vector3d& hole = entry ? w->drive->stitch().entry : w->drive->stitch().exit;
      int best = -1;
      for (size_t j = next; j < crossings_.size(); ++j)
        if (crossings_[j].entry == entry &&
            (best < 0 ||
             (crossings_[j].point - hole).norm() < (crossings_[size_t(best)].point - hole).norm()))
          best = static_cast<int>(j);
      out.push_back(best);
      if (best >= 0) next = size_t(best) + 1;
    }
  return out;
}

ThreadReport ThreadMonitor::report() const {
  ThreadReport r;
  r.segments = settings_.segments;
  r.length_m = settings_.length_m;
  r.max_stretch = max_stretch_;
  r.peak_tension_n = peak_tension_;
  r.instrument_touch_t = touch_t_;
  r.instrument_touched = touched_;
  const std::vector<const TissueStretch*> p = pulled();
  const std::vector<int> at = matched(p);
  for (size_t i = 0; i < p.size(); ++i) {
    ThreadThrow t;
    t.number = p[i]->throw_number;
    const StitchSpec& s = p[i]->drive->stitch();
    const int in = at[2 * i], out = at[2 * i + 1];
    if (in >= 0) t.entry_crossing_mm = (crossings_[size_t(in)].point - s.entry).norm() * 1000;
    if (out >= 0) t.exit_crossing_mm = (crossings_[size_t(out)].point - s.exit).norm() * 1000;
    // The loop into this entry from the previous throw's exit (the first throw has none).
    const int before = i > 0 ? at[2 * i - 1] : -1;
    if (before >= 0 && in > before)
      t.snug_ratio = (crossings_[size_t(in)].arc - crossings_[size_t(before)].arc) /
                     (s.entry - p[i - 1]->drive->stitch().exit).norm();
    r.throws.push_back(t);
  }
  return r;
}

void ThreadMonitor::judge(Verdict& v) const {
  if (!thread_) return;
  const ThreadReport r = report();
  const size_t want = 2 * r.throws.size();
  if (crossings_.size() != want)
    v.failures.push_back("the thread crosses the pad's top " + std::to_string(crossings_.size()) +
                         " times at the end, not the " + std::to_string(want) +
                         " of its throws' entries and exits");
  const double tol_mm = kCrossingToleranceM * 1000;
  for (const ThreadThrow& t : r.throws) {
    const std::string who = "throw " + std::to_string(t.number) + ": the thread ";
    auto hole = [&](double off_mm, const std::string& misses) {
      if (off_mm <= tol_mm) return;
      v.failures.push_back(who + misses + " (" +
                           (std::isnan(off_mm) ? std::string("no crossing there")
                                               : "it crosses " + significant(off_mm) + " mm off") +
                           ", limit " + significant(tol_mm) + " mm)");
    };
    hole(t.entry_crossing_mm, "does not go in at the entry hole");
    hole(t.exit_crossing_mm, "does not come out at the exit hole");
    if (t.number != r.throws.front().number && !(t.snug_ratio <= kSnugRatio))
      v.failures.push_back(who + "loop into the entry is loose: " + significant(t.snug_ratio) +
                           " times the straight distance (snug: at most " +
                           significant(kSnugRatio) + ")");
  }
  if (!std::isnan(touch_t_))
    v.failures.push_back(
        (touch_throw_ > 0 ? "throw " + std::to_string(touch_throw_) + ": " : std::string()) +
        "the thread touches " + touched_ + " at t = " + significant(touch_t_, 4) +
        " s (it may touch only the jaws that hold the needle)");
  if (!std::isnan(nonfinite_t_))
    v.failures.push_back("the thread's state is not finite from t = " +
                         significant(nonfinite_t_, 4) + " s (the needle's pose was)");
  if (max_stretch_ > kMaxStretch)
    v.failures.push_back("the thread stretches " + significant(100 * max_stretch_) +
                         "% at t = " + significant(max_stretch_t_, 4) + " s (limit " +
                         significant(100 * kMaxStretch) + "%)");
  if (peak_tension_ > kTearTensionN)
    v.failures.push_back("the thread pulls " + significant(peak_tension_) +
                         " N at t = " + significant(peak_tension_t_, 4) + " s (tear limit " +
                         significant(kTearTensionN) + " N)");
}

}  // namespace nr
