#include "simulation/monitors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "world/scene_query.h"

namespace nr {
namespace {

constexpr double kRadToDeg = 57.295779513082320876;

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

void NeedleMonitor::step(const StepView& v) {
  const int h = v.planned.holder();
  if (h == 0) return;
  const Pose planned =
      heldNeedle(v.scene.arm(h).base, v.commandOf(h).q, v.grasps[v.planned.graspOf(h)]);
  const Pose actual = bodyPose(v.d, v.scene.needleBody());
  const double e = translationDistance(planned, actual);
  max_rad_ = std::max(max_rad_, rotationDistance(planned, actual));
  if (e > max_m_) {
    max_m_ = e;
    worst_t_ = v.d->time;
  }
}

void NeedleMonitor::judge(Verdict& v) const {
  v.max_needle_error_mm = max_m_ * 1000;
  v.max_needle_error_deg = max_rad_ * kRadToDeg;
  v.needle_dropped = max_m_ > tol_.needle_m || v.max_needle_error_deg > tol_.needle_deg;
  if (v.needle_dropped)
    v.failures.push_back("needle dropped: it left its planned pose by " +
                         fmt(v.max_needle_error_mm) + " mm / " + fmt(v.max_needle_error_deg) +
                         " deg (limit " + fmt(tol_.needle_m * 1000) + " mm / " +
                         fmt(tol_.needle_deg) + " deg), worst at t = " + fmt(worst_t_, 4) + " s");
}

void HoldMonitor::step(const StepView& v) {
  if (v.welds.on(1) || v.welds.on(2)) return;
  if (first_without_ < 0) first_without_ = v.d->time;
  without_s_ += v.m->opt.timestep;
}

void HoldMonitor::weldFailed(int arm, double t) {
  failed_.push_back("PSM" + std::to_string(arm) + " at t = " + fmt(t, 4) + " s");
}

void HoldMonitor::judge(Verdict& v) const {
  if (first_without_ >= 0)
    v.failures.push_back("no gripper held the needle for " + fmt(without_s_, 3) +
                         " s, first at t = " + fmt(first_without_, 4) + " s");
  for (const std::string& g : failed_)
    v.failures.push_back("grasp weld failed to engage: " + g +
                         " (the needle was not where the grasp puts it)");
}

void ContactMonitor::step(const StepView& v) {
  const SceneModel& sc = v.scene;
  for (int i = 0; i < v.d->ncon; ++i) {
    const mjContact& c = v.d->contact[i];
    const int jaw_arm = sc.jawArmOfGeom(c.geom1) | sc.jawArmOfGeom(c.geom2);
    const bool with_needle = sc.isNeedleGeom(c.geom1) || sc.isNeedleGeom(c.geom2);
    if (with_needle && jaw_arm != 0 && (v.welds.on(jaw_arm) || v.planned.atNeedle(jaw_arm)))
      continue;
    std::string b1 = sc.bodyName(v.m->geom_bodyid[c.geom1]),
                b2 = sc.bodyName(v.m->geom_bodyid[c.geom2]);
    if (b2 < b1) std::swap(b1, b2);
    if (seen_.insert({b1, b2}).second) events_.push_back(Event{v.d->time, b1, b2});
  }
}

void ContactMonitor::judge(Verdict& v) const {
  v.unexpected_contacts = static_cast<int>(events_.size());
  for (const Event& e : events_)
    v.failures.push_back("unexpected contact between " + e.body1 + " and " + e.body2 +
                         " at t = " + fmt(e.t, 4) + " s");
}

void SaturationMonitor::step(const StepView& v) {
  for (int i = 0; i < v.m->nu; ++i) {
    if (!v.m->actuator_forcelimited[i]) continue;
    constexpr double kAtLimit = 1e-9;  // N or N m: at the limit up to its float rounding
    if (std::abs(v.d->actuator_force[i]) >= v.m->actuator_forcerange[2 * i + 1] - kAtLimit) {
      if (steps_++ == 0) {
        const char* n = mj_id2name(v.m, mjOBJ_ACTUATOR, i);
        first_ = n ? n : "actuator";
      }
    }
  }
}

void SaturationMonitor::judge(Verdict& v) const {
  if (steps_ > 0)
    v.failures.push_back("actuator " + first_ + " saturated (" + std::to_string(steps_) +
                         " steps at its force limit)");
}

void TrackingMonitor::step(const StepView& v) {
  for (int a = 1; a <= 2; ++a) {
    const Eigen::Vector3d cmd =
        v.scene.arm(a).base * PsmKinematics::forward(v.commandOf(a).q).translation();
    const Eigen::Vector3d got =
        Eigen::Map<const Eigen::Vector3d>(v.d->site_xpos + 3 * v.scene.arm(a).tip_site);
    max_m_ = std::max(max_m_, (cmd - got).norm());
  }
}

void TrackingMonitor::judge(Verdict& v) const { v.max_tracking_error_mm = max_m_ * 1000; }

void FinalGraspMonitor::finish(const StepView& v) {
  needle_ = bodyPose(v.d, v.scene.needleBody());
  // The goal is set after the run (Verifier::verdict): both arms are read.
  for (int arm : kArmNumbers) {
    holding_(arm) = v.welds.on(arm);
    got_(arm) = sitePose(v.d, v.scene.arm(arm).tip_site).inverse() * needle_;
  }
}

void FinalGraspMonitor::judge(Verdict& v) const {
  if (goal_.needle) {
    v.final_needle_error_mm = translationDistance(*goal_.needle, needle_) * 1000;
    v.final_needle_error_deg = rotationDistance(*goal_.needle, needle_) * kRadToDeg;
    if (v.final_needle_error_mm > tol_.final_m * 1000 || v.final_needle_error_deg > tol_.final_deg)
      v.failures.push_back("the needle ends " + fmt(v.final_needle_error_mm) + " mm / " +
                           fmt(v.final_needle_error_deg) + " deg from the goal pose (limit " +
                           fmt(tol_.final_m * 1000) + " mm / " + fmt(tol_.final_deg) + " deg)");
  }
  const int g = goal_.held.arm;
  if (!holding_(g)) {
    v.failures.push_back("PSM" + std::to_string(goal_.held.arm) +
                         " does not hold the needle at the end");
    v.final_grasp_error_mm = v.final_grasp_error_deg = std::nan("");
    return;
  }
  v.final_grasp_error_mm = translationDistance(want_, got_(g)) * 1000;
  v.final_grasp_error_deg = rotationDistance(want_, got_(g)) * kRadToDeg;
  if (v.final_grasp_error_mm > tol_.final_m * 1000 || v.final_grasp_error_deg > tol_.final_deg)
    v.failures.push_back("final grasp is off the goal grasp " + std::to_string(goal_.held.grasp) +
                         " by " + fmt(v.final_grasp_error_mm) + " mm / " +
                         fmt(v.final_grasp_error_deg) + " deg (limit " + fmt(tol_.final_m * 1000) +
                         " mm / " + fmt(tol_.final_deg) + " deg)");
}

}  // namespace nr

namespace nr {

StitchMonitor::StitchMonitor(const Plan& plan, double tolerance_m) : tol_(tolerance_m) {
  for (const Motion& m : plan.motions) {
    if (m.type != Motion::Type::kDrive || m.trajectory.empty()) continue;
    try {
      drive_ = std::make_unique<NeedleDrive>(m.stitch, kNeedleRadius);
    } catch (const std::invalid_argument&) {
      bad_drive_ = true;  // the plan checker says why
    }
    drive_from_ = m.trajectory.front().t;
    break;
  }
}

void StitchMonitor::step(const StepView& v) {
  const std::optional<TissuePad>& pad = v.scene.tissuePad();
  if (!pad) return;
  const Pose needle = bodyPose(v.d, v.scene.needleBody());
  const double t = v.d->time;
  if (!drive_ || t < drive_from_) {
    // Touching is entering: the wire's surface below the top plane.
    const double depth = -pad->needleHeight(needle);
    if (depth > deepest_) {
      deepest_ = depth;
      deepest_t_ = t;
    }
    return;
  }
  const Eigen::Vector3d tip = needle * Eigen::Vector3d(-kNeedleRadius, 0, 0);
  entry_ = std::min(entry_, (tip - drive_->stitch().entry).norm());
  exit_ = std::min(exit_, (tip - drive_->stitch().exit).norm());
  // The needle's points below the surface, every 2 deg of arc (0.4 mm apart).
  constexpr int kPoints = 91;
  for (int i = 0; i < kPoints; ++i) {
    const double a = NeedleDrive::kPi * i / (kPoints - 1);
    const Eigen::Vector3d p =
        needle * Eigen::Vector3d(kNeedleRadius * std::cos(a), kNeedleRadius * std::sin(a), 0);
    if (pad->height(p) >= 0) continue;
    const double off = drive_->offCircle(p);
    if (off > off_) {
      off_ = off;
      off_t_ = t;
    }
  }
}

void StitchMonitor::judge(Verdict& v) const {
  if (deepest_t_ >= 0)
    v.failures.push_back("the needle enters the tissue pad outside a drive (" +
                         fmt(deepest_ * 1000) + " mm deep at t = " + fmt(deepest_t_, 4) + " s)");
  if (bad_drive_) v.failures.push_back("the plan's drive is not a stitch the needle can make");
  if (!drive_) return;
  v.entry_error_mm = entry_ * 1000;
  v.exit_error_mm = exit_ * 1000;
  v.max_off_circle_mm = off_ * 1000;
  if (entry_ > tol_)
    v.failures.push_back("the needle tip misses the entry point by " + fmt(entry_ * 1000) +
                         " mm (limit " + fmt(tol_ * 1000) + " mm)");
  if (exit_ > tol_)
    v.failures.push_back("the needle tip misses the exit point by " + fmt(exit_ * 1000) +
                         " mm (limit " + fmt(tol_ * 1000) + " mm)");
  if (off_ > tol_)
    v.failures.push_back("the needle strays " + fmt(off_ * 1000) +
                         " mm from its drive circle below the surface at t = " + fmt(off_t_, 4) +
                         " s (limit " + fmt(tol_ * 1000) + " mm)");
}

}  // namespace nr
