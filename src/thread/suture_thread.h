// Owns the suture thread in a run (docs/DESIGN.md, "The suture thread"): a thread of fixed
// length from the needle's tail (which drives it, one way: the thread never moves the needle)
// to its far end, lying on the pad with a stopper knot that no hole lets through. A hole is made
// where the needle's tip passes the pad's top, and its channel is the tip's path below the top,
// from the entry to the exit. Once the tail has gone through a channel, the thread passes through
// it: it lies along the channel and meets the top only at its two holes, so it cannot leave it
// sideways. Between the holes (and from the last exit to the needle, and from the first entry to
// the knot) it lies in parts outside the tissue, each with the length of thread it holds, drawn as
// a rope of position-based dynamics pinned at its ends, lying on the pad. The tissue grips the
// thread: it slides through the holes only as the needle draws it, the slack nearest the needle
// taken up first; when no part has any left (the knot at the first entry), the thread stretches,
// and its tension is its axial stiffness EA times that strain.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "grasps/grasp_set.h"
#include "scene/scene_model.h"

namespace nr {

struct ThreadSettings {
  double length_m = 0.10;  // from the far end to the needle's tail
  int segments = 50;       // of the whole thread: its parts' points lie length_m / segments apart
  // Axial stiffness (N): a 3-0 monofilament, E about 2 GPa over a 0.2 mm diameter.
  double axial_stiffness_n = 60;
  double radius_m = 0.0001;
};

// A hole's channel: the tip's path below the pad's top, from the entry (its first point, on the
// top) to the exit (its last, on the top, once the tip is out).
struct ThreadChannel {
  std::vector<Eigen::Vector3d> path;
  bool complete = false;
  const Eigen::Vector3d& entry() const { return path.front(); }
  const Eigen::Vector3d& exit() const { return path.back(); }
  double length() const;
};

// Where the thread crosses the pad's top, in order from the far end to the needle.
struct ThreadCrossing {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool entry = false;  // going down into the pad (else coming up out of it)
  double arc = 0;      // m of thread from the far end to it
};

// How far the needle's tail can go from where the thread last leaves the tissue before the
// thread stretches: the thread outside that exit, and all the slack behind it that the tail can
// draw through the holes (every loop drawn straight, the knot drawn to the first entry).
struct ThreadReach {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  // the newest exit it passes
  double length_m = 0;
};

// The polyline's points, `n` + 1 of them (n >= 1), spread evenly along its length (none of none).
std::vector<Eigen::Vector3d> resampledLine(const std::vector<Eigen::Vector3d>& line, int n);

// The point of the segment from `a` to `b` nearest `p`.
Eigen::Vector3d closestOn(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& p);

class SutureThread {
 public:
  // The thread laid from the needle's tail straight down to the pad and along it towards and
  // past the pad's centre.
  SutureThread(const ThreadSettings& s, const TissuePad& pad, const Eigen::Vector3d& tail);
  // What the knot leaves of the thread outside the first entry: it goes no further in.
  static constexpr double kKnotTailM = 0.002;
  // The needle's tip is at `tip`: a channel opens where it passes below the top, grows along its
  // path and closes where it comes out.
  void tipAt(const Eigen::Vector3d& tip);
  // Advances the thread by `h` seconds with the needle's tail at `tail`.
  void step(double h, const Eigen::Vector3d& tail);
  // Both of the above for the needle at pose `needle`: its tip and its tail (the swage).
  void follow(double h, const Pose& needle) {
    tipAt(tipOf(needle));
    step(h, tailOf(needle));
  }
  static Eigen::Vector3d tipOf(const Pose& needle) { return needleTip(needle); }
  static Eigen::Vector3d tailOf(const Pose& needle) { return needleTail(needle); }

  // The thread's points from the needle's tail to the far end.
  std::vector<Eigen::Vector3d> points() const;
  const std::vector<ThreadChannel>& channels() const { return channels_; }
  // How many channels the thread passes through.
  size_t passages() const { return passages_.size(); }
  // Its length now over its own, less one (0 while any part is slack).
  double stretch() const { return stretch_; }
  double tension() const { return stretch_ * s_.axial_stiffness_n; }  // N
  std::vector<ThreadCrossing> crossings() const;
  // The thread held between the newest channel's entry and the previous one's exit over the
  // straight distance between them: how snug the last loop lies (NaN before two passages).
  double loopRatio() const;
  double length() const { return s_.length_m; }
  // None before the thread passes a channel, or while the tail is in one.
  std::optional<ThreadReach> reach() const;
  // The thread its parts and passages hold: its length, whatever slides where.
  double accounted() const;

 private:
  // Thread outside the tissue between two fixed points: from `a` (towards the needle) to `b`.
  struct Part {
    double length = 0;                   // the thread it holds
    std::vector<Eigen::Vector3d> x, px;  // its shape now and a step ago, from a to b
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    bool free_end = false;  // b is the thread's far end, not a point it is held at
  };
  void layOut(const Eigen::Vector3d& tail);
  // The tail going into, through and out of the newest channel.
  void followTail(const Eigen::Vector3d& tail);
  void placeEnds(const Eigen::Vector3d& tail);
  // Each part at least as long as the straight way between its ends: what one lacks slides to
  // it through the holes from the nearest part towards the knot that has slack.
  void drawThrough();
  void relax(Part& p, double h) const;
  // Channel c's path point nearest p, and its arc length from the entry.
  double arcAlong(int c, const Eigen::Vector3d& p) const;
  ThreadSettings s_;
  TissuePad pad_;
  std::vector<ThreadChannel> channels_;
  std::vector<int> passages_;  // the channels it passes through, the needle's side first
  std::vector<Part> parts_;    // passages_.size() + 1 of them, the needle's side first
  int partial_ = -1;           // the channel the tail is in, going through
  double partial_arc_ = 0;     // how far along it the tail is
  bool tip_below_ = false, have_tip_ = false;
  Eigen::Vector3d last_tip_ = Eigen::Vector3d::Zero(), tail_ = Eigen::Vector3d::Zero();
  double stretch_ = 0;
};

}  // namespace nr
