#include "world/motion_check.h"

#include <algorithm>
#include <cmath>

namespace nr {

double MotionBound::reach(const mjData* d, int joint, const std::vector<int>& geoms,
                          bool needle) const {
  const Eigen::Vector3d x0 = Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * joint);
  const Eigen::Vector3d u = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * joint);
  const mjModel* m = scene_.planningModel();
  double r = 0;
  auto add = [&](int g) {
    const Eigen::Vector3d v = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g) - x0;
    r = std::max(r, (v - v.dot(u) * u).norm() + m->geom_rbound[g]);
  };
  for (int g : geoms) add(g);
  if (needle)
    for (int g : scene_.needleGeoms()) add(g);
  return r;
}

double MotionBound::operator()(const mjData* d, const WorldSample& a, const WorldSample& b) const {
  const mjModel* m = scene_.planningModel();
  double worst = 0;
  for (int k = 0; k < 2; ++k) {
    const ArmIndex& arm = scene_.arm(k + 1);
    const bool needle = a.grasp[k] >= 0;
    double s = 0;  // path length bound of everything below the current joint
    const double djaw = 0.5 * std::abs(b.jaw[k] - a.jaw[k]);
    if (djaw > 0)
      for (int j = 0; j < 2; ++j)
        s = std::max(s, djaw * reach(d, arm.jaw_joint[static_cast<size_t>(j)],
                                     arm.jaw_carried_geoms[static_cast<size_t>(j)], false));
    for (int j = 5; j >= 0; --j) {
      const double dq = std::abs(b.q[k][j] - a.q[k][j]);
      if (dq == 0) continue;
      const size_t i = static_cast<size_t>(j);
      if (m->jnt_type[arm.joint[i]] == mjJNT_SLIDE)
        s += dq;
      else
        s += dq * (reach(d, arm.joint[i], arm.carried_geoms[i], needle) + s);
    }
    worst = std::max(worst, s);
  }
  return worst;
}

WorldSample between(const World& world, const WorldSample& a, const WorldSample& b, double f) {
  WorldSample s;
  s.needle = a.needle;
  const AllowedContacts ka = a.allowed(), kb = b.allowed();
  for (int k = 0; k < 2; ++k) {
    s.q[k] = a.q[k] + f * (b.q[k] - a.q[k]);
    s.jaw[k] = a.jaw[k] + f * (b.jaw[k] - a.jaw[k]);
    s.grasp[k] = a.grasp[k] == b.grasp[k] ? a.grasp[k] : -1;
    s.at_needle[k] = s.grasp[k] < 0 && ka.jaws_needle[k] && kb.jaws_needle[k];
  }
  const int h = s.holder();
  if (h != 0 && a.q[h - 1] != b.q[h - 1])
    s.needle = world.needleFromJoints(h, s.q[h - 1], s.grasp[h - 1]);
  return s;
}

namespace {

constexpr int kMaxDepth = 24;  // pieces shrink by at least half per level; far beyond need

// Lexicographic order of the joints and jaws: the end a step is taken from.
bool before(const WorldSample& x, const WorldSample& y) {
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 6; ++j)
      if (x.q[k][j] != y.q[k][j]) return x.q[k][j] < y.q[k][j];
    if (x.jaw[k] != y.jaw[k]) return x.jaw[k] < y.jaw[k];
  }
  return false;
}

bool checkInside(const World& world, const MotionBound& bound, const WorldSample& first,
                 const WorldSample& second, bool explain, int depth, MotionCheck* out) {
  const bool swap = before(second, first);
  const WorldSample& a = swap ? second : first;
  const WorldSample& b = swap ? first : second;
  SceneQuery& query = world.queries.local();
  query.set(a);
  const double travel = bound(query.data(), a, b);
  const double allowed = 0.5 * SceneModel::kPlanningClearance;
  if (travel <= allowed) return true;
  if (depth >= kMaxDepth) {
    out->ok = false;
    out->why.fault = Fault::kCollision;
    return false;
  }
  const int pieces = std::max(2, static_cast<int>(std::ceil(travel / allowed)));
  // The pieces' inner ends carry the step's inside flags; its outer ends are a and b.
  WorldSample prev = a;
  for (int i = 1; i <= pieces; ++i) {
    const WorldSample next = i == pieces ? b : between(world, a, b, double(i) / pieces);
    if (i < pieces) {
      const SampleCheck c = world.check(next, explain);
      if (!c.ok()) {
        out->ok = false;
        out->why = c;
        return false;
      }
    }
    if (!checkInside(world, bound, prev, next, explain, depth + 1, out)) return false;
    prev = next;
  }
  return true;
}

}  // namespace

MotionCheck checkStep(const World& world, const WorldSample& a, const WorldSample& b,
                      bool explain) {
  MotionCheck r;
  r.inside = true;
  const long q0 = world.queries.local().queries();
  checkInside(world, MotionBound(*world.scene), a, b, explain, 0, &r);
  r.queries = world.queries.local().queries() - q0;
  return r;
}

namespace {

MotionCheck checkSamples(const World& world, const std::vector<WorldSample>& samples,
                         bool explain) {
  MotionCheck r;
  const size_t n = samples.size();
  thread_local std::vector<char> done;
  done.assign(n, 0);
  for (size_t stride = std::max<size_t>(1, n / 2); n > 0; stride /= 2) {
    for (size_t i = 0; i < n; i += stride) {
      if (done[i]) continue;
      done[i] = 1;
      const SampleCheck c = world.check(samples[i], explain);
      if (!c.ok()) {
        r.ok = false;
        r.why = c;
        r.step = i;
        return r;
      }
    }
    if (stride == 1) break;
  }
  const MotionBound bound(*world.scene);
  for (size_t i = 0; i + 1 < n; ++i) {
    if (!checkInside(world, bound, samples[i], samples[i + 1], explain, 0, &r)) {
      r.step = i;
      r.inside = true;
      return r;
    }
  }
  return r;
}

}  // namespace

MotionCheck checkMotion(const World& world, const std::vector<WorldSample>& samples, bool explain) {
  const long q0 = world.queries.local().queries();
  MotionCheck r = checkSamples(world, samples, explain);
  r.queries = world.queries.local().queries() - q0;
  return r;
}

}  // namespace nr
