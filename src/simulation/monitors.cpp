#include "simulation/monitors.h"

#include <cmath>
#include <stdexcept>

#include "core/number_text.h"
#include "scene/scene_query.h"

namespace nr {

void NeedleMonitor::step(const StepView& v) {
  const int h = v.planned.holder();
  if (h == 0) return;
  const std::optional<Pose>& caught = v.welds.held(h);
  if (caught && v.d->time < v.welds.settledAt() + kSettleS) return;
  const Pose planned = heldNeedle(v.scene.arm(h).base, v.commandOf(h).q,
                                  caught ? *caught : v.grasps[v.planned.graspOf(h)].needle_in_tip);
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
    v.failures.push_back(
        "needle dropped: it left its planned pose by " + significant(v.max_needle_error_mm) +
        " mm / " + significant(v.max_needle_error_deg) + " deg (limit " +
        significant(tol_.needle_m * 1000) + " mm / " + significant(tol_.needle_deg) +
        " deg), worst at t = " + significant(worst_t_, 4) + " s");
}

void HoldMonitor::step(const StepView& v) {
  const int g1 = v.planned.graspOf(1), g2 = v.planned.graspOf(2);
  if (g1 >= 0 && g2 >= 0 && v.grasps.sector(g1) == v.grasps.sector(g2) && shared_sector_t_ < 0)
    shared_sector_t_ = v.d->time;
  // A re-grip's needle is the tissue's to hold while neither gripper does.
  if (v.welds.on(1) || v.welds.on(2) || v.welds.tissueHolds()) return;
  if (first_without_ < 0) first_without_ = v.d->time;
  without_s_ += v.m->opt.timestep;
}

void HoldMonitor::weldFailed(int arm, double t) {
  failed_.push_back("PSM" + std::to_string(arm) + " at t = " + significant(t, 4) + " s");
}

void HoldMonitor::judge(Verdict& v) const {
  if (shared_sector_t_ >= 0)
    v.failures.push_back("two grippers hold one arc sector at once, first at t = " +
                         significant(shared_sector_t_, 4) + " s");
  if (first_without_ >= 0)
    v.failures.push_back("no gripper held the needle for " + significant(without_s_, 3) +
                         " s, first at t = " + significant(first_without_, 4) + " s");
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
                         " at t = " + significant(e.t, 4) + " s");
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
      v.failures.push_back("the needle ends " + significant(v.final_needle_error_mm) + " mm / " +
                           significant(v.final_needle_error_deg) +
                           " deg from the goal pose (limit " + significant(tol_.final_m * 1000) +
                           " mm / " + significant(tol_.final_deg) + " deg)");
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
                         " by " + significant(v.final_grasp_error_mm) + " mm / " +
                         significant(v.final_grasp_error_deg) + " deg (limit " +
                         significant(tol_.final_m * 1000) + " mm / " + significant(tol_.final_deg) +
                         " deg)");
}

void FinalGraspMonitor::judgeAlongWire(Verdict& v) const {
  const GraspDifference d = graspDifference(want_, got_(goal_.held.arm));
  const int sector = graspDifference(want_, want_).sector;
  v.final_grasp_error_mm = d.slide_m * 1000;
  v.final_grasp_error_deg = d.roll_rad * kRadToDeg;
  if (!tol_.judge_final_grasp) return;
  if (v.final_grasp_error_mm > tol_.final_slide_m * 1000 ||
      v.final_grasp_error_deg > tol_.final_roll_deg || d.sector != sector)
    v.failures.push_back(
        "final grasp is off the goal grasp " + std::to_string(goal_.held.grasp) + " by " +
        significant(v.final_grasp_error_mm) + " mm along the wire / " +
        significant(v.final_grasp_error_deg) + " deg of roll, in sector " +
        std::to_string(d.sector) + " (limit " + significant(tol_.final_slide_m * 1000) + " mm / " +
        significant(tol_.final_roll_deg) + " deg, sector " + std::to_string(sector) + ")");
}

}  // namespace nr

namespace nr {

void TissueMonitor::step(const StepView& v) {
  const std::optional<TissuePad>& pad = v.scene.tissuePad();
  if (!pad || stretches_.at(v.d->time)) return;
  // Touching is entering: the wire's surface below the top plane.
  const double depth = -pad->needleHeight(bodyPose(v.d, v.scene.needleBody()));
  if (depth > deepest_) {
    deepest_ = depth;
    deepest_t_ = v.d->time;
  }
}

void TissueMonitor::judge(Verdict& v) const {
  if (deepest_t_ >= 0)
    v.failures.push_back("the needle enters the tissue pad outside a drive (" +
                         significant(deepest_ * 1000) +
                         " mm deep at t = " + significant(deepest_t_, 4) + " s)");
}

}  // namespace nr
