// Owns a stitch against the world: whether it is a stitch the pad can take (points on the
// pad's top face, bite, normal), and how well each holder can drive it: the usable-grasp rule,
// the drive's samples (IK at every angle, no branch jump), the one rule over the whole motion
// (instruments clear of the pad, each other and the endoscope; the needle in the pad only on
// its circle; in view), and the drive margin and manipulability that rank the feasible ones
// (docs/INTERFACES.md, "Stitches").
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "motion/motion_primitives.h"

namespace nr {

// Why a stitch is not one the pad can take ("" when it is): no tissue pad in the scene, a point
// off the pad's top face (more than 0.1 mm off its plane, or past its edges), a bite outside
// [6, 20] mm, entry equal to exit, a normal of zero length; with the field at fault in `*field`
// ("entry", "exit", "normal", or "" for the stitch as a whole).
std::string stitchProblem(const World& world, const StitchSpec& spec, std::string* field);

// A holder of a drive (or of a throw's pull), judged.
struct DriveCandidate {
  HeldBy held;
  bool feasible = false;
  // Over the drive (the pull): the least normalised joint-limit margin, min_j min(q_j - lo_j, hi_j
  // - q_j) / (hi_j - lo_j); and the least manipulability sqrt(det(J J^T)) of the tool-tip Jacobian
  // with positions in needle radii.
  double margin = -std::numeric_limits<double>::infinity(), manipulability = 0;
  size_t reached = 0;   // drive samples made before the first failure (how far it got)
  std::string failure;  // the first failure, in words; "" when feasible
};

// The ranking of feasible holders: the larger margin first, ties by the larger manipulability.
inline bool ranksAbove(const DriveCandidate& x, const DriveCandidate& y) {
  if (x.margin != y.margin) return x.margin > y.margin;
  return x.manipulability > y.manipulability;
}

class DriveChecker {
 public:
  // `res`: the resolution the drive is then made at (the planner's), so that what is checked
  // is what is made.
  explicit DriveChecker(const World& world, MotionResolution res = {})
      : world_(world), mp_(world, res), query_(std::make_unique<SceneQuery>(world.scene)) {}
  // One holder. `samples`, when given and feasible, receives the drive's samples.
  DriveCandidate check(const NeedleDrive& d, const HeldBy& held,
                       std::vector<WorldSample>* samples = nullptr) const;
  // One holder's pull of a running suture's throw (MotionPrimitives::pull), judged as a drive
  // is, its margins over the pull: a grasp that is not a tip grasp (NeedleDrive::usableTip) is
  // refused.
  DriveCandidate checkPull(const NeedleDrive& d, const HeldBy& held,
                           std::vector<WorldSample>* samples = nullptr) const;
  // The two stages of check() and checkPull(), for choosing among many holders by the cheap one
  // first, given the motion's needle poses made once (poses()). made(): the motion made (the
  // grasp rule, closed-form IK at every sample, no branch jump) and its margins, `feasible`
  // meaning only that; `*samples` receives its samples. inWorld(): then the world's one rule
  // over those samples, which leaves `*c` feasible or not as check() would (the samples cleared
  // when not).
  enum class Motion { kDrive, kPull };
  static std::vector<Pose> poses(const NeedleDrive& d, Motion m);
  DriveCandidate made(const NeedleDrive& d, const HeldBy& held, Motion m,
                      const std::vector<Pose>& poses, std::vector<WorldSample>* samples) const;
  void inWorld(const NeedleDrive& d, Motion m, DriveCandidate* c,
               std::vector<WorldSample>* samples) const;
  // A probe before made(): the grasp rule, then IK at every kProbeStride-th pose and the last,
  // for a fraction of made()'s cost. Where it fails, made() fails there or before (its
  // `reached` is at most the index returned); kProbePassed says nothing.
  static constexpr size_t kProbeStride = 8;
  static constexpr size_t kProbePassed = static_cast<size_t>(-1);
  size_t probe(const NeedleDrive& d, const HeldBy& held, Motion m,
               const std::vector<Pose>& poses) const;
  // Every holder `arm` (0: both) and `grasp` (-1: any) allow: the feasible ones first, by
  // margin, then manipulability; then the others, furthest first.
  std::vector<DriveCandidate> rank(const NeedleDrive& d, int arm = 0, int grasp = -1) const;
  const MotionPrimitives& primitives() const { return mp_; }

 private:
  const World& world_;
  MotionPrimitives mp_;
  std::unique_ptr<SceneQuery> query_;  // its own scratch: one checker per thread
};

// A drive sample's normalised joint-limit margin and manipulability (as above).
double jointLimitMargin(const Joints& q);
double manipulability(const Joints& q, double length_unit);

}  // namespace nr
