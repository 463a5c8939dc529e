// Owns the discrete set of needle grasps: each grasp is the needle frame expressed in the tool-tip
// frame, made from four parameters (depth, tilt, plane angle, arc angle), with the arc sector it
// occupies. The default set is the paper's 148; the grid is data so finer sets can be tried.
// A set may also carry extra grasps after the grid's (a grasp a gripper was observed to hold,
// in general none of the grid's): they are held and planned with, but never sampled, handed
// off to or chosen as a goal; `plannable()` counts the grid's.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "kinematics/psm_kinematics.h"

namespace nr {

constexpr double kNeedleRadius = 0.012;
constexpr double kNeedleWireRadius = 0.0005;

// The needle's ends, for the needle at pose `needle` (models/needle.xml: arc angle pi is the
// tip, 0 the tail, where a thread is swaged on).
inline Eigen::Vector3d needleTip(const Eigen::Isometry3d& needle) {
  return needle * Eigen::Vector3d(-kNeedleRadius, 0, 0);
}
inline Eigen::Vector3d needleTail(const Eigen::Isometry3d& needle) {
  return needle * Eigen::Vector3d(kNeedleRadius, 0, 0);
}

struct GraspParams {
  double depth = 0.003;  // m behind the tip where the wire sits
  double tilt = 0.0;     // a: tilt in the tip x-z plane
  double plane = 0.0;    // b: rotation of the needle plane about its tangent
  double arc = 0.0833;   // t: where on the arc (rad from the needle's x axis)
};

struct Grasp {
  GraspParams params;
  Eigen::Isometry3d needle_in_tip;  // G: T_world_needle = T_world_tip * G
  int sector = 0;                   // 0, 1, 2 by arc angle thirds
};

// The grid the paper's planner enumerates: every depth x plane step x arc step, then one nominal.
struct GraspGrid {
  std::vector<double> depths{0.002, 0.003, 0.004};
  double tilt = 0.0;
  double plane_start = -3.1415, plane_step = 1.04716;
  int plane_count = 7;
  double arc_start = 0.0833, arc_step = 0.44025;
  int arc_count = 7;
  bool append_nominal = true;
  GraspParams nominal{};
};

// Where an arm whose base (remote centre of motion) is at `base`, at joints `q`, holds the
// needle with the needle in its tool tip at `needle_in_tip` (a grasp of the set, or one a
// gripper really caught): the needle's pose in the world. The one definition every part uses.
inline Eigen::Isometry3d heldNeedle(const Eigen::Isometry3d& base, const Joints& q,
                                    const Eigen::Isometry3d& needle_in_tip) {
  return base * PsmKinematics::forward(q) * needle_in_tip;
}
inline Eigen::Isometry3d heldNeedle(const Eigen::Isometry3d& base, const Joints& q,
                                    const Grasp& grasp) {
  return heldNeedle(base, q, grasp.needle_in_tip);
}

class GraspSet {
 public:
  explicit GraspSet(const GraspGrid& grid = GraspGrid{});
  static const GraspSet& paper();  // the default 148

  int size() const { return static_cast<int>(grasps_.size()); }
  // The grid's grasps, indices [0, plannable()): the ones a planner may choose.
  int plannable() const { return plannable_; }
  bool isExtra(int i) const { return i >= plannable_ && i < size(); }
  // Appends an extra grasp (needle in tool tip, wire through the tip's z axis as every grasp
  // has it); its arc and sector come from the wire point at the jaws. Returns its index.
  int addExtra(const Eigen::Isometry3d& needle_in_tip);
  const Grasp& operator[](int i) const { return grasps_.at(static_cast<size_t>(i)); }
  int sector(int i) const { return (*this)[i].sector; }
  bool contains(int i) const { return i >= 0 && i < size(); }

  static Eigen::Isometry3d transform(const GraspParams& p);
  static int sectorOf(double arc);

 private:
  std::vector<Grasp> grasps_;
  int plannable_ = 0;
};

}  // namespace nr
