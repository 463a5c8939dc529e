// Owns the geometry of a gripper closing on a needle that is not where it was aimed: the jaws'
// capture window (do they catch the wire at all), the grasp they take when they do (the wire
// straightened along the jaws), a grasp error (a slide along the wire and a roll about it) and
// how far apart two grasps are in those same terms. All in the tool-tip frame; no dynamics.
#pragma once

#include <optional>

#include "grasps/grasp_set.h"

namespace nr {

// The jaws catch the wire when its closest point to their grasp point is within `reach_m` and
// its tangent there within `angle_rad` of the wire direction the aimed grasp has.
struct CaptureWindow {
  double reach_m = 0.0015;               // 1.5 mm
  double angle_rad = 0.523598775598299;  // 30 deg
};

// The wire's axis at arc angle `arc` (0 the tail, pi the tip), in the needle's frame.
Eigen::Vector3d wirePoint(double arc);

// The arc angle, in [0, pi], of the needle point nearest `p` (in the needle's frame).
double nearestArc(const Eigen::Vector3d& p);

// The aimed grasp's grasp point: the wire point it puts between the jaws, in the tip frame.
Eigen::Vector3d jawPoint(const Grasp& aimed);

// The grasp the jaws take, closing where `aimed` puts them on a needle that really sits at
// `needle_in_tip`: the wire's closest point to the jaw point moved onto it, the wire turned (the
// least rotation) onto the aimed wire direction, so its roll about the wire is the needle's own.
// None when the wire is outside the window: a miss.
std::optional<Eigen::Isometry3d> capturedGrasp(const Grasp& aimed,
                                               const Eigen::Isometry3d& needle_in_tip,
                                               const CaptureWindow& window = {});

// `grasp` (needle in tip) with the needle slid along the wire by `slide_m` (metres of arc, the
// jaws then on the point that far toward the needle's tail) and rolled about the wire at the
// jaws by `roll_rad`. The jaw point stays on the needle: the slide stops at the arc's ends.
Eigen::Isometry3d offsetGrasp(const Eigen::Isometry3d& grasp, double slide_m, double roll_rad);

// How far two poses of the needle (in any one frame) put its tip (arc angle pi), its middle
// (pi / 2) and its base, the tail the thread is swaged on (arc angle 0): the points a needle
// tracker is scored at (AMBF's SRC).
struct NeedlePointErrors {
  double tip_m = 0, middle_m = 0, base_m = 0;
};
NeedlePointErrors needlePointErrors(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// How far grasp `b` is from grasp `a`: the arc between the wire points at the jaws (metres), the
// angle between the needle planes (rad), and the sector `b`'s arc lies in.
struct GraspDifference {
  double slide_m = 0, roll_rad = 0;
  int sector = 0;
};
GraspDifference graspDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace nr
