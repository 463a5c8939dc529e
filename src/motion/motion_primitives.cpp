#include "motion/motion_primitives.h"

#include <algorithm>
#include <cmath>

namespace nr {

bool MotionPrimitives::poseBefore(const Pose& a, const Pose& b) {
  const PoseData pa = toPoseData(a), pb = toPoseData(b);
  double x[7], y[7];
  for (int i = 0; i < 3; ++i) x[i] = pa.position[i], y[i] = pb.position[i];
  for (int i = 0; i < 4; ++i) x[3 + i] = pa.orientation_wxyz[i], y[3 + i] = pb.orientation_wxyz[i];
  return std::lexicographical_compare(x, x + 7, y, y + 7);
}

namespace {
// Appends samples made by `make` to `out`, reversed when `reverse`.
template <typename Make>
MotionFailure appendMaybeReversed(std::vector<WorldSample>* out, bool reverse, Make make) {
  const size_t first = out->size();
  const MotionFailure f = make();
  if (f == MotionFailure::kNone && reverse)
    std::reverse(out->begin() + static_cast<long>(first), out->end());
  return f;
}
}  // namespace

MotionFailure MotionPrimitives::transfer(const Pose& a, const Pose& b, const HeldBy& held,
                                         std::vector<WorldSample>* out) const {
  const bool reverse = poseBefore(b, a);
  return appendMaybeReversed(out, reverse, [&] {
    return reverse ? transferFrom(b, a, held, out) : transferFrom(a, b, held, out);
  });
}

MotionFailure MotionPrimitives::handoff(const Pose& needle, const HeldBy& giver,
                                        const HeldBy& receiver, std::vector<WorldSample>* out,
                                        const HandoffRoute& route, HandoffLayout* layout,
                                        const NeedleDrive* in_tissue) const {
  const bool reverse = receiver.arm < giver.arm;
  const size_t first = out->size();
  const MotionFailure f = appendMaybeReversed(out, reverse, [&] {
    return reverse ? handoffFrom(needle, receiver, giver, out, route, layout, in_tissue)
                   : handoffFrom(needle, giver, receiver, out, route, layout, in_tissue);
  });
  if (layout && reverse && f == MotionFailure::kNone) {
    // Ranges counted from the first sample, then mirrored with the samples.
    const size_t n = out->size() - first;
    for (int k = 0; k < 2; ++k) {
      const size_t b = layout->begin[k], e = layout->end[k];
      layout->begin[k] = n - e;
      layout->end[k] = n - b;
    }
  }
  return f;
}

MotionFailure MotionPrimitives::holdAlong(const std::vector<Pose>& poses, const HeldBy& holder,
                                          const NeedleDrive* drive, bool lifting,
                                          std::vector<WorldSample>* out, size_t* failed_at) const {
  const int h = holder.arm;
  const size_t first = out->size();
  for (size_t i = 0; i < poses.size(); ++i) {
    WorldSample s;
    s.needle = poses[i];
    s.drive = drive;
    s.lifting = lifting;
    const IkResult ik = ctx_.holdingJoints(holder.arm, s.needle, holder.grasp);
    MotionFailure f = MotionFailure::kNone;
    if (!ik.ok())
      f = MotionFailure::kUnreachable;
    else if (out->size() > first && !continuous(out->back().joints(h), ik.q))
      f = MotionFailure::kJointJump;
    if (f != MotionFailure::kNone) {
      if (failed_at) *failed_at = i;
      return f;
    }
    s.joints(h) = ik.q;
    s.graspOf(h) = holder.grasp;
    out->push_back(s);
  }
  return MotionFailure::kNone;
}

std::vector<Pose> MotionPrimitives::drivePoses(const NeedleDrive& d) {
  std::vector<Pose> poses;
  for (double psi : d.samplePsis()) poses.push_back(d.needleAt(psi));
  return poses;
}

MotionFailure MotionPrimitives::drive(const NeedleDrive& d, const HeldBy& holder,
                                      std::vector<WorldSample>* out, size_t* failed_at) const {
  return holdAlong(drivePoses(d), holder, &d, false, out, failed_at);
}

MotionFailure MotionPrimitives::pull(const NeedleDrive& d, const HeldBy& holder,
                                     std::vector<WorldSample>* out, size_t* failed_at) const {
  return holdAlong(d.pullPoses(), holder, &d, true, out, failed_at);
}

MotionFailure MotionPrimitives::pullPart(const NeedleDrive& d, const HeldBy& holder,
                                         double psi_from, double psi_to,
                                         std::vector<WorldSample>* out, size_t* failed_at) const {
  return holdAlong(d.pullPoses(psi_from, psi_to), holder, &d, true, out, failed_at);
}

IkResult MotionPrimitives::preGrasp(const HeldBy& who, const Pose& needle) const {
  const IkResult at = ctx_.holdingJoints(who.arm, needle, who.grasp);
  if (!at.ok()) return at;
  const Pose pre = ctx_.base(who.arm) * PsmKinematics::forward(at.q) *
                   Eigen::Translation3d(0, 0, -res_.pregrasp_back_m);
  return PsmKinematics::inverse(ctx_.base(who.arm).inverse() * pre);
}

bool MotionPrimitives::continuous(const Joints& a, const Joints& b) const {
  for (int j = 0; j < 6; ++j) {
    const double limit = j == 2 ? res_.max_insertion_jump_m : res_.max_joint_jump_rad;
    if (std::abs(a[j] - b[j]) > limit) return false;
  }
  return true;
}

void MotionPrimitives::jointPath(const Joints& a, const Joints& b, std::vector<Joints>* out) const {
  int n = 1;
  for (int j = 0; j < 6; ++j) {
    const double step = j == 2 ? res_.max_step_m : res_.max_step_rad;
    n = std::max(n, static_cast<int>(std::ceil(std::abs(b[j] - a[j]) / step)));
  }
  for (int i = 0; i <= n; ++i) out->push_back(a + (b - a) * (double(i) / n));
}

bool MotionPrimitives::cartesianPath(int arm, const Pose& a, const Pose& b,
                                     std::vector<Joints>* out) const {
  const int n = std::max(
      1, static_cast<int>(std::ceil(std::max(translationDistance(a, b) / res_.max_step_m,
                                             rotationDistance(a, b) / res_.max_step_rad))));
  const Pose base_inv = ctx_.base(arm).inverse();
  for (int i = 0; i <= n; ++i) {
    const IkResult ik = PsmKinematics::inverse(base_inv * interpolate(a, b, double(i) / n));
    if (!ik.ok()) return false;
    if (!out->empty() && i > 0 && !continuous(out->back(), ik.q)) return false;
    out->push_back(ik.q);
  }
  return true;
}

int MotionPrimitives::transferSteps(const Pose& a, const Pose& b) const {
  return std::max(
      1, static_cast<int>(std::ceil(std::max(translationDistance(a, b) / res_.max_step_m,
                                             rotationDistance(a, b) / res_.max_step_rad))));
}

MotionFailure MotionPrimitives::transferFrom(const Pose& a, const Pose& b, const HeldBy& held,
                                             std::vector<WorldSample>* out) const {
  return transferPart(a, b, held, 0, transferSteps(a, b), out);
}

MotionFailure MotionPrimitives::transferPart(const Pose& a, const Pose& b, const HeldBy& held,
                                             int from, int to, std::vector<WorldSample>* out,
                                             const CancelToken* stop) const {
  const int n = transferSteps(a, b);
  const int h = held.arm;
  const size_t first = out->size();
  for (int i = from; i <= to; ++i) {
    if (stop && stop->cancelled()) return MotionFailure::kUnreachable;
    WorldSample s;
    s.needle = interpolate(a, b, double(i) / n);
    const IkResult ik = ctx_.holdingJoints(held.arm, s.needle, held.grasp);
    if (!ik.ok()) return MotionFailure::kUnreachable;
    if (out->size() > first && !continuous(out->back().joints(h), ik.q))
      return MotionFailure::kJointJump;
    s.joints(h) = ik.q;
    s.graspOf(h) = held.grasp;
    out->push_back(s);
  }
  return MotionFailure::kNone;
}

bool MotionPrimitives::approachPath(const HeldBy& who, const Joints& at_grasp,
                                    const HandoffRoute& route, std::vector<Joints>* path,
                                    size_t* zone) const {
  const Pose tip_world = ctx_.base(who.arm) * PsmKinematics::forward(at_grasp);
  const Pose pre_world = tip_world * Eigen::Translation3d(0, 0, -res_.pregrasp_back_m);
  const IkResult pre = PsmKinematics::inverse(ctx_.base(who.arm).inverse() * pre_world);
  if (!pre.ok()) return false;
  // Home to the pre-grasp in joint space, through the route's waypoints if it has any.
  Joints from = PsmKinematics::home();
  for (const Joints& via : route.of(who.arm)) {
    if (!PsmKinematics::withinLimits(via)) return false;
    jointPath(from, via, path);
    path->pop_back();
    from = via;
  }
  jointPath(from, pre.q, path);
  path->pop_back();
  *zone = path->size();
  return cartesianPath(who.arm, pre_world, tip_world, path) && continuous(path->back(), at_grasp);
}

MotionFailure MotionPrimitives::handoffFrom(const Pose& needle, const HeldBy& giver,
                                            const HeldBy& receiver, std::vector<WorldSample>* out,
                                            const HandoffRoute& route, HandoffLayout* layout,
                                            const NeedleDrive* in_tissue) const {
  if (!isLegalHandoff(ctx_.grasps, giver, receiver)) return MotionFailure::kIllegalHandoff;
  const IkResult gq = ctx_.holdingJoints(giver.arm, needle, giver.grasp);
  const IkResult rq = ctx_.holdingJoints(receiver.arm, needle, receiver.grasp);
  if (!gq.ok() || !rq.ok()) return MotionFailure::kUnreachable;
  // The receiver's way in, and the giver's way out: its way in, backwards (the zone is then
  // the first part).
  std::vector<Joints> in, away;
  size_t in_zone = 0, away_zone = 0;
  if (!approachPath(receiver, rq.q, route, &in, &in_zone) ||
      !approachPath(giver, gq.q, route, &away, &away_zone))
    return MotionFailure::kUnreachable;
  std::reverse(away.begin(), away.end());
  away_zone = away.size() - away_zone;
  WorldSample first;
  first.needle = needle;
  first.drive = in_tissue;
  first.joints(giver.arm) = gq.q;
  first.graspOf(giver.arm) = giver.grasp;
  handoffSamples(first, giver, receiver, in, in_zone, away, away_zone, out, layout);
  return MotionFailure::kNone;
}

void MotionPrimitives::handoffSamples(const WorldSample& start, const HeldBy& giver,
                                      const HeldBy& receiver, const std::vector<Joints>& in,
                                      size_t in_zone, const std::vector<Joints>& away,
                                      size_t away_zone, std::vector<WorldSample>* out,
                                      HandoffLayout* layout) const {
  const int g = giver.arm, r = receiver.arm;
  // Jaws open only at the pre-grasp and close again there on the way out: open jaws are wider
  // than the wrist, and moving them through the workspace only risks the other instrument.
  const double open = PsmKinematics::kJawApproach;
  const int jaw_steps = std::max(1, static_cast<int>(std::ceil(open / res_.max_jaw_step)));
  WorldSample s = start;  // the giver holding, the receiver at home
  s.joints(r) = PsmKinematics::home();
  const size_t first = out->size();
  out->push_back(s);
  // Receiver comes in closed, opens at the pre-grasp, approaches open, closes on the wire.
  for (size_t i = 0; i < in.size(); ++i) {
    if (i == in_zone && layout) layout->endOf(r) = out->size() - first;
    s.joints(r) = in[i];
    s.atNeedle(r) = i >= in_zone;
    out->push_back(s);
    if (i == in_zone)
      for (int k = 1; k <= jaw_steps; ++k) {
        s.jawOf(r) = open * k / jaw_steps;
        out->push_back(s);
      }
  }
  for (int i = 1; i <= jaw_steps; ++i) {
    s.jawOf(r) = open * (jaw_steps - i) / jaw_steps;
    if (i == jaw_steps) {
      s.graspOf(r) = receiver.grasp;  // both hold from here
      s.atNeedle(r) = false;
    }
    out->push_back(s);
  }
  // Giver lets go, backs out open to its pre-grasp, closes there and goes home.
  s.graspOf(g) = -1;
  s.atNeedle(g) = true;
  for (int i = 1; i <= jaw_steps; ++i) {
    s.jawOf(g) = open * i / jaw_steps;
    out->push_back(s);
  }
  for (size_t i = 0; i < away.size(); ++i) {
    if (i == away_zone && layout) layout->beginOf(g) = out->size() - first;
    s.joints(g) = away[i];
    s.atNeedle(g) = i < away_zone;
    if (i + 1 == away_zone)
      for (int k = 1; k <= jaw_steps; ++k) {
        out->push_back(s);
        s.jawOf(g) = open * (jaw_steps - k) / jaw_steps;
      }
    out->push_back(s);
  }
  if (layout) {
    layout->beginOf(r) = 0;
    layout->endOf(g) = out->size() - first;
  }
}

bool MotionPrimitives::retreatPath(int arm, const Joints& at_grasp, std::vector<Joints>* path,
                                   double fraction) const {
  const Pose tip = ctx_.base(arm) * PsmKinematics::forward(at_grasp);
  const Pose pre = tip * Eigen::Translation3d(0, 0, -fraction * res_.pregrasp_back_m);
  return cartesianPath(arm, tip, pre, path) && continuous(at_grasp, path->front());
}

MotionFailure MotionPrimitives::regrip(const NeedleDrive& d, const Pose& needle, int arm, int from,
                                       int to, std::vector<WorldSample>* out,
                                       const std::vector<Joints>& route,
                                       RegripLayout* layout) const {
  const IkResult gq = ctx_.holdingJoints(arm, needle, from);
  const IkResult rq = ctx_.holdingJoints(arm, needle, to);
  if (!gq.ok() || !rq.ok()) return MotionFailure::kUnreachable;
  // Each end's straight line along the tool axis: the full pre-grasp distance, else half of it
  // (where backing out the whole way takes the wrist past its joint limits).
  std::vector<Joints> back, in;
  auto line = [&](const Joints& q, std::vector<Joints>* path) {
    for (double fraction : {1.0, 0.5}) {
      path->clear();
      if (retreatPath(arm, q, path, fraction)) return true;
    }
    return false;
  };
  if (!line(gq.q, &back) || !line(rq.q, &in)) return MotionFailure::kUnreachable;
  std::reverse(in.begin(), in.end());
  // Pre-grasp to pre-grasp, closed, through the route's waypoints.
  std::vector<Joints> across;
  Joints at = back.back();
  for (const Joints& via : route) {
    if (!PsmKinematics::withinLimits(via)) return MotionFailure::kUnreachable;
    jointPath(at, via, &across);
    across.pop_back();
    at = via;
  }
  jointPath(at, in.front(), &across);
  const double open = PsmKinematics::kJawApproach;
  const int jaw_steps = std::max(1, static_cast<int>(std::ceil(open / res_.max_jaw_step)));
  WorldSample s;
  s.needle = needle;
  s.drive = &d;
  s.joints(arm) = gq.q;
  s.graspOf(arm) = from;
  const size_t first = out->size();
  out->push_back(s);
  auto jaws = [&](double from_jaw, double to_jaw) {
    for (int k = 1; k <= jaw_steps; ++k) {
      s.jawOf(arm) = from_jaw + (to_jaw - from_jaw) * k / jaw_steps;
      out->push_back(s);
    }
  };
  auto along = [&](const std::vector<Joints>& path, bool at_needle) {
    for (size_t i = 1; i < path.size(); ++i) {
      s.joints(arm) = path[i];
      s.atNeedle(arm) = at_needle;
      out->push_back(s);
    }
  };
  s.graspOf(arm) = -1;  // the tissue holds from here
  s.atNeedle(arm) = true;
  jaws(0, open);
  along(back, true);
  jaws(open, 0);
  if (layout) layout->across_begin = out->size() - first;
  along(across, false);
  if (layout) layout->across_end = out->size() - first;
  s.atNeedle(arm) = true;
  jaws(0, open);
  along(in, true);
  jaws(open, 0);
  out->back().graspOf(arm) = to;
  out->back().atNeedle(arm) = false;
  return MotionFailure::kNone;
}

}  // namespace nr
