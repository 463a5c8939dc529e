// Owns a running suture's goal as a problem gives it (docs/INTERFACES.md, "Running suture"): its
// throws in order, listed one by one or placed along a wound, each with the problem's limits on
// who drives and who pulls it; and how the problem file reads and writes it ("goal":
// {"suture": {...}}).
#pragma once

#include <optional>
#include <vector>

#include "core/plan.h"
#include "core/problem.h"
#include "io/goal_codec.h"
#include "kinematics/needle_drive.h"

namespace nr {

// One throw: its stitch, and the limits on who drives and who pulls it (0 / -1: any).
struct ThrowGoal {
  StitchSpec spec;
  int driver_arm = 0, driver_grasp = -1;
  int puller_arm = 0, puller_grasp = -1;
};

struct SutureGoal : TaskGoal {
  static constexpr const char* kTask = "suture";
  struct Wound {
    Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
    int throws = 1;
    double bite = 0.010;
  };
  std::vector<ThrowGoal> throws;
  std::optional<Wound> wound;  // when the throws were placed along one (kept to save it back)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  const char* task() const override { return kTask; }
  bool threadedByDefault() const override { return true; }
};
// Throws' centres are this far apart, from one to the next (m).
inline constexpr double kMinThrowSpacing = 0.003, kMaxThrowSpacing = 0.015;

// The throws a wound places: direction d = (to - from)/|to - from|, side s = n x d; throw i's
// centre m_i = from + i/(k - 1) (to - from) (from when k = 1), entry m_i + (b/2) s, exit
// m_i - (b/2) s, every entry on one side of the wound.
std::vector<ThrowGoal> throwsAlong(const SutureGoal::Wound& wound, const Eigen::Vector3d& normal);

GoalCodec sutureGoalCodec();

}  // namespace nr
