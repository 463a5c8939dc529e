#include "thread/instrument_touch.h"

#include <algorithm>
#include <cmath>

#include "grasps/grasp_capture.h"
#include "thread/suture_thread.h"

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

// The thread through `points` sampled at most `step` apart along it, from `from` (m along it
// from the first point) on.
std::vector<Eigen::Vector3d> sampled(const std::vector<Eigen::Vector3d>& points, double from,
                                     double step) {
  std::vector<Eigen::Vector3d> out;
  double along = 0;
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    const Eigen::Vector3d &a = points[k], &b = points[k + 1];
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 0; i < n; ++i)
      if (along + len * i / n >= from) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
    along += len;
  }
  if (!points.empty() && along >= from) out.push_back(points.back());
  return out;
}

}  // namespace

InstrumentGeoms::InstrumentGeoms(const SceneModel& scene) {
  const mjModel* m = scene.model();
  const int pad = mj_name2id(m, mjOBJ_BODY, "tissue_pad");
  for (const CollisionPart& part : scene.collisionParts()) {
    // The arms' links and the static scene's instruments (the endoscope); the thread lies on the
    // pad, and the needle is where it is attached.
    if (part.arm < 0 || part.body == pad) continue;
    for (int g : part.geoms) {
      if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;  // planning's bounds
      const int arm = scene.jawArmOfGeom(g);
      geoms_.push_back(Geom{g, arm});
      if (arm > 0)  // a jaw box's length is its largest extent
        jaw_length_[size_t(arm - 1)] =
            std::max(jaw_length_[size_t(arm - 1)],
                     2 * *std::max_element(m->geom_size + 3 * g, m->geom_size + 3 * g + 3));
    }
  }
  for (int arm : {1, 2}) tip_site_[size_t(arm - 1)] = scene.arm(arm).tip_site;
  constexpr double kPi = 3.14159265358979323846;
  constexpr int kSamples = 76;  // every half millimetre of the 12 mm radius's half circle
  for (int i = 0; i <= kSamples; ++i) wire_.push_back(wirePoint(kPi * i / kSamples));
}

bool InstrumentGeoms::jawsAtTheWire(const mjData* d, int arm,
                                    const Eigen::Isometry3d& needle) const {
  const int s = tip_site_[size_t(arm - 1)];
  const Eigen::Vector3d tip(Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * s));
  const Eigen::Vector3d out(d->site_xmat[9 * s + 2], d->site_xmat[9 * s + 5],
                            d->site_xmat[9 * s + 8]);  // the tip frame's z, out of the jaws
  const Eigen::Vector3d back = tip - jaw_length_[size_t(arm - 1)] * out;
  const double reach = CaptureWindow{}.reach_m;
  return std::any_of(wire_.begin(), wire_.end(), [&](const Eigen::Vector3d& w) {
    const Eigen::Vector3d p = needle * w;
    return (closestOn(tip, back, p) - p).norm() <= reach;
  });
}

std::optional<InstrumentTouch> InstrumentGeoms::touch(const mjModel* m, const mjData* d,
                                                      const std::vector<Eigen::Vector3d>& points,
                                                      double reach,
                                                      const std::array<bool, 2>& holding,
                                                      const Eigen::Isometry3d& needle) const {
  const std::vector<Eigen::Vector3d> thread = sampled(points, kSwageM, kSampleM);
  const std::array<bool, 2> exempt{holding[0] || jawsAtTheWire(d, 1, needle),
                                   holding[1] || jawsAtTheWire(d, 2, needle)};
  for (const Geom& g : geoms_) {
    if (g.jaw_arm > 0 && exempt[size_t(g.jaw_arm - 1)]) continue;
    for (const Eigen::Vector3d& p : thread) {
      const double dist = distanceToGeom(m, d, g.id, p);
      if (dist < reach) return InstrumentTouch{g.id, dist};
    }
  }
  return std::nullopt;
}

}  // namespace nr
