#include "motion/motion_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace nr {

PathLength PathLength::minus(const PathLength& o) const {
  PathLength d;
  for (int k = 0; k < 2; ++k) {
    d.joint[k] = (joint[k] - o.joint[k]).cwiseMax(0.0);
    d.jaw[k] = std::max(0.0, jaw[k] - o.jaw[k]);
  }
  return d;
}

void PathLength::add(const WorldSample& from, const WorldSample& to, double fraction) {
  for (int k = 0; k < 2; ++k) {
    joint[k] += fraction * (to.q[k] - from.q[k]).cwiseAbs();
    // Each of the two jaws turns by half the jaw angle's change.
    jaw[k] += fraction * 0.5 * std::abs(to.jaw[k] - from.jaw[k]);
  }
}

double MotionBound::reachOf(const mjData* d, int joint, const std::vector<int>& geoms,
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

Reach MotionBound::reach(const mjData* d, const WorldSample& at) const {
  const std::vector<CollisionPart>& all = scene_.collisionParts();
  Reach r;
  r.parts.resize(all.size());
  const int holder = at.holder();
  for (size_t i = 0; i < all.size(); ++i) {
    const CollisionPart& cb = all[i];
    Reach::Part& out = r.parts[i];
    if (cb.arm == -1) {
      if (holder == 0) continue;
      out.arm = holder;  // welded to the holder's wrist: carried by all six of its joints
      out.joints = 0x3f;
    } else if (cb.arm == 0) {
      continue;
    } else {
      out.arm = cb.arm;
      for (int j = 0; j < 6; ++j)
        if (cb.carried_by[j]) out.joints |= 1u << j;
      out.jaw = cb.jaw;
    }
    const ArmIndex& arm = scene_.arm(out.arm);
    // A body of one geom by that geom; the needle (and jaws: box and its capsule) by their
    // bounding sphere, one distance per joint instead of one per geom.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
    if (cb.geoms.size() > 1) {
      const Eigen::Matrix3d rot =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * cb.body);
      centre = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * cb.body) + rot * cb.sphere_centre;
      radius = cb.sphere_radius;
    }
    auto reachFrom = [&](int joint) {
      if (cb.geoms.size() == 1) return reachOf(d, joint, cb.geoms, false);
      const Eigen::Vector3d x0 = Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * joint);
      const Eigen::Vector3d u = Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * joint);
      const Eigen::Vector3d v = centre - x0;
      return (v - v.dot(u) * u).norm() + radius;
    };
    for (size_t j = 0; j < 6; ++j)
      if (out.joints & (1u << j)) out.r[j] = reachFrom(arm.joint[j]);
    if (out.jaw >= 0) out.r[6] = reachFrom(arm.jaw_joint[static_cast<size_t>(out.jaw)]);
  }
  return r;
}

double MotionBound::travel(const Reach::Part& body, int shared, const PathLength& l) const {
  if (body.arm == 0) return 0;
  const ArmIndex& arm = scene_.arm(body.arm);
  const mjModel* m = scene_.planningModel();
  double s = body.jaw >= 0 ? l.jawOf(body.arm) * body.r[6] : 0;  // path length bound below joint j
  for (int j = 5; j >= shared; --j) {
    if (!(body.joints & (1u << j))) continue;
    const double dq = l.jointsOf(body.arm)[j];
    if (dq == 0) continue;
    if (m->jnt_type[arm.joint[static_cast<size_t>(j)]] == mjJNT_SLIDE)
      s += dq;
    else
      s += dq * (body.r[j] + s);
  }
  return s;
}

double MotionBound::travel(const Reach& r, int part, const PathLength& l) const {
  return travel(r.parts[static_cast<size_t>(part)], 0, l);
}

double MotionBound::approach(const Reach& r, int a, int b, const PathLength& l) const {
  const Reach::Part& A = r.parts[static_cast<size_t>(a)];
  const Reach::Part& B = r.parts[static_cast<size_t>(b)];
  // The outer joints that carry both move them as one.
  int shared = 0;
  if (A.arm != 0 && A.arm == B.arm)
    while (shared < 6 && (A.joints & B.joints & (1u << shared))) ++shared;
  return travel(A, shared, l) + travel(B, shared, l);
}

double MotionBound::operator()(const mjData* d, const WorldSample& a, const WorldSample& b) const {
  PathLength l;
  l.add(a, b);
  const Reach r = reach(d, a);
  double most = 0;
  for (const Reach::Part& body : r.parts) most = std::max(most, travel(body, 0, l));
  return most;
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
  if (h != 0 && a.joints(h) != b.joints(h))
    s.needle = world.needleFromJoints(h, s.joints(h), s.graspOf(h));
  if (a.drive && a.drive == b.drive) {
    s.drive = a.drive;
    s.drive_step = true;
    s.lifting = a.lifting && b.lifting;
  }
  return s;
}

namespace {

constexpr double kClearance = SceneModel::kPlanningClearance;
constexpr int kMaxDepth = 30;  // halving a step this often leaves pieces far below any need

bool sameContacts(const WorldSample& x, const WorldSample& y) {
  const AllowedContacts a = x.allowed(), b = y.allowed();
  return a.jaws_needle[0] == b.jaws_needle[0] && a.jaws_needle[1] == b.jaws_needle[1];
}

bool sameRun(const WorldSample& x, const WorldSample& y) {
  return sameContacts(x, y) && x.grasp[0] == y.grasp[0] && x.grasp[1] == y.grasp[1];
}

// Lexicographic order of the joints and jaws: the end a step is taken from.
bool before(const WorldSample& x, const WorldSample& y) {
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 6; ++j)
      if (x.q[k][j] != y.q[k][j]) return x.q[k][j] < y.q[k][j];
    if (x.jaw[k] != y.jaw[k]) return x.jaw[k] < y.jaw[k];
  }
  return false;
}

// The checks of one motion, sharing the query, the bound and where a fault was found.
class Walk {
 public:
  Walk(const World& world, SceneQuery& query, bool explain)
      : world_(world),
        query_(query),
        bound_(*world.scene),
        explain_(explain),
        n_(world.scene->collisionParts().size()) {}

  // Queries s (valid with at least `required`): the body distances, or false with the fault.
  bool query(const WorldSample& s, double required, PartDistances* distances) {
    const SampleCheck c = world_.check(query_, s, explain_, required, true, &implied_);
    if (!c.ok()) {
      out.ok = false;
      out.why = c;
      return false;
    }
    partDistances(query_, distances);
    return true;
  }

  // The body pairs that must keep apart where these contacts are allowed. (An arm at home is
  // not asked against static geoms, being further than the query margin from them: their
  // distance stands at the margin, and the pair still has to keep it once the arm moves.)
  const std::vector<std::pair<int, int>>& pairsFor(const WorldSample& s) const {
    const unsigned v =
        SceneQuery::variantOf(s) & (SceneModel::kJaws1Allowed | SceneModel::kJaws2Allowed);
    return world_.scene->askedPairs(v);
  }

  // Every pair's approach along `path` within what it has: the distance at the start less
  // the clearance (one end known), or the two ends' distances less the clearance (both known:
  // in between, the pair is then at least half the clearance apart).
  bool within(const std::vector<std::pair<int, int>>& pairs, const Reach& reach,
              const PathLength& path, const PartDistances& at_start,
              const PartDistances* at_end) const {
    // Each part's own travel once; pairs of parts on different arms (or static) just add them.
    travel_.resize(n_);
    for (size_t p = 0; p < n_; ++p) travel_[p] = bound_.travel(reach, static_cast<int>(p), path);
    for (const auto& [a, b] : pairs) {
      const size_t ia = static_cast<size_t>(a), ib = static_cast<size_t>(b);
      if (travel_[ia] == 0 && travel_[ib] == 0) continue;
      const bool one_arm = reach.parts[ia].arm != 0 && reach.parts[ia].arm == reach.parts[ib].arm;
      const double approach =
          one_arm ? bound_.approach(reach, a, b, path) : travel_[ia] + travel_[ib];
      const size_t ab = static_cast<size_t>(a) * n_ + static_cast<size_t>(b);
      const double budget = at_start[ab] + (at_end ? (*at_end)[ab] : 0.0) - kClearance;
      if (approach > budget) return false;
    }
    return true;
  }

  // The inside of the step first-second, whose ends' body distances are valid for the pairs
  // its inside may not touch: true when every configuration in it keeps half the clearance.
  bool inside(const WorldSample& first, const WorldSample& second, const PartDistances& d_first,
              const PartDistances& d_second, int depth = 0) {
    const bool swap = before(second, first);
    const WorldSample& a = swap ? second : first;
    const WorldSample& b = swap ? first : second;
    const PartDistances& da = swap ? d_second : d_first;
    const PartDistances& db = swap ? d_first : d_second;
    const WorldSample m = between(world_, a, b, 0.5);  // the inside's flags
    WorldSample a_inside = a;
    for (int k = 0; k < 2; ++k) a_inside.grasp[k] = m.grasp[k];
    query_.set(a);
    const Reach reach = bound_.reach(query_.data(), a_inside);
    PathLength path;
    path.add(a, b);
    if (within(pairsFor(m), reach, path, da, &db)) return true;
    if (depth >= kMaxDepth) {
      out.ok = false;
      out.why.fault = Fault::kCollision;
      out.why.required = 0.5 * kClearance;
      return false;
    }
    PartDistances dm;
    return query(m, 0.5 * kClearance, &dm) && inside(a, m, da, dm, depth + 1) &&
           inside(m, b, dm, db, depth + 1);
  }

  // The inside of the step a-b where the contacts allowed change: its inside may touch only
  // what both ends may, so the ends' own distances do not cover it; ask them again as the
  // inside sees them (their configurations with the inside's grasp and contact flags).
  bool insideWhereContactsChange(const WorldSample& a, const WorldSample& b) {
    const WorldSample flags = between(world_, a, b, 0.5);
    WorldSample ia = a, ib = b;
    for (WorldSample* e : {&ia, &ib})
      for (int k = 0; k < 2; ++k) {
        e->grasp[k] = flags.grasp[k];
        e->at_needle[k] = flags.at_needle[k];
      }
    PartDistances da, db;
    return query(ia, 0.5 * kClearance, &da) && query(ib, 0.5 * kClearance, &db) &&
           inside(ia, ib, da, db);
  }

  bool motion(const std::vector<WorldSample>& s, bool probe_middle = true) {
    const size_t n = s.size();
    if (n == 0) return true;
    prefix_.resize(n);
    prefix_[0] = PathLength();
    for (size_t j = 1; j < n; ++j) {
      prefix_[j] = prefix_[j - 1];
      prefix_[j].add(s[j - 1], s[j]);
    }
    PartDistances di, dn;
    if (probe_middle && n > 2 && !query(s[n / 2], kClearance, &di)) return fail(n / 2, false);
    if (!query(s[0], kClearance, &di)) return fail(0, false);
    size_t i = 0;
    bool at_anchor = true;  // the query's data holds the anchor's kinematics
    while (i + 1 < n) {
      // Conservative advancement from the anchor i while its contacts and holders hold.
      if (!at_anchor) query_.set(s[i]);
      const Reach reach = bound_.reach(query_.data(), s[i]);
      const std::vector<std::pair<int, int>>& pairs = pairsFor(s[i]);
      // The run from the anchor; path lengths from it are differences of the prefix sums.
      size_t end = i;
      while (end + 1 < n && sameRun(s[end + 1], s[i])) ++end;
      auto from = [&](size_t j) { return prefix_[j].minus(prefix_[i]); };
      // The budget only shrinks along the run: the last sample within it by galloping, then
      // halving (a few budget evaluations per anchor, not one per sample).
      auto fits = [&](size_t j) { return within(pairs, reach, from(j), di, nullptr); };
      size_t good = i, bad = end + 1;
      for (size_t stride = 1; good + stride <= end; stride *= 2) {
        if (!fits(good + stride)) {
          bad = good + stride;
          break;
        }
        good += stride;
      }
      while (bad - good > 1) {
        const size_t mid = good + (bad - good) / 2;
        (fits(mid) ? good : bad) = mid;
      }
      // Samples i+1 .. good are clear of everything without a query; the other rules are cheap
      // and asked as always.
      for (size_t j = i + 1; j <= good; ++j) {
        const SampleCheck rules =
            world_.checkRules(s[j], SceneModel::kPlanningClearance, &implied_);
        if (!rules.ok()) {
          out.ok = false;
          out.why = rules;
          return fail(j, false);
        }
      }
      const size_t k = good;
      const PathLength path = from(k);
      if (k + 1 >= n) return true;
      const size_t next = k + 1;
      if (!query(s[next], kClearance, &dn)) return fail(next, false);
      at_anchor = true;
      if (!sameContacts(s[k], s[next])) {
        at_anchor = false;
        if (!insideWhereContactsChange(s[k], s[next])) return fail(k, true);
      } else {
        // From both ends: the anchor's reach covers the step too (what the holders carry only
        // shrinks inside it).
        PathLength to_next = path;
        to_next.add(s[k], s[next]);
        if (!within(pairs, reach, to_next, di, &dn)) {
          // Sample k keeps at least what the anchor had less what the pair can have closed.
          PartDistances dk = di;
          for (const auto& [a, b] : pairs) {
            const size_t ab = static_cast<size_t>(a) * n_ + static_cast<size_t>(b);
            dk[ab] -= bound_.approach(reach, a, b, path);
          }
          at_anchor = false;
          if (!inside(s[k], s[next], dk, dn)) return fail(k, true);
        }
      }
      i = next;
      di.swap(dn);
    }
    return true;
  }

  // The stretch next to an end that may lie inside the clearance (motion_check.h).
  bool endStretch(const std::vector<WorldSample>& s, bool from_last, size_t* clear) {
    const size_t n = s.size();
    size_t j = from_last ? n - 1 : 0;
    PartDistances dj, dn;
    if (!query(s[j], 0.0, &dj)) return fail(j, false);
    // The pairs inside the clearance at the end: the only ones that may stay inside.
    std::vector<char> near(n_ * n_, 0);
    bool any = false;
    for (const auto& [a, b] : pairsFor(s[j])) {
      const size_t ab = static_cast<size_t>(a) * n_ + static_cast<size_t>(b);
      if (dj[ab] < kClearance) {
        near[ab] = near[static_cast<size_t>(b) * n_ + static_cast<size_t>(a)] = 1;
        any = true;
      }
    }
    // The needle inside the tissue pad's clearance at the end may stay there as the pairs may.
    double height = padHeight(s[j]);
    const bool near_pad = height < kClearance;
    any = any || near_pad;
    for (int k = 0; any && k < kEndStretchSamples; ++k) {
      if (from_last ? j == 0 : j + 1 >= n) break;
      const size_t next = from_last ? j - 1 : j + 1;
      if (!sameRun(s[j], s[next])) return stayed(s[j], j);
      if (!query(s[next], 0.0, &dn)) return fail(next, false);
      const double next_height = padHeight(s[next]);
      any = next_height < kClearance;
      if (any && (!near_pad || next_height < height)) return stayed(s[next], next);
      height = next_height;
      for (const auto& [a, b] : pairsFor(s[next])) {
        const size_t ab = static_cast<size_t>(a) * n_ + static_cast<size_t>(b);
        if (dn[ab] >= kClearance) continue;
        if (!near[ab] || dn[ab] < dj[ab]) return stayed(s[next], next);
        any = true;
      }
      if (!stretchStep(s[j], s[next], dj, dn, near, 0)) return fail(j, true);
      j = next;
      dj.swap(dn);
    }
    if (any) return stayed(s[j], j);
    *clear = j;
    return true;
  }

  MotionCheck out;

 private:
  // How far the needle is above the tissue pad's plane where that rule applies (World): outside
  // a drive, in a scene with a pad; elsewhere as far as can be.
  double padHeight(const WorldSample& x) const {
    const std::optional<TissuePad>& pad = world_.scene->tissuePad();
    if (!pad || x.drive) return std::numeric_limits<double>::infinity();
    return pad->needleHeight(x.needle);
  }

  // A sample of an end's stretch that is inside the clearance where it may not be (a pair
  // that was not inside at the end, one that comes closer, or the stretch is over).
  bool stayed(const WorldSample& x, size_t at) {
    out.ok = false;
    out.why = world_.check(query_, x, explain_);
    if (out.why.ok()) out.why.fault = Fault::kCollision;  // inside, though above the floor
    return fail(at, false);
  }

  // The inside of a step of an end's stretch: the pairs inside the clearance at the end may not
  // touch (a bound with zero clearance), the others keep half the clearance as anywhere.
  bool stretchStep(const WorldSample& a, const WorldSample& b, const PartDistances& da,
                   const PartDistances& db, const std::vector<char>& near, int depth) {
    constexpr int kStretchDepth = 8;
    query_.set(a);
    const Reach reach = bound_.reach(query_.data(), a);
    PathLength path;
    path.add(a, b);
    bool clear = true;
    for (const auto& [x, y] : pairsFor(a)) {
      const size_t ab = static_cast<size_t>(x) * n_ + static_cast<size_t>(y);
      const double keep = near[ab] ? 0.0 : kClearance;
      if (bound_.approach(reach, x, y, path) >= da[ab] + db[ab] - keep) {
        clear = false;
        break;
      }
    }
    if (clear) return true;
    if (depth >= kStretchDepth) {
      out.ok = false;
      out.why.fault = Fault::kCollision;
      out.why.required = 0;
      return false;
    }
    const WorldSample m = between(world_, a, b, 0.5);
    PartDistances dm;
    if (!query(m, 0.0, &dm)) return false;
    for (const auto& [x, y] : pairsFor(m)) {
      const size_t ab = static_cast<size_t>(x) * n_ + static_cast<size_t>(y);
      if (near[ab] ? dm[ab] < da[ab] : dm[ab] < 0.5 * kClearance) {
        out.ok = false;
        out.why = world_.check(query_, m, explain_, 0.5 * kClearance);
        if (out.why.ok()) out.why.fault = Fault::kCollision;
        return false;
      }
    }
    return stretchStep(a, m, da, dm, near, depth + 1) && stretchStep(m, b, dm, db, near, depth + 1);
  }

  bool fail(size_t step, bool in) {
    out.step = step;
    out.inside = in;
    return false;
  }
  const World& world_;
  SceneQuery& query_;
  const MotionBound bound_;
  bool explain_;
  size_t n_;
  std::vector<PathLength> prefix_;  // path lengths from the first sample
  ImpliedNeedles implied_;
  mutable std::vector<double> travel_;
};

}  // namespace

void partDistances(const SceneQuery& query, PartDistances* out) {
  const size_t n = query.scene().collisionParts().size();
  PartDistances& d = *out;
  d.resize(n * n);
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      d[a * n + b] = query.partDistance(static_cast<int>(a), static_cast<int>(b));
}

MotionCheck checkMotion(const World& world, SceneQuery& query,
                        const std::vector<WorldSample>& samples, bool explain, MotionEnds ends,
                        bool probe_middle) {
  const long q0 = query.queries();
  Walk walk(world, query, explain);
  const size_t n = samples.size();
  if ((!ends.first && !ends.last) || n == 0) {
    walk.motion(samples, probe_middle);
  } else {
    // The stretches next to the ends first; the rest, from the first sample past each that
    // keeps the full clearance, as any motion.
    size_t lo = 0, hi = n - 1;
    const bool stretches = (!ends.first || walk.endStretch(samples, false, &lo)) &&
                           (!ends.last || walk.endStretch(samples, true, &hi));
    if (stretches && lo < hi) {
      const std::vector<WorldSample> rest(samples.begin() + static_cast<long>(lo),
                                          samples.begin() + static_cast<long>(hi) + 1);
      if (!walk.motion(rest, probe_middle)) walk.out.step += lo;
    }
  }
  walk.out.queries = query.queries() - q0;
  return walk.out;
}

MotionCheck checkEndStretch(const World& world, SceneQuery& query,
                            const std::vector<WorldSample>& samples, bool from_last, size_t* clear,
                            bool explain) {
  const long q0 = query.queries();
  Walk walk(world, query, explain);
  if (!samples.empty()) walk.endStretch(samples, from_last, clear);
  walk.out.queries = query.queries() - q0;
  return walk.out;
}

MotionCheck checkStep(const World& world, SceneQuery& query, const WorldSample& a,
                      const WorldSample& b, const PartDistances& at_a, const PartDistances& at_b,
                      bool explain) {
  const long q0 = query.queries();
  Walk walk(world, query, explain);
  walk.out.inside = true;
  if (sameContacts(a, b))
    walk.inside(a, b, at_a, at_b);
  else
    walk.insideWhereContactsChange(a, b);
  walk.out.queries = query.queries() - q0;
  return walk.out;
}

}  // namespace nr
