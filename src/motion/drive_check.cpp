#include "motion/drive_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "core/number_text.h"
#include "motion/motion_check.h"

namespace nr {

namespace {

constexpr double kOnSurface = 0.0001;                 // m off the pad's top plane, at most
constexpr double kMinBite = 0.006, kMaxBite = 0.020;  // m

std::string mm(double m) { return significant(m * 1000) + " mm"; }
std::string rad(double r) { return significant(r) + " rad"; }

}  // namespace

std::string stitchProblem(const World& world, const StitchSpec& s, std::string* field) {
  const std::optional<TissuePad>& pad = world.scene->tissuePad();
  *field = "";
  if (!pad) return "the scene has no tissue_pad to stitch (use scenes/suture_pad.xml)";
  for (const auto& [p, name] : {std::make_pair(s.entry, "entry"), std::make_pair(s.exit, "exit")}) {
    *field = name;
    const double off = pad->height(p);
    if (std::abs(off) > kOnSurface)
      return "is " + mm(std::abs(off)) + (off > 0 ? " above" : " below") +
             " the tissue pad's surface (it must be within 0.1 mm of it)";
    if (!pad->onTop(p)) return "lies outside the tissue pad's top face";
  }
  *field = "normal";
  if (!(s.normal.norm() > 1e-12)) return "has zero length";
  *field = "exit";
  const double bite = (s.exit - s.entry).norm();
  if (bite < 1e-9) return "is the same point as the entry";
  if (bite < kMinBite || bite > kMaxBite) {
    // Digits enough that a bite just outside does not read as the bound itself.
    std::string text = mm(bite);
    if (text == mm(kMinBite) || text == mm(kMaxBite)) {
      char exact[48];
      std::snprintf(exact, sizeof(exact), "%.12g mm", bite * 1000);
      text = exact;
    }
    return "the bite (entry to exit) is " + text + "; it must be in [6, 20] mm";
  }
  *field = "";
  try {
    NeedleDrive(s, kNeedleRadius);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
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

namespace {

// A holder's motion along the drive's circle, judged: made (`f`, failing at sample
// `failed_at`), then the world's one rule over its samples `s`, then its margins. `where(i)`
// names sample i in a failure.
DriveCandidate judgeHeld(const World& world, SceneQuery& query, DriveCandidate c, MotionFailure f,
                         size_t failed_at, std::vector<WorldSample>& s,
                         const std::function<std::string(size_t)>& where, double radius) {
  const std::string who = holderName(c.held);
  if (f != MotionFailure::kNone) {
    c.reached = failed_at;
    c.failure = who + " " + where(failed_at) + ": " +
                (f == MotionFailure::kJointJump ? "its joints jump (an IK branch change)"
                                                : "it cannot hold the needle there within its "
                                                  "joint limits");
    s.clear();
    return c;
  }
  const MotionCheck m = checkMotion(world, query, s, true);
  if (!m.ok) {
    c.reached = m.step;
    c.failure = who + " " + where(std::min(m.step, s.size() - 1)) + ": " + m.why.describe();
    s.clear();
    return c;
  }
  c.feasible = true;
  c.reached = s.size();
  c.margin = c.manipulability = std::numeric_limits<double>::infinity();
  for (const WorldSample& x : s) {
    c.margin = std::min(c.margin, jointLimitMargin(x.joints(c.held.arm)));
    c.manipulability = std::min(c.manipulability, manipulability(x.joints(c.held.arm), radius));
  }
  return c;
}

}  // namespace

DriveCandidate DriveChecker::check(const NeedleDrive& d, const HeldBy& held,
                                   std::vector<WorldSample>* samples) const {
  DriveCandidate c;
  c.held = held;
  const double arc = world_.grasps[held.grasp].params.arc;
  if (!d.usable(arc)) {
    c.failure = holderName(held) + ": its jaws would reach the tissue (grasp arc " + rad(arc) +
                " + drive " + rad(d.psiEnd()) + " is not below pi - 0.15)";
    return c;
  }
  const std::vector<double> psis = d.samplePsis();
  std::vector<WorldSample> local;
  std::vector<WorldSample>& s = samples ? *samples : local;
  s.clear();
  size_t failed_at = 0;
  const MotionFailure f = mp_.drive(d, held, &s, &failed_at);
  return judgeHeld(
      world_, *query_, c, f, failed_at, s,
      [&](size_t i) { return "at drive angle " + rad(psis[i]); }, d.radius());
}

DriveCandidate DriveChecker::checkPull(const NeedleDrive& d, const HeldBy& held,
                                       std::vector<WorldSample>* samples) const {
  DriveCandidate c;
  c.held = held;
  const double arc = world_.grasps[held.grasp].params.arc;
  if (!d.usableTip(arc)) {
    c.failure = holderName(held) +
                ": not a tip grasp, its jaws would reach the tissue (grasp arc " + rad(arc) +
                " is not above pi - psi_out + 0.15 = " +
                rad(NeedleDrive::kPi - d.psiOut() + NeedleDrive::kJawKeepOut) + ")";
    return c;
  }
  size_t turns = 0;
  const size_t n = d.pullPoses(&turns).size();
  std::vector<WorldSample> local;
  std::vector<WorldSample>& s = samples ? *samples : local;
  s.clear();
  size_t failed_at = 0;
  const MotionFailure f = mp_.pull(d, held, &s, &failed_at);
  auto where = [&](size_t i) {
    return (i < turns ? "turning the needle out, pull sample " : "lifting it, pull sample ") +
           std::to_string(i + 1) + " of " + std::to_string(n);
  };
  return judgeHeld(world_, *query_, c, f, failed_at, s, where, d.radius());
}

std::vector<DriveCandidate> DriveChecker::rank(const NeedleDrive& d, int arm, int grasp) const {
  std::vector<DriveCandidate> out;
  for (int a = 1; a <= 2; ++a) {
    if (arm != 0 && a != arm) continue;
    // Extra grasps only when asked for by index: a choice is among the grid's.
    const int n = grasp >= 0 ? world_.grasps.size() : world_.grasps.plannable();
    for (int g = 0; g < n; ++g) {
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
