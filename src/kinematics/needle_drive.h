// Owns the geometry of a stitch: the circle through the entry and exit points that the needle
// follows when it is driven through tissue, the needle's pose at each drive angle psi, where
// the drive starts (the pre-drive pose) and ends, and which grasps can drive it. Pure geometry,
// as docs/INTERFACES.md ("Stitches") fixes it; no MuJoCo.
//
// Needle frame (models/needle.xml): arc at (r cos t, r sin t, 0), t in [0, pi]; the tail is
// t = 0, the tip t = pi. For entry E, exit X and surface normal n: the bite w = |X - E|, u =
// (X - E)/w, h = sqrt(r^2 - (w/2)^2), the centre C = (E + X)/2 + h n and the axis a = u x n
// (the needle frame's z). At psi = 0 the needle centre is C and the tip at E (the needle's x
// axis is (C - E)/r); driving turns the needle by +psi about a through C, so every point of it
// stays on the circle; the tip comes out at X when psi = beta, the angle between C->E and
// C->X, and the drive ends at psi_end = beta + psi_out (the tip's protrusion; 0.5 rad for a
// stitch). A running suture's throw then pulls the needle through (docs/INTERFACES.md,
// "Running suture"): on around the same circle until the tail has passed the exit by 0.15 rad
// (psi_pull = pi + beta + 0.15), then up along n until every point is kPullLift above.
#pragma once

#include <vector>

#include "kinematics/se3.h"

namespace nr {

struct StitchSpec {
  Eigen::Vector3d entry = Eigen::Vector3d::Zero(), exit = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the tissue surface's, outward
};

// Two stitches are one when their entries, exits and normals' directions agree within `tol_m`.
inline bool sameStitch(const StitchSpec& a, const StitchSpec& b, double tol_m) {
  return (a.entry - b.entry).norm() <= tol_m && (a.exit - b.exit).norm() <= tol_m &&
         (a.normal.normalized() - b.normal.normalized()).norm() <= tol_m;
}

class NeedleDrive {
 public:
  static constexpr double kExtraDrive = 0.5;      // rad past the exit: the tip out by ~6 mm
  static constexpr double kJawKeepOut = 0.15;     // rad of arc between the jaws and the tissue
  static constexpr double kPreDriveLift = 0.002;  // m: every needle point this far above
  static constexpr double kMaxStep = 3.14159265358979323846 / 180;  // 1 deg between samples
  static constexpr double kTailOut = 0.15;  // rad the pull takes the tail past the exit
  // m every needle point is lifted above the surface at the pull's end: the 2 mm a throw asks,
  // and 0.5 mm for the executed deviation.
  static constexpr double kPullLift = 0.0025;
  static constexpr double kMaxLiftStep = 0.0005;  // m between the lift's samples

  // The bite must be shorter than the needle's diameter, entry and exit distinct and the normal
  // of non-zero length (callers validate and say why; this throws std::invalid_argument).
  // `psi_out`: how far past the exit the drive takes the tip (rad). `offset`: where the needle is
  // held off the track, in its own frame (identity: on it). A needle believed a little off the
  // track, as a grasp error leaves it in the tissue, turns with it rigidly: its poses are the
  // track's times the offset (a closed loop's pulls and retried tip handoffs); the pre-drive
  // angle is the track's.
  NeedleDrive(const StitchSpec& stitch, double radius, double psi_out = kExtraDrive,
              const Pose& offset = Pose::Identity());

  const StitchSpec& stitch() const { return stitch_; }
  double radius() const { return r_; }
  double bite() const { return w_; }
  double beta() const { return beta_; }
  double psiOut() const { return psi_out_; }
  double psiEnd() const { return beta_ + psi_out_; }
  double psiPull() const { return kPi + beta_ + kTailOut; }
  // The pre-drive angle -psi_0: the smallest back-rotation that puts every point of the
  // needle's centre line kPreDriveLift above the surface.
  double psiStart() const { return psi_start_; }
  const Eigen::Vector3d& centre() const { return c_; }
  const Eigen::Vector3d& axis() const { return a_; }
  const Eigen::Vector3d& normal() const { return n_; }
  const Pose& offset() const { return offset_; }

  Pose needleAt(double psi) const;
  Eigen::Vector3d tipAt(double psi) const;
  // The drive angles of the motion: from psiStart() to psiEnd(), at most kMaxStep apart, with
  // psi = 0 (the tip at the entry) and psi = beta (the tip at the exit) among them.
  std::vector<double> samplePsis() const;
  // A grasp at arc angle t keeps its jaws out of the tissue for the whole drive.
  bool usable(double grasp_arc) const { return grasp_arc + psiEnd() < kPi - kJawKeepOut; }
  // A tip grasp (for the pull) holds the protruding part, its jaws clear of the exit.
  bool usableTip(double grasp_arc) const { return grasp_arc > kPi - psi_out_ + kJawKeepOut; }
  // The same at drive angle `psi` of the pull, the jaws `keep_out` rad of arc past the exit.
  bool clearOfExit(double grasp_arc, double psi, double keep_out = kJawKeepOut) const {
    return grasp_arc > kPi - (psi - beta_) + keep_out;
  }
  // The pull's needle poses: on around the circle from psiEnd() to psiPull(), at most kMaxStep
  // apart, then up along the normal, at most kMaxLiftStep apart, to pulledPose(). `*turns`: how
  // many of them (from the first) are on the circle.
  std::vector<Pose> pullPoses(size_t* turns = nullptr) const;
  // A part of the pull, as a throw with re-grips makes it: pullPoses()'s from the one at
  // psi_from to the one at psi_to (both within [psiEnd(), psiPull()]), with the lift when psi_to
  // is psiPull(). pullPsi(i): the angle of pull pose i on the circle; pullIndex(psi): the pose
  // nearest that angle.
  std::vector<Pose> pullPoses(double psi_from, double psi_to) const;
  double pullPsi(size_t i) const;
  size_t pullIndex(double psi) const;
  // Where the pull ends: psiPull()'s pose lifted until every point is kPullLift above.
  Pose pulledPose() const;
  // How far a point lies from the drive circle (in its plane and out of it).
  double offCircle(const Eigen::Vector3d& p) const;
  // Whether a needle pose is one of the drive's (on the circle: centre at C, plane normal a; with
  // an offset, the pose times the offset's inverse is).
  bool onCircle(const Pose& needle, double tol_m = 1e-6, double tol_rad = 1e-5) const;
  // Height of the lowest point of the needle's centre line above the surface plane (through
  // the entry, normal n).
  double lowestHeight(const Pose& needle) const;

  static constexpr double kPi = 3.14159265358979323846;

 private:
  int pullSteps() const;  // the pull's steps on the circle
  StitchSpec stitch_;
  double r_, w_, beta_, psi_start_ = 0, psi_out_;
  Eigen::Vector3d n_, u_, c_, a_;
  Eigen::Matrix3d r0_;  // the needle's orientation at psi = 0
  Pose offset_ = Pose::Identity();
};

// The lowest point of a needle arc of radius r (centre line, t in [0, pi]) above the plane
// through p0 with unit normal n: exact (the arc's height is a sinusoid in t).
double arcLowestHeight(const Pose& needle, double r, const Eigen::Vector3d& p0,
                       const Eigen::Vector3d& n);

}  // namespace nr
