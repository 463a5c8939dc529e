// Owns the two kinds of motion as dense sequences of whole-world samples: a transfer (the
// holder carries the needle along a straight SE(3) path, the other arm at home) and a handoff
// (the receiver leaves home, approaches, closes; the giver opens, retreats, goes home). The
// motion validator checks exactly these samples and the plan builder times exactly these
// samples, so what is checked is what is executed. Whether they are valid is not decided here
// (world/motion_check.h); only whether they exist (IK within limits, no branch jump).
#pragma once

#include <vector>

#include "world/world.h"

namespace nr {

struct MotionResolution {
  double max_step_m = 0.001;                    // translation per sample, transfer and approach
  double max_step_rad = 0.0174532925199432958;  // rotation / revolute joint per sample (1 deg)
  double max_jaw_step = 0.1;                    // jaw per sample (rad)
  double pregrasp_back_m = 0.012;               // pre-grasp distance back along tip -z
  // An IK branch change shows as a joint jump; more than this between adjacent samples is not
  // a motion the arm can make.
  double max_joint_jump_rad = 0.1, max_insertion_jump_m = 0.0025;
};

enum class MotionFailure { kNone, kUnreachable, kJointJump, kIllegalHandoff, kPoseMismatch };

class MotionPrimitives {
 public:
  MotionPrimitives(const World& world, MotionResolution res = {}) : ctx_(world), res_(res) {}

  // Samples from a to b inclusive of both ends, appended to `out`. Both are made from one
  // canonical direction (a transfer from the lexicographically smaller pose, a handoff with
  // the lower-numbered arm giving) and reversed when asked the other way, so that A -> B and
  // B -> A are the same samples in opposite order, bit for bit.
  MotionFailure transfer(const Pose& a, const Pose& b, const HeldBy& held,
                         std::vector<WorldSample>* out) const;
  MotionFailure handoff(const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                        std::vector<WorldSample>* out) const;

  const MotionResolution& resolution() const { return res_; }
  const World& world() const { return ctx_; }

  // The canonical order of two poses: position, then orientation (unit quaternion, w >= 0).
  static bool poseBefore(const Pose& a, const Pose& b);

 private:
  MotionFailure transferFrom(const Pose& a, const Pose& b, const HeldBy& held,
                             std::vector<WorldSample>* out) const;
  MotionFailure handoffFrom(const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                            std::vector<WorldSample>* out) const;
  bool jointPath(const Joints& a, const Joints& b, std::vector<Joints>* out) const;
  bool cartesianPath(int arm, const Pose& a, const Pose& b, std::vector<Joints>* out) const;
  bool continuous(const Joints& a, const Joints& b) const;
  const World& ctx_;
  MotionResolution res_;
};

}  // namespace nr
