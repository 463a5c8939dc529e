#include "thread/instrument_touch.h"

#include <algorithm>
#include <cmath>

#include "grasps/grasp_set.h"

namespace nr {

double distanceToGeom(const mjModel* m, const mjData* d, int g, const Eigen::Vector3d& p) {
  const Eigen::Map<const Eigen::Vector3d> x(d->geom_xpos + 3 * g);
  // geom_xmat is row-major: its transpose maps world offsets into the geom's frame.
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->geom_xmat + 9 * g);
  const Eigen::Vector3d q = r.transpose() * (p - x);
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      return q.norm() - size[0];
    case mjGEOM_CAPSULE:
      return (q - Eigen::Vector3d(0, 0, std::clamp(q.z(), -size[1], size[1]))).norm() - size[0];
    case mjGEOM_CYLINDER: {
      const Eigen::Vector2d out(std::hypot(q.x(), q.y()) - size[0], std::abs(q.z()) - size[1]);
      return out.cwiseMax(0.0).norm() + std::min(out.maxCoeff(), 0.0);
    }
    case mjGEOM_BOX: {
      const Eigen::Vector3d out = q.cwiseAbs() - Eigen::Vector3d(size[0], size[1], size[2]);
      return out.cwiseMax(0.0).norm() + std::min(out.maxCoeff(), 0.0);
    }
    default:
      return (p - x).norm() - m->geom_rbound[g];
  }
}

namespace {

// Whether geom `g` lies within `reach` of the needle's wire: its arc sampled every half
// millimetre, finer than the reach.
bool onWire(const mjModel* m, const mjData* d, int g, const Eigen::Isometry3d& needle,
            double reach) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr int kSamples = 76;  // pi x 12 mm of arc
  for (int i = 0; i <= kSamples; ++i) {
    const double arc = kPi * i / kSamples;
    const Eigen::Vector3d wire = kNeedleRadius * Eigen::Vector3d(std::cos(arc), std::sin(arc), 0);
    if (distanceToGeom(m, d, g, needle * wire) < reach) return true;
  }
  return false;
}

}  // namespace

InstrumentGeoms::InstrumentGeoms(const SceneModel& scene) {
  for (int arm = 1; arm <= 2; ++arm) {
    std::vector<int> ids = scene.arm(arm).carried_geoms[0];
    for (const std::vector<int>& jaw : scene.arm(arm).jaw_carried_geoms)
      ids.insert(ids.end(), jaw.begin(), jaw.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (int g : ids) geoms_.push_back(Geom{g, scene.jawArmOfGeom(g)});
  }
}

std::optional<InstrumentTouch> InstrumentGeoms::touch(const mjModel* m, const mjData* d,
                                                      const std::vector<Eigen::Vector3d>& points,
                                                      double reach,
                                                      const std::array<bool, 2>& holding,
                                                      const Eigen::Isometry3d& needle) const {
  if (points.empty()) return std::nullopt;
  const Eigen::Vector3d& tail = points.front();
  for (const Geom& g : geoms_) {
    if (g.jaw_arm > 0 && holding[size_t(g.jaw_arm - 1)]) continue;
    if (g.jaw_arm > 0 && onWire(m, d, g.id, needle, kOnWireM + kNeedleWireRadius)) continue;
    for (const Eigen::Vector3d& p : points) {
      if ((p - tail).norm() < kSwageM) continue;
      const double dist = distanceToGeom(m, d, g.id, p);
      if (dist < reach) return InstrumentTouch{g.id, dist};
    }
  }
  return std::nullopt;
}

}  // namespace nr
