#include "world/stitch.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/input_error.h"
#include "world/motion_check.h"

namespace nr {

namespace {

constexpr double kOnSurface = 0.0001;                 // m off the pad's top plane, at most
constexpr double kMinBite = 0.006, kMaxBite = 0.020;  // m

std::string mm(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 1000 << " mm";
  return s.str();
}

std::string rad(double r) {
  std::ostringstream s;
  s.precision(3);
  s << r << " rad";
  return s.str();
}

}  // namespace

NeedleDrive stitchDrive(const World& world, const StitchGoal& goal, const std::string& file) {
  const std::optional<TissuePad>& pad = world.scene->tissuePad();
  if (!pad)
    throw InputError(file, "goal.stitch",
                     "the scene has no tissue_pad to stitch (use scenes/suture_pad.xml)");
  const StitchSpec& s = goal.spec;
  for (const auto& [p, field] :
       {std::make_pair(s.entry, "goal.stitch.entry"), std::make_pair(s.exit, "goal.stitch.exit")}) {
    const double off = pad->height(p);
    if (std::abs(off) > kOnSurface)
      throw InputError(file, field,
                       "is " + mm(std::abs(off)) + (off > 0 ? " above" : " below") +
                           " the tissue pad's surface (it must be within 0.1 mm of it)");
    if (!pad->onTop(p)) throw InputError(file, field, "lies outside the tissue pad's top face");
  }
  if (!(s.normal.norm() > 1e-12)) throw InputError(file, "goal.stitch.normal", "has zero length");
  const double bite = (s.exit - s.entry).norm();
  if (bite < 1e-9) throw InputError(file, "goal.stitch.exit", "is the same point as the entry");
  if (bite < kMinBite || bite > kMaxBite)
    throw InputError(file, "goal.stitch.exit",
                     "the bite (entry to exit) is " + mm(bite) + "; it must be in [6, 20] mm");
  try {
    return NeedleDrive(s, kNeedleRadius);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "goal.stitch", e.what());
  }
}

double jointLimitMargin(const Joints& q) {
  const Joints& lo = PsmKinematics::lowerLimits();
  const Joints& hi = PsmKinematics::upperLimits();
  double m = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 6; ++j)
    m = std::min(m, std::min(q[j] - lo[j], hi[j] - q[j]) / (hi[j] - lo[j]));
  return m;
}

double manipulability(const Joints& q, double length_unit) {
  Jacobian jac = PsmKinematics::jacobian(q);
  jac.topRows<3>() /= length_unit;
  return std::sqrt(std::max(0.0, (jac * jac.transpose()).determinant()));
}

DriveCandidate DriveChecker::check(const NeedleDrive& d, const HeldBy& held,
                                   std::vector<WorldSample>* samples) const {
  DriveCandidate c;
  c.held = held;
  const std::string who = "PSM" + std::to_string(held.arm) + " grasp " + std::to_string(held.grasp);
  const double arc = world_.grasps[held.grasp].params.arc;
  if (!d.usable(arc)) {
    c.failure = who + ": its jaws would reach the tissue (grasp arc " + rad(arc) + " + drive " +
                rad(d.psiEnd()) + " is not below pi - 0.15)";
    return c;
  }
  const std::vector<double> psis = d.samplePsis();
  std::vector<WorldSample> local;
  std::vector<WorldSample>& s = samples ? *samples : local;
  s.clear();
  size_t failed_at = 0;
  const MotionFailure f = mp_.drive(d, held, &s, &failed_at);
  if (f != MotionFailure::kNone) {
    c.reached = failed_at;
    c.failure = who + " at drive angle " + rad(psis[failed_at]) + ": " +
                (f == MotionFailure::kJointJump ? "its joints jump (an IK branch change)"
                                                : "it cannot hold the needle there within its "
                                                  "joint limits");
    return c;
  }
  const MotionCheck m = checkMotion(world_, s, true);
  if (!m.ok) {
    c.reached = m.step;
    c.failure = who + " at drive angle " + rad(psis[std::min(m.step, psis.size() - 1)]) + ": " +
                m.why.describe();
    s.clear();
    return c;
  }
  c.feasible = true;
  c.reached = s.size();
  c.margin = c.manipulability = std::numeric_limits<double>::infinity();
  for (const WorldSample& x : s) {
    c.margin = std::min(c.margin, jointLimitMargin(x.joints(held.arm)));
    c.manipulability = std::min(c.manipulability, manipulability(x.joints(held.arm), d.radius()));
  }
  return c;
}

std::vector<DriveCandidate> DriveChecker::rank(const NeedleDrive& d, int arm, int grasp) const {
  std::vector<DriveCandidate> out;
  for (int a = 1; a <= 2; ++a) {
    if (arm != 0 && a != arm) continue;
    for (int g = 0; g < world_.grasps.size(); ++g) {
      if (grasp >= 0 && g != grasp) continue;
      out.push_back(check(d, HeldBy{a, g}));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const DriveCandidate& x, const DriveCandidate& y) {
    if (x.feasible != y.feasible) return x.feasible;
    if (x.feasible) {
      if (x.margin != y.margin) return x.margin > y.margin;
      return x.manipulability > y.manipulability;
    }
    return x.reached > y.reached;
  });
  return out;
}

}  // namespace nr
