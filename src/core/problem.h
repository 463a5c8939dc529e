// Owns a problem as plain data: the start and the goal as a problem file gives them (a state:
// a needle pose or the holder's joints; a stitch; or a running suture's throws, and where a
// wound places them), the scene, the time limit and the seed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinematics/needle_drive.h"
#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

// A planning time limit is a number of seconds in (0, kMaxTimeLimitS]: a day, far past any solve,
// and small enough that no deadline computed from it overflows. NaN and infinities are not.
inline constexpr double kMaxTimeLimitS = 86400;
inline bool validTimeLimit(double seconds) { return seconds > 0 && seconds <= kMaxTimeLimitS; }
inline constexpr const char* kTimeLimitRule = "must be a number of seconds in (0, 86400]";

struct StateSpec {
  int arm = 1;
  int grasp = 0;
  std::optional<PoseData> needle;  // exactly one of needle / joints
  std::optional<Joints> joints;
};

// A goal given as a stitch: where the needle must enter and leave the tissue; the arm and grasp
// are chosen (docs/INTERFACES.md, "Stitches") unless the problem fixes them.
struct StitchGoal {
  StitchSpec spec;
  int arm = 0;     // 0: either
  int grasp = -1;  // -1: any
};

// One throw of a running suture: its stitch, and the problem's limits on who drives and who
// pulls it (0 / -1: any).
struct ThrowGoal {
  StitchSpec spec;
  int driver_arm = 0, driver_grasp = -1;
  int puller_arm = 0, puller_grasp = -1;
};

// A goal given as a running suture (docs/INTERFACES.md, "Running suture"): its throws in order,
// listed one by one or placed along a wound.
struct SutureGoal {
  struct Wound {
    Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
    int throws = 1;
    double bite = 0.010;
  };
  std::vector<ThrowGoal> throws;
  std::optional<Wound> wound;  // when the throws were placed along one (kept to save it back)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};
inline constexpr int kMaxThrows = 8;
// Throws' centres are this far apart, from one to the next (m).
inline constexpr double kMinThrowSpacing = 0.003, kMaxThrowSpacing = 0.015;

// The throws a wound places: direction d = (to - from)/|to - from|, side s = n x d; throw i's
// centre m_i = from + i/(k - 1) (to - from) (from when k = 1), entry m_i + (b/2) s, exit
// m_i - (b/2) s, every entry on one side of the wound.
std::vector<ThrowGoal> throwsAlong(const SutureGoal::Wound& wound, const Eigen::Vector3d& normal);

struct Problem {
  std::string file;       // where it was read from ("" when made in memory)
  std::string scene;      // resolved path
  StateSpec start, goal;  // goal: unused when `stitch` or `suture` is given
  std::optional<StitchGoal> stitch;
  std::optional<SutureGoal> suture;
  double time_limit_s = 60;
  unsigned seed = 1;
};

}  // namespace nr
