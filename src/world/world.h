// Owns the world that every check is asked against: the compiled scene (shared, read-only), the
// grasp set, and the one definition of a valid instant of the world. Every caller that asks "is
// this valid?" (the planner's checkers, problem validation, the problem generator, the plan
// checker) calls check() here, so a rule added here holds everywhere at once. As in MuJoCo's
// model and data, the world is immutable and shared; the scene query a check runs on (one
// mjData) is the caller's, passed explicitly: one per thread.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "grasps/grasp_set.h"
#include "grasps/handoff_rules.h"
#include "scene/scene_query.h"

namespace nr {

// Why an instant of the world is not valid; kNone when it is.
enum class Fault {
  kNone,
  kNoHolder,         // nobody holds the needle
  kBadHolder,        // an arm that is not 1 or 2, or a grasp outside the set
  kUnreachable,      // the holder cannot take the tip pose the grasp needs (with checkState)
  kJointLimits,      // a joint outside its limits
  kHoldersDisagree,  // two holders put the needle in different places
  kSameSector,       // both grippers hold one arc sector
  kOutOfView,        // the needle outside the endoscope's view
  kInTissue,         // the needle enters the tissue pad (or, outside a drive, its clearance)
                     // off a drive's circle
  kOffDrive,         // a drive sample whose needle is not on its drive circle
  kCollision,        // something comes within the planning clearance that may not
};

struct World;

// Where the holders of a motion's samples put the needle, the last answer per arm kept: a motion
// check asks for every sample, and in a handoff the holders stand still for most of them. One
// motion check owns one (it is scratch, for one world).
class ImpliedNeedles {
 public:
  const Pose& of(const World& world, int arm, const WorldSample& s);

 private:
  struct Entry {
    bool valid = false;
    Joints q;
    int grasp = -1;
    Pose needle;
  };
  PerArm<Entry> last_;
};

struct SampleCheck {
  Fault fault = Fault::kNone;
  int arm = 0, joint = -1;            // kJointLimits: which (arm 1/2, joint 0-5)
  IkResult ik;                        // kUnreachable: the IK answer
  std::vector<ContactPair> contacts;  // kCollision, when explained: every offending pair
  // When the scene was queried (-inf otherwise): the distance of the nearest pair that may not
  // touch, up to the query margin, and a distance no such pair is closer than (SceneQuery's
  // Proximity); and the clearance the instant had to keep.
  double clearance = -std::numeric_limits<double>::infinity();
  double bound = -std::numeric_limits<double>::infinity();
  double required = SceneModel::kPlanningClearance;
  // kInTissue: how far the needle's lowest point is above the pad's top plane (negative: in).
  double tissue = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return fault == Fault::kNone; }
  // One sentence, naming the joint or the bodies.
  std::string describe() const;
};

struct World {
  World(std::shared_ptr<const SceneModel> s, const GraspSet& g) : scene(std::move(s)), grasps(g) {}
  std::shared_ptr<const SceneModel> scene;
  const GraspSet& grasps;

  const Pose& base(int arm) const { return scene->arm(arm).base; }
  // Tool-tip pose (in the arm's base frame) that holds the needle at `needle` with `grasp`.
  Pose tipInBase(int arm, const Pose& needle, int grasp) const {
    return base(arm).inverse() * needle * grasps[grasp].needle_in_tip.inverse();
  }
  Pose needleFromJoints(int arm, const Joints& q, int grasp) const {
    return heldNeedle(base(arm), q, grasps[grasp]);
  }
  // Joints for `arm` holding the needle at `needle` with `grasp`. The roll range is narrower
  // than a turn, so IK has one answer within limits: the same pose always gives the same joints.
  IkResult holdingJoints(int arm, const Pose& needle, int grasp) const {
    return PsmKinematics::inverse(tipInBase(arm, needle, grasp));
  }
  // The surgeon must see the needle: its centre inside the endoscope's view cone (kViewMargin
  // of the half field of view) and at least kViewMinDistance ahead of the lens.
  static constexpr double kViewMargin = 1.0, kViewMinDistance = 0.015;
  bool needleInView(const Pose& needle) const;
  // Two holders' implied needle poses are the same pose up to IK rounding.
  static constexpr double kAgreeM = 1e-6, kAgreeRad = 1e-5;
  // The tissue holds a needle no arm holds only this deep (m): a re-grip's 3.6 mm of wire left
  // in the tissue lies at least 0.36 mm deep for the shortest bite, 6 mm.
  static constexpr double kTissueHoldDepthM = 0.0002;

  // The one rule. An instant of the world is valid when: someone holds the needle with a grasp
  // of the set; every joint is within its limits; all holders put the needle where the sample
  // says; two holders never share an arc sector; the needle is in the endoscope's view; nothing
  // comes within the planning clearance of anything but the jaws of an arm that holds the
  // needle or is in its grasp zone. Cheap rules first. With `explain`, a collision lists every
  // offending pair (allocates); without, it stops at the first fault.
  // Every rule but the clearance (no scene query): what a sample needs when a motion check has
  // already shown it clear (world/motion_check.h).
  // The needle keeps `required` from the tissue pad's top plane (the whole plane, not only the
  // pad's face: the needle has no business below it) except in a drive, where it must be on
  // the drive's circle.
  SampleCheck checkRules(const WorldSample& s, double required = SceneModel::kPlanningClearance,
                         ImpliedNeedles* implied_needles = nullptr) const;
  // `required` is the clearance to keep: the planning clearance at samples, half of it inside
  // the steps between them (world/motion_check.h). With `distances`, the query also leaves how
  // far each pair of parts is in `query` (SceneQuery::partDistance), for motion checks.
  // `implied_needles`: a motion check's scratch (none: computed afresh).
  SampleCheck check(SceneQuery& query, const WorldSample& s, bool explain = false,
                    double required = SceneModel::kPlanningClearance, bool distances = false,
                    ImpliedNeedles* implied_needles = nullptr) const;
  // A hybrid state (needle pose, holder): the holder at the joints that hold the needle there
  // (kUnreachable when none within limits), the other arm at home, then check().
  // `required` as for check(): a problem's start or goal needs only 0 (it may lie inside the
  // clearance, touching nothing; world/motion_check.h).
  SampleCheck checkState(SceneQuery& query, const Pose& needle, const HeldBy& held,
                         bool explain = false, WorldSample* sample = nullptr,
                         double required = SceneModel::kPlanningClearance) const;
  // The instant a hybrid state stands for: holder at `q`, the other arm at home.
  WorldSample holding(const HeldBy& held, const Joints& q, const Pose& needle) const;
};

}  // namespace nr
