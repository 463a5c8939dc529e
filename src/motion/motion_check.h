// Owns the one definition of a valid motion, given as the dense samples that will be executed
// (the executor moves every joint on a straight line between consecutive samples), and checking
// it with as few scene queries as that definition allows.
//
// A motion is valid when (1) every sample is valid by World::check, keeping the planning
// clearance c from everything it may not touch, and (2) every configuration the executor passes
// through between samples keeps at least c/2.
//
// How it is checked without querying everything: a query at a configuration a says how far the
// nearest pair that may not touch is, d(a), up to the query margin. MotionBound bounds how far
// any point of either arm (and the needle, carried by its holder) can travel along the path from
// a; two points approach each other by at most the sum of both arms' travel B(a -> x). So every
// configuration x after a with B(a -> x) <= d(a) - c keeps c: samples there need no query of
// their own (conservative advancement). Where that runs out the next sample is queried, and the
// stretch between is safe when B(a -> b) <= d(a) + d(b) - c (from both ends, the distance
// anywhere between is at least (d(a) + d(b) - B) / 2 >= c/2); otherwise configurations inside
// are queried too, halving until every piece is that short. The executed trajectory keeps its
// dense samples; only the checking is sparser where the space is open. Allowed contacts or
// holders change only at a few samples (grasping, releasing): the walk restarts there.
#pragma once

#include <vector>

#include "world/world.h"

namespace nr {

// At one configuration, for each collision body (SceneModel::collisionParts): what carries it
// (its arm's DH joints, its jaw joint for a jaw body; the needle rides on its holder's wrist)
// and, for each of those joints, the distance from the joint's axis to the body's furthest
// point: the radius of the arcs its points travel when that joint turns.
struct Reach {
  struct Part {
    int arm = 0;          // the arm that moves it, 0 for nothing (static, or a needle unheld)
    unsigned joints = 0;  // bit j: DH joint j of that arm carries it
    int jaw = -1;         // its jaw joint (0, 1), -1 if none
    double r[7] = {};     // per DH joint, then the jaw joint
  };
  std::vector<Part> parts;
};

// How far each joint and jaw moves along a path (sums of absolute changes).
struct PathLength {
  Joints joint[2] = {Joints::Zero(), Joints::Zero()};  // PSM1's, PSM2's
  double jaw[2] = {0, 0};
  const Joints& jointsOf(int arm) const { return joint[arm - 1]; }
  double jawOf(int arm) const { return jaw[arm - 1]; }
  void add(const WorldSample& from, const WorldSample& to, double fraction = 1.0);
  // The lengths from a point of a path to a later one, from their lengths from its start.
  PathLength minus(const PathLength& earlier) const;
};

// Bounds on how far points travel along a path, from the reach at its start: a joint that
// turns by L carries every point of a body it carries along an arc no longer than L times the
// point's distance from its axis, which is at most the reach plus the most the joints below
// can have moved the point; the insertion slide moves them by its own travel. Two bodies on
// one arm move together by the joints that carry both: only the others bring them closer.
class MotionBound {
 public:
  explicit MotionBound(const SceneModel& scene) : scene_(scene) {}
  // Needs kinematics at `at` in `d`.
  Reach reach(const mjData* d, const WorldSample& at) const;
  // The most collision parts a and b can approach each other along a path of these lengths,
  // and the most any point of one part travels.
  double approach(const Reach& r, int a, int b, const PathLength& l) const;
  double travel(const Reach& r, int part, const PathLength& l) const;
  // The longest path of any point of any collision body along the straight step a -> b
  // (kinematics at a in d).
  double operator()(const mjData* d, const WorldSample& a, const WorldSample& b) const;

 private:
  double travel(const Reach::Part& body, int shared, const PathLength& l) const;
  double reachOf(const mjData* d, int joint, const std::vector<int>& geoms, bool needle) const;
  const SceneModel& scene_;
};

// The configuration a fraction f along the straight joint-space step from a to b: joints and
// jaws interpolated; an arm holds inside the step only if it holds at both ends, and its jaws
// may touch the needle only if both ends allow it (stricter than either end, and the same
// whichever way the step is taken); the needle where the holder carries it (exactly a's needle
// when the holder does not move, as in a handoff); inside a drive's step, in the drive.
WorldSample between(const World& world, const WorldSample& a, const WorldSample& b, double f);

struct MotionCheck {
  bool ok = true;
  SampleCheck why;      // the first fault found
  size_t step = 0;      // the sample (or the step from it) where it was found
  bool inside = false;  // found inside the step from sample `step`, not at a sample
  long queries = 0;     // scene queries spent
};

// Ends inside the clearance. A problem's start or goal may lie within the planning clearance
// of something as long as it touches nothing: it is where the needle is. A motion that starts
// (or ends) there may keep pairs inside the clearance only in a short stretch next to that end:
// at most kEndStretchSamples samples (10 mm or 10 deg of travel at the 1 mm / 1 deg
// resolution), only pairs that were already inside at the end, each only moving away (its
// distance never shrinks from one sample to the next), and nothing ever touches (inside the
// steps too, by the same bound as below with a clearance of zero for those pairs). The needle
// near the tissue pad likewise: inside the pad's clearance only if it was at the end, its height
// never shrinking. Past the first sample that keeps the full clearance the motion is checked as
// any other.
constexpr int kEndStretchSamples = 10;
struct MotionEnds {
  bool first = false, last = false;  // samples.front() / samples.back() is a problem's end
};

// The motion as above. Probes the middle sample first: a motion that collides usually does so
// over a stretch, and the middle finds it after one query. Without `probe_middle`, from the
// first sample on (for a piece that rarely collides, where the probe is a query more).
MotionCheck checkMotion(const World& world, SceneQuery& query,
                        const std::vector<WorldSample>& samples, bool explain = false,
                        MotionEnds ends = {}, bool probe_middle = true);

// The stretch next to one end of `samples` (its last with `from_last`), as above: on success
// `*clear` is the index of the first sample, going from that end, that keeps the full
// clearance (the end itself when it does).
MotionCheck checkEndStretch(const World& world, SceneQuery& query,
                            const std::vector<WorldSample>& samples, bool from_last, size_t* clear,
                            bool explain = false);

// How far apart each pair of collision bodies is at one configuration (SceneQuery's body
// distances after the configuration was queried).
using PartDistances = std::vector<double>;
// Into `*out`, reusing its storage: a motion check asks this after every query.
void partDistances(const SceneQuery& query, PartDistances* out);

// The inside of one step only, given how far apart the bodies are at its two ends (each end
// queried with the contacts the step allows). The step is taken from its lexicographically
// smaller end, so a -> b and b -> a check bit-identical configurations.
MotionCheck checkStep(const World& world, SceneQuery& query, const WorldSample& a,
                      const WorldSample& b, const PartDistances& at_a, const PartDistances& at_b,
                      bool explain = false);

}  // namespace nr
