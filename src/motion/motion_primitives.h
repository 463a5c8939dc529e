// Owns the two kinds of motion as dense sequences of whole-world samples: a transfer (the
// holder carries the needle along a straight SE(3) path, the other arm at home) and a handoff
// (the receiver leaves home, approaches, closes; the giver opens, retreats, goes home). The
// motion validator checks exactly these samples and the plan builder times exactly these
// samples, so what is checked is what is executed. Whether they are valid is not decided here
// (world/motion_check.h); only whether they exist (IK within limits, no branch jump).
#pragma once

#include <vector>

#include "core/cancel_token.h"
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

// How each arm's free path in a handoff goes, between home and its pre-grasp (closed jaws,
// away from the needle): through these joint waypoints, listed from home outward (the receiver
// goes out along them, the giver comes back along them reversed); none, the straight joint-space
// line. Per arm, so a handoff and its reverse use the same route.
struct HandoffRoute {
  std::vector<Joints> via[2];  // PSM1's, PSM2's
  std::vector<Joints>& of(int arm) { return via[arm - 1]; }
  const std::vector<Joints>& of(int arm) const { return via[arm - 1]; }
  bool straight() const { return via[0].empty() && via[1].empty(); }
};

// Where each arm's free path lies in a handoff's samples: [begin, end) per arm (1, 2 at 0, 1).
struct HandoffLayout {
  size_t begin[2] = {0, 0}, end[2] = {0, 0};
  size_t& beginOf(int arm) { return begin[arm - 1]; }
  size_t beginOf(int arm) const { return begin[arm - 1]; }
  size_t& endOf(int arm) { return end[arm - 1]; }
  size_t endOf(int arm) const { return end[arm - 1]; }
  // The arm whose free path holds sample i, 0 when it lies elsewhere (at the needle).
  int freeArmAt(size_t i) const {
    for (int k = 0; k < 2; ++k)
      if (i >= begin[k] && i < end[k]) return k + 1;
    return 0;
  }
};

// Where a re-grip's free path (closed jaws, between the pre-grasps) lies in its samples:
// [across_begin, across_end).
struct RegripLayout {
  size_t across_begin = 0, across_end = 0;
};

class MotionPrimitives {
 public:
  MotionPrimitives(const World& world, MotionResolution res = {}) : ctx_(world), res_(res) {}

  // Samples from a to b inclusive of both ends, appended to `out`. Both are made from one
  // canonical direction (a transfer from the lexicographically smaller pose, a handoff with
  // the lower-numbered arm giving) and reversed when asked the other way, so that A -> B and
  // B -> A are the same samples in opposite order, bit for bit.
  MotionFailure transfer(const Pose& a, const Pose& b, const HeldBy& held,
                         std::vector<WorldSample>* out) const;
  // `in_tissue`: a tip handoff's, whose needle stays in the tissue on that drive's circle.
  MotionFailure handoff(const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                        std::vector<WorldSample>* out, const HandoffRoute& route = {},
                        HandoffLayout* layout = nullptr,
                        const NeedleDrive* in_tissue = nullptr) const;
  // A needle drive (a stitch): the holder at the joints that hold the needle at each of the
  // drive's angles (NeedleDrive::samplePsis, at most 1 deg apart: the needle's points move at
  // most 0.21 mm), the other arm at home; every sample is the drive's (it may be in the tissue
  // pad, on the circle). `*failed_at`, on failure: the index of the first angle it failed at.
  MotionFailure drive(const NeedleDrive& d, const HeldBy& holder, std::vector<WorldSample>* out,
                      size_t* failed_at = nullptr) const;
  // A throw's pull: the holder at the joints that hold the needle at each of its pull poses
  // (NeedleDrive::pullPoses: on around the circle, then up along the normal), the other arm at
  // home; every sample is the drive's, lifting (world_sample.h). `*failed_at` as for drive().
  MotionFailure pull(const NeedleDrive& d, const HeldBy& holder, std::vector<WorldSample>* out,
                     size_t* failed_at = nullptr) const;
  // A part of a throw's pull (NeedleDrive::pullPoses(psi_from, psi_to)), made as pull() is.
  MotionFailure pullPart(const NeedleDrive& d, const HeldBy& holder, double psi_from, double psi_to,
                         std::vector<WorldSample>* out, size_t* failed_at = nullptr) const;
  // A re-grip at `needle` on d's circle, in the tissue: `arm` opens its jaws on grasp `from`
  // (the tissue holds the needle from here), backs out open along its tool axis to the
  // pre-grasp, closes, goes in joint space to the pre-grasp of grasp `to` (through `route`'s
  // waypoints), opens, approaches along the tool axis and closes on it. The other arm stays at
  // home. `layout`: where the free path between the pre-grasps lies in the samples.
  MotionFailure regrip(const NeedleDrive& d, const Pose& needle, int arm, int from, int to,
                       std::vector<WorldSample>* out, const std::vector<Joints>& route = {},
                       RegripLayout* layout = nullptr) const;
  // drive() and pull() from their poses (drivePoses(d), d.pullPoses(); `lifting` for a pull),
  // made once for many holders: the holder at the joints that hold the needle at each pose,
  // continuing from the last.
  static std::vector<Pose> drivePoses(const NeedleDrive& d);
  MotionFailure holdAlong(const std::vector<Pose>& poses, const HeldBy& holder,
                          const NeedleDrive* drive, bool lifting, std::vector<WorldSample>* out,
                          size_t* failed_at) const;
  // The joints of `who` at its pre-grasp for holding the needle at `needle`.
  IkResult preGrasp(const HeldBy& who, const Pose& needle) const;
  // The straight joint-space line from a to b at the resolution (1 deg / 1 mm), both ends
  // included, appended.
  void jointPath(const Joints& a, const Joints& b, std::vector<Joints>* out) const;

  // Whether the arm goes from a to b in one sample's step (no IK branch change).
  bool continuous(const Joints& a, const Joints& b) const;
  const MotionResolution& resolution() const { return res_; }
  const World& world() const { return ctx_; }

  // The canonical order of two poses: position, then orientation (unit quaternion, w >= 0).
  static bool poseBefore(const Pose& a, const Pose& b);

  // A transfer from a to b taken in that direction (no canonical reversal) has
  // transferSteps(a, b) + 1 samples; transferPart appends samples `from` .. `to` of them,
  // inclusive, bit for bit as the whole transfer makes them (its continuity checked from its own
  // first sample on), so that two parts sharing a sample make the whole between them. With
  // `stop`, it gives up (kUnreachable) once it is cancelled: another thread's part has failed.
  int transferSteps(const Pose& a, const Pose& b) const;
  MotionFailure transferPart(const Pose& a, const Pose& b, const HeldBy& held, int from, int to,
                             std::vector<WorldSample>* out,
                             const CancelToken* stop = nullptr) const;

 private:
  MotionFailure transferFrom(const Pose& a, const Pose& b, const HeldBy& held,
                             std::vector<WorldSample>* out) const;
  MotionFailure handoffFrom(const Pose& needle, const HeldBy& giver, const HeldBy& receiver,
                            std::vector<WorldSample>* out, const HandoffRoute& route,
                            HandoffLayout* layout, const NeedleDrive* in_tissue) const;
  bool cartesianPath(int arm, const Pose& a, const Pose& b, std::vector<Joints>* out) const;
  // One arm's way from home to its grasp (home, through the route's waypoints, to the
  // pre-grasp in joint space, then along the tool axis to the grasp), appended to `path`;
  // `*zone`: where the straight line starts (from there on the jaws are at the needle).
  bool approachPath(const HeldBy& who, const Joints& at_grasp, const HandoffRoute& route,
                    std::vector<Joints>* path, size_t* zone) const;
  // The samples of a handoff whose receiver comes in along `in` and whose giver goes out along
  // `out` (both paths computed), with where each arm's free path lies in `layout`.
  void handoffSamples(const WorldSample& first, const HeldBy& giver, const HeldBy& receiver,
                      const std::vector<Joints>& in, size_t in_zone, const std::vector<Joints>& out,
                      size_t out_zone, std::vector<WorldSample>* samples,
                      HandoffLayout* layout) const;
  // The straight line along the tool axis from the tip at `at_grasp` to its pre-grasp (`fraction`
  // of the way back), appended.
  bool retreatPath(int arm, const Joints& at_grasp, std::vector<Joints>* path,
                   double fraction = 1) const;
  const World& ctx_;
  MotionResolution res_;
};

}  // namespace nr
