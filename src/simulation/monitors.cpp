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
  const std::optional<Pose>& caught = v.welds.held(h);
  if (caught && v.d->time < v.welds.settledAt() + kSettleS) return;
  const Pose planned = v.scene.arm(h).base * PsmKinematics::forward(v.commandOf(h).q) *
                       (caught ? *caught : v.grasps[v.planned.graspOf(h)].needle_in_tip);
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
  const int g1 = v.planned.graspOf(1), g2 = v.planned.graspOf(2);
  if (g1 >= 0 && g2 >= 0 && v.grasps.sector(g1) == v.grasps.sector(g2) && shared_sector_t_ < 0)
    shared_sector_t_ = v.d->time;
  if (v.welds.on(1) || v.welds.on(2)) return;
  if (first_without_ < 0) first_without_ = v.d->time;
  without_s_ += v.m->opt.timestep;
}

void HoldMonitor::weldFailed(int arm, double t) {
  failed_.push_back("PSM" + std::to_string(arm) + " at t = " + fmt(t, 4) + " s");
}

void HoldMonitor::judge(Verdict& v) const {
  if (shared_sector_t_ >= 0)
    v.failures.push_back("two grippers hold one arc sector at once, first at t = " +
                         fmt(shared_sector_t_, 4) + " s");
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
  if (tol_.along_wire) return judgeAlongWire(v);
  v.final_grasp_error_mm = translationDistance(want_, got_(g)) * 1000;
  v.final_grasp_error_deg = rotationDistance(want_, got_(g)) * kRadToDeg;
  if (v.final_grasp_error_mm > tol_.final_m * 1000 || v.final_grasp_error_deg > tol_.final_deg)
    v.failures.push_back("final grasp is off the goal grasp " + std::to_string(goal_.held.grasp) +
                         " by " + fmt(v.final_grasp_error_mm) + " mm / " +
                         fmt(v.final_grasp_error_deg) + " deg (limit " + fmt(tol_.final_m * 1000) +
                         " mm / " + fmt(tol_.final_deg) + " deg)");
}

void FinalGraspMonitor::judgeAlongWire(Verdict& v) const {
  const GraspDifference d = graspDifference(want_, got_(goal_.held.arm));
  const int sector = graspDifference(want_, want_).sector;
  v.final_grasp_error_mm = d.slide_m * 1000;
  v.final_grasp_error_deg = d.roll_rad * kRadToDeg;
  if (!tol_.judge_final_grasp) return;
  if (v.final_grasp_error_mm > tol_.final_slide_m * 1000 ||
      v.final_grasp_error_deg > tol_.final_roll_deg || d.sector != sector)
    v.failures.push_back("final grasp is off the goal grasp " + std::to_string(goal_.held.grasp) +
                         " by " + fmt(v.final_grasp_error_mm) + " mm along the wire / " +
                         fmt(v.final_grasp_error_deg) + " deg of roll, in sector " +
                         std::to_string(d.sector) + " (limit " + fmt(tol_.final_slide_m * 1000) +
                         " mm / " + fmt(tol_.final_roll_deg) + " deg, sector " +
                         std::to_string(sector) + ")");
}

}  // namespace nr

namespace nr {

StitchMonitor::StitchMonitor(const Plan& plan, double tolerance_m, double pulled_m)
    : tol_(tolerance_m), pulled_m_(pulled_m) {
  addThrows(plan, 0);
}

void StitchMonitor::replanned(const Plan& rest, double t0) {
  // A rest starts where a motion ended, at the first step past it: a drive it replaces may be
  // due to begin at that very instant, so every drive not over by t0 gives way.
  while (!throws_.empty() && throws_.back().drive_to > t0) throws_.pop_back();
  addThrows(rest, t0);
}

void StitchMonitor::addThrows(const Plan& plan, double t0) {
  bool after_bad_drive = false;
  for (const Motion& m : plan.motions) {
    if (!m.inTissue() || m.trajectory.empty()) continue;
    const double from = t0 + m.trajectory.front().t, to = t0 + m.trajectory.back().t;
    if (m.type == Motion::Type::kDrive) {
      Throw w;
      w.number = m.throw_number;
      try {
        w.drive = std::make_unique<NeedleDrive>(m.stitch, kNeedleRadius, m.psi_out);
      } catch (const std::invalid_argument&) {
        bad_drive_ = true;  // the plan checker says why
        after_bad_drive = true;
        continue;
      }
      after_bad_drive = false;
      w.drive_from = from;
      w.drive_to = to;
      throws_.push_back(std::move(w));
    } else if (!throws_.empty() && !after_bad_drive) {  // the throw's tip handoff and pull
      Throw& w = throws_.back();
      if (w.pull_to < 0) w.pull_from = from;
      w.pull_to = to;
      w.pulled |= m.type == Motion::Type::kPull;
    }
  }
}

void StitchMonitor::measureInTissue(Throw& w, const Pose& needle, const TissuePad& pad, double t) {
  const bool driving = t <= w.drive_to;
  if (driving) {
    const Eigen::Vector3d tip = needle * Eigen::Vector3d(-kNeedleRadius, 0, 0);
    w.entry = std::min(w.entry, (tip - w.drive->stitch().entry).norm());
    w.exit = std::min(w.exit, (tip - w.drive->stitch().exit).norm());
  }
  // The needle's points below the surface, every 2 deg of arc (0.4 mm apart).
  constexpr int kPoints = 91;
  double& worst = driving ? w.off : w.pull_off;
  double& worst_t = driving ? w.off_t : w.pull_off_t;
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

void StitchMonitor::step(const StepView& v) {
  const std::optional<TissuePad>& pad = v.scene.tissuePad();
  if (!pad) return;
  const Pose needle = bodyPose(v.d, v.scene.needleBody());
  const double t = v.d->time;
  for (size_t i = 0; i < throws_.size(); ++i) {
    Throw& w = throws_[i];
    // A stitch's last drive leaves the needle in the tissue: it may stay there to the end.
    const bool last_open = !w.pulled && i + 1 == throws_.size();
    const double until =
        last_open ? std::numeric_limits<double>::infinity() : std::max(w.drive_to, w.pull_to);
    if (w.pulled && t >= w.pull_to && std::isnan(w.pulled_height))
      w.pulled_height = arcLowestHeight(needle, kNeedleRadius, pad->top, pad->normal);
    if (t < w.drive_from || t > until) continue;
    measureInTissue(w, needle, *pad, t);
    return;
  }
  // Touching is entering: the wire's surface below the top plane.
  const double depth = -pad->needleHeight(needle);
  if (depth > deepest_) {
    deepest_ = depth;
    deepest_t_ = t;
  }
}

void StitchMonitor::judgeThrow(const Throw& w, Verdict& v) const {
  const std::string who = w.number > 0 ? "throw " + std::to_string(w.number) + ": " : "";
  const size_t before = v.failures.size();
  const std::string limit = " (limit " + fmt(tol_ * 1000) + " mm)";
  if (w.entry > tol_)
    v.failures.push_back(who + "the needle tip misses the entry point by " + fmt(w.entry * 1000) +
                         " mm" + limit);
  if (w.exit > tol_)
    v.failures.push_back(who + "the needle tip misses the exit point by " + fmt(w.exit * 1000) +
                         " mm" + limit);
  if (w.off > tol_)
    v.failures.push_back(who + "the needle strays " + fmt(w.off * 1000) +
                         " mm from its drive circle below the surface at t = " + fmt(w.off_t, 4) +
                         " s" + limit);
  if (w.pull_off > tol_)
    v.failures.push_back(who + "the needle strays " + fmt(w.pull_off * 1000) +
                         " mm from its circle below the surface while it is taken and pulled, at "
                         "t = " +
                         fmt(w.pull_off_t, 4) + " s" + limit);
  const bool pulled_out = w.pulled && w.pulled_height >= pulled_m_;
  if (w.pulled && !pulled_out)
    v.failures.push_back(who + "the pull leaves the needle's lowest point " +
                         fmt(w.pulled_height * 1000) + " mm above the pad (it must be out, " +
                         fmt(pulled_m_ * 1000) + " mm above)");
  Verdict::Throw out;
  out.number = w.number;
  out.entry_error_mm = w.entry * 1000;
  out.exit_error_mm = w.exit * 1000;
  out.max_off_circle_mm = w.off * 1000;
  if (w.pulled) {
    out.pull_max_off_circle_mm = w.pull_off * 1000;
    out.pulled_height_mm = w.pulled_height * 1000;
  }
  out.pulled_out = pulled_out;
  out.verified = v.failures.size() == before;
  v.throws.push_back(out);
}

void StitchMonitor::judge(Verdict& v) const {
  if (deepest_t_ >= 0)
    v.failures.push_back("the needle enters the tissue pad outside a drive (" +
                         fmt(deepest_ * 1000) + " mm deep at t = " + fmt(deepest_t_, 4) + " s)");
  if (bad_drive_) v.failures.push_back("the plan's drive is not a stitch the needle can make");
  for (const Throw& w : throws_) judgeThrow(w, v);
  if (throws_.empty()) return;
  // A stitch's errors (the first throw's), as the report's stitch section gives them.
  v.entry_error_mm = v.throws.front().entry_error_mm;
  v.exit_error_mm = v.throws.front().exit_error_mm;
  v.max_off_circle_mm = v.throws.front().max_off_circle_mm;
}

}  // namespace nr
