#include "tasks/stitch/drive_monitor.h"

#include <cmath>

#include "core/number_text.h"
#include "core/report.h"
#include "grasps/grasp_set.h"
#include "scene/scene_model.h"

namespace nr {

void DriveMonitor::replanned(const Plan& rest, double t0) {
  measured_.resize(stretches_.replanned(rest, t0));
  measured_.resize(stretches_.list().size());
}

void DriveMonitor::measureInTissue(const TissueStretch& w, Measured& m, const Pose& needle,
                                   const TissuePad& pad, double t) const {
  const bool driving = t <= w.drive_to;
  if (driving) {
    const Eigen::Vector3d tip = needleTip(needle);
    m.entry = std::min(m.entry, (tip - w.drive->stitch().entry).norm());
    m.exit = std::min(m.exit, (tip - w.drive->stitch().exit).norm());
  }
  // The needle's points below the surface, every 2 deg of arc (0.4 mm apart).
  constexpr int kPoints = 91;
  double& worst = driving ? m.off : m.pull_off;
  double& worst_t = driving ? m.off_t : m.pull_off_t;
  for (int i = 0; i < kPoints; ++i) {
    const double a = NeedleDrive::kPi * i / (kPoints - 1);
    const Eigen::Vector3d p =
        needle * Eigen::Vector3d(kNeedleRadius * std::cos(a), kNeedleRadius * std::sin(a), 0);
    if (pad.height(p) >= 0) continue;
    const double off = w.drive->offCircle(p);
    if (off > worst) {
      worst = off;
      worst_t = t;
    }
  }
}

void DriveMonitor::step(const StepView& v) {
  const std::optional<TissuePad>& pad = v.scene.tissuePad();
  if (!pad) return;
  const Pose needle = bodyPose(v.d, v.scene.needleBody());
  const double t = v.d->time;
  const std::vector<TissueStretch>& list = stretches_.list();
  for (size_t i = 0; i < list.size(); ++i) {
    const TissueStretch& w = list[i];
    Measured& m = measured_[i];
    if (w.pulled && t >= w.pull_to && std::isnan(m.pulled_height))
      m.pulled_height = arcLowestHeight(needle, kNeedleRadius, pad->top, pad->normal);
  }
  const TissueStretch* w = stretches_.at(t);
  if (!w) return;
  Measured& m = measured_[static_cast<size_t>(w - list.data())];
  measureInTissue(*w, m, needle, *pad, t);
  measureTissueHold(v, m, needle, t);
}

void DriveMonitor::measureTissueHold(const StepView& v, Measured& m, const Pose& needle, double t) {
  // From where the tissue took the needle: how far it then moves while no jaws hold it.
  if (!(v.planned.holder() == 0 && v.planned.needle)) {
    held_from_.reset();
    return;
  }
  if (!held_from_) held_from_ = needle;
  const double moved = translationDistance(*held_from_, needle);
  if (moved > m.tissue_hold) {
    m.tissue_hold = moved;
    m.tissue_hold_t = t;
  }
}

DriveMeasure DriveMonitor::judged(size_t i, std::vector<std::string>* failures) const {
  const TissueStretch& w = stretches_.list()[i];
  const Measured& m = measured_[i];
  const std::string who =
      w.throw_number > 0 ? "throw " + std::to_string(w.throw_number) + ": " : "";
  const size_t before = failures->size();
  const std::string limit = " (limit " + significant(tol_ * 1000) + " mm)";
  if (m.entry > tol_)
    failures->push_back(who + "the needle tip misses the entry point by " +
                        significant(m.entry * 1000) + " mm" + limit);
  if (m.exit > tol_)
    failures->push_back(who + "the needle tip misses the exit point by " +
                        significant(m.exit * 1000) + " mm" + limit);
  if (m.off > tol_)
    failures->push_back(who + "the needle strays " + significant(m.off * 1000) +
                        " mm from its drive circle below the surface at t = " +
                        significant(m.off_t, 4) + " s" + limit);
  if (m.pull_off > tol_)
    failures->push_back(who + "the needle strays " + significant(m.pull_off * 1000) +
                        " mm from its circle below the surface while it is taken and pulled, at "
                        "t = " +
                        significant(m.pull_off_t, 4) + " s" + limit);
  if (m.tissue_hold > kTissueHoldM)
    failures->push_back(
        who + "the needle moves " + significant(m.tissue_hold * 1000) +
        " mm while the tissue alone holds it, at t = " + significant(m.tissue_hold_t, 4) +
        " s (limit " + significant(kTissueHoldM * 1000) + " mm)");
  const bool pulled_out = w.pulled && m.pulled_height >= pulled_m_;
  if (w.pulled && !pulled_out)
    failures->push_back(
        who + "the pull leaves the needle's lowest point " + significant(m.pulled_height * 1000) +
        " mm above the pad (it must be out, " + significant(pulled_m_ * 1000) + " mm above)");
  DriveMeasure out;
  out.number = w.throw_number;
  out.entry_error_mm = m.entry * 1000;
  out.exit_error_mm = m.exit * 1000;
  out.max_off_circle_mm = m.off * 1000;
  if (w.pulled) {
    out.pull_max_off_circle_mm = m.pull_off * 1000;
    out.pulled_height_mm = m.pulled_height * 1000;
  }
  out.tissue_hold_motion_mm = m.tissue_hold * 1000;
  out.pulled_out = pulled_out;
  out.verified = failures->size() == before;
  return out;
}

void DriveMonitor::judge(Verdict& v) const {
  if (!saw_pad_) return;
  if (stretches_.badDrive())
    v.failures.push_back("the plan's drive is not a stitch the needle can make");
  for (size_t i = 0; i < measured_.size(); ++i) judged(i, &v.failures);
}

std::vector<DriveMeasure> DriveMonitor::measures() const {
  std::vector<DriveMeasure> out;
  if (!saw_pad_) return out;
  std::vector<std::string> scratch;
  for (size_t i = 0; i < measured_.size(); ++i) out.push_back(judged(i, &scratch));
  return out;
}

}  // namespace nr
