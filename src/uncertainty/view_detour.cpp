#include "uncertainty/view_detour.h"

#include <algorithm>
#include <stdexcept>

#include "plan_check/plan_checker.h"
#include "planning/plan_builder.h"

namespace nr {

namespace {

constexpr double kNearShiftM = 0.008, kFarShiftM = 0.015;
constexpr double kTurnRad = 25 * kDegToRad;

// The needle moved and turned about its middle, in the world's axes; with `far_only`, moved its
// farthest, turned or not.
std::vector<Pose> candidatePoses(const Pose& needle, bool far_only) {
  const Eigen::Vector3d middle = needle * Eigen::Vector3d(0, kNeedleRadius, 0);
  std::vector<Eigen::Vector3d> dirs;
  std::vector<Pose> turns = {Pose::Identity()};
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      dirs.push_back(sign * Eigen::Vector3d::Unit(axis));
      Pose turned = Pose::Identity();
      turned.translate(middle).rotate(Eigen::AngleAxisd(kTurnRad, dirs.back())).translate(-middle);
      turns.push_back(turned);
    }
  }
  std::vector<Pose> out;
  for (const Eigen::Vector3d& dir : dirs) {
    const Eigen::Translation3d far(kFarShiftM * dir);
    if (far_only) {
      for (const Pose& turn : turns) out.push_back(far * turn * needle);
      continue;
    }
    out.push_back(far * needle);
    out.push_back(Eigen::Translation3d(kNearShiftM * dir) * needle);
  }
  if (!far_only)
    for (size_t k = 1; k < turns.size(); ++k) out.push_back(turns[k] * needle);
  return out;
}

struct Candidate {
  Pose needle;
  double visible;
};

// The candidates the holder reaches by a transfer, with what the observer expects to see there,
// best first.
std::vector<Candidate> rankedCandidates(const MotionPrimitives& mp, const HybridState& from,
                                        ViewPredictor& views, bool hidden_before) {
  const World& world = mp.world();
  const Pose& grasp = world.grasps[from.held.grasp].needle_in_tip;
  const IkResult here = world.holdingJoints(from.held.arm, from.needle, from.held.grasp);
  if (!here.ok()) return {};
  // Expected in view where it is, yet not seen: what hides it is not known (smoke, blood, tissue),
  // and only moving the needle away from it helps; a turn in place would not.
  const bool hidden_unknown =
      hidden_before || views.visibleFraction(world.holding(from.held, here.q, from.needle),
                                             from.held.arm, grasp) >= ViewDetour::kMinVisible;
  std::vector<WorldSample> samples;
  std::vector<Candidate> ranked;
  for (const Pose& p : candidatePoses(from.needle, hidden_unknown)) {
    samples.clear();
    if (mp.transfer(from.needle, p, from.held, &samples) != MotionFailure::kNone) continue;
    const double v = views.visibleFraction(samples.back(), from.held.arm, grasp);
    if (v >= ViewDetour::kMinVisible) ranked.push_back({p, v});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Candidate& a, const Candidate& b) { return a.visible > b.visible; });
  return ranked;
}

}  // namespace

std::optional<ViewDetour> viewDetour(const MotionPrimitives& mp, const HybridState& from,
                                     ViewPredictor& views, const std::string& scene,
                                     bool hidden_before) {
  SceneQuery query(mp.world().scene);
  for (const Candidate& c : rankedCandidates(mp, from, views, hidden_before)) {
    PlanningResult out_and_back;
    out_and_back.solved = true;
    out_and_back.path = {from, HybridState{c.needle, from.held}, from};
    ViewDetour d;
    d.plan.scene = scene;
    d.plan.solved = true;
    d.visible = c.visible;
    try {
      appendRegrasp(d.plan, mp, out_and_back);
    } catch (const std::runtime_error&) {
      continue;  // a transfer made one way only
    }
    if (checkPlan(mp.world(), query, d.plan).ok) return d;
  }
  return std::nullopt;
}

}  // namespace nr
