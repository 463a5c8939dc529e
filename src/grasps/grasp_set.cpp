#include "grasps/grasp_set.h"

#include <algorithm>
#include <cmath>

namespace nr {

Eigen::Isometry3d GraspSet::transform(const GraspParams& g) {
  // R = R0 Rx(a) Ry(b) Rz(-t); p puts arc point t on the tip z axis at z = -depth, wire along x.
  Eigen::Matrix3d r0;
  r0 << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d r = r0 * Eigen::AngleAxisd(g.tilt, Eigen::Vector3d::UnitX()).matrix() *
                            Eigen::AngleAxisd(g.plane, Eigen::Vector3d::UnitY()).matrix() *
                            Eigen::AngleAxisd(-g.arc, Eigen::Vector3d::UnitZ()).matrix();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  const double a = g.tilt, b = g.plane;
  t.translation() << kNeedleRadius * std::sin(a) * std::sin(b), kNeedleRadius * std::cos(b),
      -g.depth - kNeedleRadius * std::cos(a) * std::sin(b);
  return t;
}

int GraspSet::sectorOf(double arc) {
  const double pi = 3.14159265358979323846;
  if (arc <= pi / 3) return 0;
  if (arc <= 2 * pi / 3) return 1;
  return 2;
}

GraspSet::GraspSet(const GraspGrid& grid) {
  auto add = [this](const GraspParams& p) {
    grasps_.push_back(Grasp{p, transform(p), sectorOf(p.arc)});
  };
  // index = (plane_count * arc_count) * i_depth + arc_count * i_plane + i_arc
  for (double depth : grid.depths)
    for (int ib = 0; ib < grid.plane_count; ++ib)
      for (int it = 0; it < grid.arc_count; ++it)
        add(GraspParams{depth, grid.tilt, grid.plane_start + ib * grid.plane_step,
                        grid.arc_start + it * grid.arc_step});
  if (grid.append_nominal) add(grid.nominal);
  plannable_ = size();
}

int GraspSet::addExtra(const Eigen::Isometry3d& needle_in_tip) {
  // The wire point at the jaws: the tip z axis point nearest the needle's circle, in the
  // needle's frame; its angle is the arc, its distance behind the tip the depth.
  const Eigen::Vector3d jaw_in_needle = needle_in_tip.inverse().translation();
  const double pi = 3.14159265358979323846;
  GraspParams p;
  const double a = std::atan2(jaw_in_needle.y(), jaw_in_needle.x());
  p.arc = a >= 0 ? a : a < -pi / 2 ? pi : 0.0;  // below the chord: the nearer end
  const Eigen::Vector3d wire = needle_in_tip * Eigen::Vector3d(kNeedleRadius * std::cos(p.arc),
                                                               kNeedleRadius * std::sin(p.arc), 0);
  p.depth = -wire.z();
  grasps_.push_back(Grasp{p, needle_in_tip, sectorOf(p.arc)});
  return size() - 1;
}

const GraspSet& GraspSet::paper() {
  static const GraspSet set{GraspGrid{}};
  return set;
}

}  // namespace nr
