#include "uncertainty/belief.h"

#include <cmath>
#include <limits>

#include "grasps/grasp_capture.h"
#include "simulation/grasp_noise.h"

namespace nr {

namespace {

bool within(const GraspDifference& d, double mm, double deg) {
  return d.slide_m * 1000 <= mm && d.roll_rad * kRadToDeg <= deg;
}

// A look's worst point error at one standard deviation: the slide moves every point along the
// wire, the roll moves a point by its distance from the wire's tangent, at most the diameter.
double pointSigmaOf(const Observation& o) {
  return std::hypot(o.slide_sigma_m, 2 * kNeedleRadius * o.roll_sigma_rad);
}

}  // namespace

FusedGrasp fuseLooks(const std::vector<Observation>& looks) {
  if (looks.empty()) return {};
  if (looks.size() == 1) return {looks.front().grasp, pointSigmaOf(looks.front())};
  for (auto o = looks.rbegin(); o != looks.rend(); ++o)
    if (pointSigmaOf(*o) == 0) return {o->grasp, 0.0};
  // The looks lie within degrees and millimetres of one another: their mean about the first,
  // in its tangent space, is the mean to far below their error.
  const Pose& ref = looks.front().grasp;
  Eigen::Vector3d t = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
  double weights = 0;
  for (const Observation& o : looks) {
    const double w = 1 / std::pow(pointSigmaOf(o), 2);
    const Pose d = ref.inverse() * o.grasp;
    const Eigen::AngleAxisd turn(d.linear());
    t += w * d.translation();
    r += w * turn.angle() * turn.axis();
    weights += w;
  }
  t /= weights;
  r /= weights;
  Pose mean = Pose::Identity();
  if (r.norm() > 0) mean.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  mean.translation() = t;
  return {ref * mean, 1 / std::sqrt(weights)};
}

void Belief::observed(const Observation& o) {
  looks_(o.arm) = {o};
  fuse(o.arm);
}

void Belief::lookedAgain(const Observation& o) {
  // A look that saw nothing adds nothing to the looks before it; the first that sees replaces
  // the grasp meant.
  if (!o.seen) return;
  if (!seen(o.arm)) looks_(o.arm).clear();
  looks_(o.arm).push_back(o);
  fuse(o.arm);
}

void Belief::missed(int arm) {
  looks_(arm).clear();
  grasp_(arm).reset();
  sigma_(arm) = std::numeric_limits<double>::infinity();
}

void Belief::fuse(int arm) {
  const FusedGrasp f = fuseLooks(looks_(arm));
  grasp_(arm) = f.grasp;
  sigma_(arm) = f.point_sigma_m;
}

bool Belief::movedFrom(int arm, int assumed) const {
  const GraspDifference e = graspDifference(grasps_[assumed].needle_in_tip, *grasp_(arm));
  return !within(e, NoiseSettings::kReplanMm, NoiseSettings::kReplanDeg);
}

bool Belief::near(int arm, int want, double slide_mm, double roll_deg) const {
  const GraspDifference e = graspDifference(grasps_[want].needle_in_tip, *grasp_(arm));
  return e.sector == grasps_.sector(want) && within(e, slide_mm, roll_deg);
}

Belief::Believed Belief::believed(int arm, const Joints& q, const Pose& base) const {
  Believed b{grasps_, {}};
  const int extra = b.grasps.addExtra(*grasp_(arm));
  b.state = HybridState{heldNeedle(base, q, b.grasps[extra]), HeldBy{arm, extra}};
  return b;
}

}  // namespace nr
