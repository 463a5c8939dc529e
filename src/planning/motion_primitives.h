// Owns the two kinds of motion as dense sequences of whole-world configurations: a transfer
// (the holder carries the needle along a straight SE(3) path, the other arm at home) and a
// handoff (the receiver leaves home, approaches, closes; the giver opens, retreats, goes home).
// The motion validator checks exactly these samples and the plan builder times exactly these
// samples, so what is checked is what is executed.
#pragma once

#include <vector>

#include "planning/regrasp_context.h"

namespace nr {

// One instant: both arms' joints and jaws, which grasp each arm holds (-1 = none), the needle.
struct WorldSample {
  Joints q[2] = {PsmKinematics::home(), PsmKinematics::home()};
  double jaw[2] = {0, 0};
  int grasp[2] = {-1, -1};
  bool at_needle[2] = {false, false};  // in its grasp zone: jaws may touch the needle
  Pose needle = Pose::Identity();
  SceneConfig config() const {
    SceneConfig c;
    c.q[0] = q[0];
    c.q[1] = q[1];
    c.jaw[0] = jaw[0];
    c.jaw[1] = jaw[1];
    c.needle = needle;
    return c;
  }
  AllowedContacts allowed() const {
    AllowedContacts a;
    a.jaws_needle[0] = grasp[0] >= 0 || at_needle[0];
    a.jaws_needle[1] = grasp[1] >= 0 || at_needle[1];
    return a;
  }
};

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
  MotionPrimitives(const RegraspContext& ctx, MotionResolution res = {}) : ctx_(ctx), res_(res) {}

  // Joints for `arm` holding the needle at `needle` with `grasp`, or failure.
  IkResult holdingJoints(int arm, const Pose& needle, int grasp) const;

  // Samples from a to b inclusive of both ends.
  MotionFailure transfer(const Pose& a, const Pose& b, const HeldBy& held,
                         std::vector<WorldSample>* out) const;
  MotionFailure handoff(const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                        std::vector<WorldSample>* out) const;

  const MotionResolution& resolution() const { return res_; }
  const RegraspContext& context() const { return ctx_; }

 private:
  bool jointPath(const Joints& a, const Joints& b, std::vector<Joints>* out) const;
  bool cartesianPath(int arm, const Pose& a, const Pose& b, std::vector<Joints>* out) const;
  bool continuous(const Joints& a, const Joints& b) const;
  const RegraspContext& ctx_;
  MotionResolution res_;
};

}  // namespace nr
