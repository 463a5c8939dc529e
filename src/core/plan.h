// Owns the plan as plain data, as plan.json holds it: the hybrid waypoints (needle pose and
// holder) and the motions between them, each with a dense, time-stamped trajectory of both arms.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grasps/handoff_rules.h"
#include "kinematics/needle_drive.h"
#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

// Arms are named by their numbers wherever a value names one: 1 is PSM1, 2 is PSM2, as in the
// files, HeldBy and SceneModel::arm(). Per-arm arrays hold PSM1 first; code that names an arm
// reads them through accessors that take its number.
inline constexpr int kArmNumbers[2] = {1, 2};

// A value per arm, read by arm number.
template <typename T>
struct PerArm {
  T value[2] = {};  // PSM1's, PSM2's
  T& operator()(int arm) { return value[arm - 1]; }
  const T& operator()(int arm) const { return value[arm - 1]; }
};

// Both arms at one instant: joints, jaws, which grasp each holds (-1: none) and whether it is
// in its grasp zone (final approach, closing, opening, retreat), where its jaws may touch the
// needle without holding it. The world's samples and the plan's samples share it.
struct ArmsState {
  Joints q[2] = {PsmKinematics::home(), PsmKinematics::home()};  // PSM1, PSM2
  double jaw[2] = {0, 0};
  int grasp[2] = {-1, -1};
  bool at_needle[2] = {false, false};
  // By arm number.
  Joints& joints(int arm) { return q[arm - 1]; }
  const Joints& joints(int arm) const { return q[arm - 1]; }
  double& jawOf(int arm) { return jaw[arm - 1]; }
  double jawOf(int arm) const { return jaw[arm - 1]; }
  int& graspOf(int arm) { return grasp[arm - 1]; }
  int graspOf(int arm) const { return grasp[arm - 1]; }
  bool& atNeedle(int arm) { return at_needle[arm - 1]; }
  bool atNeedle(int arm) const { return at_needle[arm - 1]; }
  // The first holding arm (1 or 2), 0 when nobody holds.
  int holder() const { return grasp[0] >= 0 ? 1 : grasp[1] >= 0 ? 2 : 0; }
};

struct TrajectorySample : ArmsState {
  double t = 0;                   // seconds from the start of the plan
  bool needle_in_tissue = false;  // a drive sample with part of the needle below the surface
  // Where the needle is while no arm holds it: a re-grip's, the tissue holding it (holder 0).
  std::optional<Pose> needle;
};

// A hybrid state of the paper's state space: where the needle is and who holds it how.
struct HybridState {
  Pose needle = Pose::Identity();
  HeldBy held;
};

// Handoffs along a hybrid path: each change of holder is one.
inline int countHandoffs(const std::vector<HybridState>& path) {
  int n = 0;
  for (size_t i = 1; i < path.size(); ++i) n += !(path[i].held == path[i - 1].held);
  return n;
}

// A plan makes at most this many throws of a running suture (their numbers 1 .. kMaxThrows).
inline constexpr int kMaxThrows = 8;

struct Motion {
  // A running suture's throw adds a tip handoff (the other arm takes the tip that came out, the
  // needle still in the tissue) and a pull (it turns the needle on out of the tissue and lifts
  // it) after the drive. A throw's pull may come in parts with a re-grip between them: one arm
  // lets go of the needle, which the tissue holds, and takes it again at another grasp.
  enum class Type { kTransfer, kHandoff, kDrive, kTipHandoff, kPull, kRegrip, kTighten };
  Type type = Type::kTransfer;
  int from = 0, to = 1;  // waypoint indices
  HeldBy held;  // transfer, drive, pull, tighten: the holder; (tip) handoff, re-grip: the receiver
  HeldBy giver, receiver;  // handoff, tip handoff, re-grip (the same arm, two grasps)
  StitchSpec stitch;       // drive, tip handoff, pull: entry, exit, surface normal
  double psi_out = NeedleDrive::kExtraDrive;  // drive, tip handoff, pull: the tip's protrusion
  // Drive, tip handoff, pull: where the needle is held off the stitch's track (a closed loop's
  // rest from a belief a little off it; identity: on it).
  Pose track_offset = Pose::Identity();
  // A re-grip: who holds the needle while its arm lets go (0: the tissue; or the other arm).
  int holder_during = 0;
  // A pull's part of the needle's turn (rad, psi_end <= psi_from < psi_to <= psi_pull; the
  // part that ends at psi_pull lifts the needle out too). NaN: the whole pull.
  double psi_from = std::numeric_limits<double>::quiet_NaN();
  double psi_to = std::numeric_limits<double>::quiet_NaN();
  int throw_number = 0;  // a running suture's throw it belongs to, from 1; 0 for none
  std::vector<TrajectorySample> trajectory;
  // Instants inside the motion that deserve a key frame of their own (the tip at the exit),
  // with the event's name.
  std::vector<std::pair<double, std::string>> events;
  const char* typeName() const {
    switch (type) {
      case Type::kTransfer:
        return "transfer";
      case Type::kHandoff:
        return "handoff";
      case Type::kDrive:
        return "drive";
      case Type::kTipHandoff:
        return "tip_handoff";
      case Type::kPull:
        return "pull";
      case Type::kRegrip:
        return "regrip";
      case Type::kTighten:
        return "tighten";
    }
    return "";
  }
  // The needle may be in the tissue, on the motion's circle.
  bool inTissue() const {
    return type == Type::kDrive || type == Type::kTipHandoff || type == Type::kPull ||
           type == Type::kRegrip;
  }
  bool isHandoff() const { return type == Type::kHandoff || type == Type::kTipHandoff; }
  // Jaws close on the needle in it: a handoff's receiver, a re-grip's arm.
  bool closesJaws() const { return isHandoff() || type == Type::kRegrip; }
  // A pull's part: whether it is the whole pull, or starts at its start (psi_end).
  bool wholePull() const { return std::isnan(psi_from) && std::isnan(psi_to); }
};

// The middle of the stretch of a motion where both arms hold the needle: a handoff's key
// moment (its both-holding frame). None when they never both hold.
inline std::optional<double> bothHoldingMidpoint(const Motion& m) {
  double first = -1, last = -1;
  for (const TrajectorySample& s : m.trajectory)
    if (s.grasp[0] >= 0 && s.grasp[1] >= 0) {
      if (first < 0) first = s.t;
      last = s.t;
    }
  if (first < 0) return std::nullopt;
  return 0.5 * (first + last);
}

// The track a motion in the tissue follows (std::invalid_argument when its stitch is none the
// needle can make).
inline NeedleDrive trackOf(const Motion& m) {
  return NeedleDrive(m.stitch, kNeedleRadius, m.psi_out, m.track_offset);
}

struct Plan {
  std::string scene;
  bool solved = false;
  double planning_time_s = 0;
  int tree_nodes = 0;
  int handoffs = 0;
  int handoffs_needed = 0;  // Table I's count between the plan's first and last holder
  std::vector<HybridState> waypoints;
  std::vector<Motion> motions;
};

// Where the plan's needle enters and leaves the tissue: each drive's entry and exit, once, in
// the order the plan makes them (the key frames' and videos' marks on the pad).
inline std::vector<Eigen::Vector3d> tissueHoles(const Plan& plan) {
  std::vector<Eigen::Vector3d> holes;
  for (const Motion& m : plan.motions) {
    if (m.type != Motion::Type::kDrive) continue;
    for (const Eigen::Vector3d& p : {m.stitch.entry, m.stitch.exit})
      if (std::none_of(holes.begin(), holes.end(),
                       [&](const Eigen::Vector3d& q) { return (q - p).norm() < 1e-6; }))
        holes.push_back(p);
  }
  return holes;
}

}  // namespace nr
