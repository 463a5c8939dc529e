#include "world/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace nr {

bool World::needleInView(const Pose& needle) const {
  const Pose& cam = scene->endoscopeCamera();
  const Eigen::Vector3d v = cam.linear().transpose() * (needle.translation() - cam.translation());
  const double ahead = -v.z();
  if (ahead < kViewMinDistance) return false;
  return std::atan2(v.head<2>().norm(), ahead) <= kViewMargin * 0.5 * scene->endoscopeFovyRad();
}

std::string SampleCheck::describe() const {
  std::ostringstream s;
  switch (fault) {
    case Fault::kNone:
      return "valid";
    case Fault::kNoHolder:
      return "no arm holds the needle, and the tissue does not (it holds one only on a drive's "
             "circle, its wire 0.2 mm deep)";
    case Fault::kBadHolder:
      return "the holder is not arm 1 or 2 with a grasp of the set";
    case Fault::kUnreachable:
      return "PSM" + std::to_string(arm) + " cannot hold the needle there: " + nr::describe(ik);
    case Fault::kJointLimits:
      s << "PSM" << arm << " joint " << PsmKinematics::jointName(joint) << " is outside its limits";
      return s.str();
    case Fault::kHoldersDisagree:
      return "the needle poses implied by the two holding arms disagree";
    case Fault::kSameSector:
      return "both grippers hold the same arc sector";
    case Fault::kOutOfView:
      return "the needle is outside the endoscope's view";
    case Fault::kInTissue:
      if (tissue < 0) {
        s << "the needle enters the tissue pad (" << -tissue * 1000
          << " mm deep) off every drive's circle";
      } else {
        s << "the needle comes within the " << required * 1000
          << " mm clearance of the tissue pad (" << tissue * 1000 << " mm)";
      }
      return s.str();
    case Fault::kOffDrive:
      return "a drive sample's needle is off its drive circle";
    case Fault::kCollision: {
      if (contacts.empty()) return "something comes within the planning clearance";
      // The nearest pair names the fault; "touches" only for one that does.
      const ContactPair& k = *std::min_element(
          contacts.begin(), contacts.end(),
          [](const ContactPair& x, const ContactPair& y) { return x.distance < y.distance; });
      if (k.distance < 0) {
        s << k.body1 << " touches " << k.body2;
      } else {
        s << k.body1 << " comes within the " << SceneModel::kPlanningClearance * 1000
          << " mm clearance of " << k.body2 << " (" << k.distance * 1000 << " mm)";
      }
      return s.str();
    }
  }
  return "";
}

const Pose& ImpliedNeedles::of(const World& world, int arm, const WorldSample& s) {
  Entry& e = last_(arm);
  if (!e.valid || e.grasp != s.graspOf(arm) || e.q != s.joints(arm))
    e = Entry{true, s.joints(arm), s.graspOf(arm),
              world.needleFromJoints(arm, s.joints(arm), s.graspOf(arm))};
  return e.needle;
}

SampleCheck World::checkRules(const WorldSample& s, double required,
                              ImpliedNeedles* implied_needles) const {
  SampleCheck r;
  auto fail = [&r](Fault f) {
    r.fault = f;
    return r;
  };
  for (int a = 0; a < 2; ++a)
    if (s.grasp[a] >= 0 && !grasps.contains(s.grasp[a])) return fail(Fault::kBadHolder);
  // Nobody holds the needle: only the tissue can, on a drive's circle with its wire at least
  // kTissueHoldDepthM deep in the pad.
  if (s.holder() == 0 && !(s.drive && !s.lifting && scene->tissuePad() &&
                           scene->tissuePad()->needleHeight(s.needle) < -kTissueHoldDepthM))
    return fail(Fault::kNoHolder);
  for (int arm : kArmNumbers) {
    if (!PsmKinematics::withinLimits(s.joints(arm), &r.joint)) {
      r.arm = arm;
      return fail(Fault::kJointLimits);
    }
  }
  // Where each holder puts the needle.
  for (int arm : kArmNumbers) {
    if (s.graspOf(arm) < 0) continue;
    const Pose implied = implied_needles ? implied_needles->of(*this, arm, s)
                                         : needleFromJoints(arm, s.joints(arm), s.graspOf(arm));
    // |R1 - R2| (Frobenius) is 2 sqrt(2) sin(angle / 2): sqrt(2) times the angle, to far
    // below the tolerance's own precision.
    if (translationDistance(implied, s.needle) > kAgreeM ||
        (implied.linear() - s.needle.linear()).norm() > std::sqrt(2.0) * kAgreeRad)
      return fail(Fault::kHoldersDisagree);
  }
  if (s.grasp[0] >= 0 && s.grasp[1] >= 0 && grasps.sector(s.grasp[0]) == grasps.sector(s.grasp[1]))
    return fail(Fault::kSameSector);
  if (!needleInView(s.needle)) return fail(Fault::kOutOfView);
  if (scene->tissuePad()) {
    if (s.drive) {
      if (!s.drive_step && !s.drive->onCircle(s.needle)) {
        if (!s.lifting) return fail(Fault::kOffDrive);
        r.tissue = scene->tissuePad()->needleHeight(s.needle);
        if (r.tissue < 0) return fail(Fault::kInTissue);
      }
    } else {
      r.tissue = scene->tissuePad()->needleHeight(s.needle);
      if (r.tissue < required) {
        r.required = required;
        return fail(Fault::kInTissue);
      }
    }
  }
  return r;
}

SampleCheck World::check(SceneQuery& query, const WorldSample& s, bool explain, double required,
                         bool distances, ImpliedNeedles* implied_needles) const {
  SampleCheck r = checkRules(s, required, implied_needles);
  r.required = required;
  // Out of view is cheaper to see than a collision; explaining, a collision is the more useful
  // of the two reasons, so it is looked for too.
  if (!r.ok() && (r.fault != Fault::kOutOfView || !explain)) return r;
  const Fault other = r.fault;
  const Proximity p = query.proximity(s, explain ? &r.contacts : nullptr, distances);
  r.clearance = p.nearest;
  r.bound = p.bound;
  // Explained, the pairs named are all those within the planning clearance (>= required).
  r.fault = r.clearance < required ? Fault::kCollision : other;
  return r;
}

WorldSample World::holding(const HeldBy& held, const Joints& q, const Pose& needle) const {
  WorldSample s;
  s.joints(held.arm) = q;
  s.graspOf(held.arm) = held.grasp;
  s.needle = needle;
  return s;
}

SampleCheck World::checkState(SceneQuery& query, const Pose& needle, const HeldBy& held,
                              bool explain, WorldSample* sample, double required) const {
  if ((held.arm != 1 && held.arm != 2) || !grasps.contains(held.grasp)) {
    SampleCheck r;
    r.fault = Fault::kBadHolder;
    return r;
  }
  const IkResult ik = holdingJoints(held.arm, needle, held.grasp);
  if (!ik.ok()) {
    SampleCheck r;
    r.fault = Fault::kUnreachable;
    r.arm = held.arm;
    r.ik = ik;
    return r;
  }
  const WorldSample s = holding(held, ik.q, needle);
  if (sample) *sample = s;
  return check(query, s, explain, required);
}

}  // namespace nr
