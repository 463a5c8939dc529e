#include "thread/suture_thread.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nr {

namespace {

// Gauss-Seidel sweeps a step: the steps are the executor's (0.5 ms), small enough that a few
// sweeps keep every segment at its length.
constexpr int kSweeps = 8;
// Of a point's velocity kept from one step to the next: the air and the tissue's wet surface
// damp a thread that light at once.
constexpr double kKeptVelocity = 0.9;
// A channel's path gains a point each time the tip has moved this far below the top.
constexpr double kChannelStep = 0.0005;
// The tail is going through a channel while it is below the top within this much of its path.
constexpr double kInChannelM = 0.001;

// The point where a step from a to b crosses the plane of height 0 (ha, hb their heights).
Eigen::Vector3d crossingOf(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ha,
                           double hb) {
  const double t = ha == hb ? 0 : ha / (ha - hb);
  return a + std::clamp(t, 0.0, 1.0) * (b - a);
}

double lengthOf(const std::vector<Eigen::Vector3d>& line) {
  double len = 0;
  for (size_t i = 1; i < line.size(); ++i) len += (line[i] - line[i - 1]).norm();
  return len;
}

}  // namespace

Eigen::Vector3d closestOn(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  return a + (dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0) * d;
}

std::vector<Eigen::Vector3d> resampledLine(const std::vector<Eigen::Vector3d>& line, int n) {
  if (line.empty()) return {};
  if (line.size() < 2) return std::vector<Eigen::Vector3d>(size_t(n) + 1, line.front());
  std::vector<double> at(line.size(), 0);
  for (size_t i = 1; i < line.size(); ++i) at[i] = at[i - 1] + (line[i] - line[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  size_t seg = 1;
  for (int k = 0; k <= n; ++k) {
    const double s = at.back() * k / n;
    while (seg + 1 < line.size() && at[seg] < s) ++seg;
    const double len = at[seg] - at[seg - 1];
    const double u = len > 0 ? (s - at[seg - 1]) / len : 0;
    out.push_back(line[seg - 1] + std::clamp(u, 0.0, 1.0) * (line[seg] - line[seg - 1]));
  }
  return out;
}

double ThreadChannel::length() const { return lengthOf(path); }

SutureThread::SutureThread(const ThreadSettings& s, const TissuePad& pad,
                           const Eigen::Vector3d& tail)
    : s_(s), pad_(pad), tail_(tail) {
  layOut(tail);
}

void SutureThread::layOut(const Eigen::Vector3d& tail) {
  const Eigen::Vector3d& n = pad_.normal;
  const Eigen::Vector3d foot = tail - (pad_.height(tail) - s_.radius_m) * n;
  // Towards and past the pad's centre: the most pad there is to lie on.
  Eigen::Vector3d away = pad_.top - foot;
  away -= away.dot(n) * n;
  away = away.norm() > 1e-9 ? away.normalized() : pad_.axes.col(0);
  const double rest = std::max(0.0, s_.length_m - (tail - foot).norm());
  Part p;
  p.length = s_.length_m;
  p.free_end = true;
  p.x = resampledLine({tail, foot, foot + rest * away}, std::max(1, s_.segments));
  p.px = p.x;
  p.a = p.x.front();
  p.b = p.x.back();
  parts_ = {p};
}

void SutureThread::tipAt(const Eigen::Vector3d& tip) {
  const double h = pad_.height(tip);
  const bool below = h < 0 && pad_.onTop(tip - h * pad_.normal);
  if (below && !tip_below_) {
    ThreadChannel c;
    const Eigen::Vector3d& from = have_tip_ ? last_tip_ : tip;
    c.path = {crossingOf(from, tip, pad_.height(from), h), tip};
    channels_.push_back(std::move(c));
  } else if (below && tip_below_) {
    std::vector<Eigen::Vector3d>& path = channels_.back().path;
    if ((tip - path.back()).norm() >= kChannelStep) path.push_back(tip);
  } else if (!below && tip_below_) {
    ThreadChannel& c = channels_.back();
    c.path.push_back(crossingOf(last_tip_, tip, pad_.height(last_tip_), h));
    c.complete = true;
  }
  tip_below_ = below;
  last_tip_ = tip;
  have_tip_ = true;
}

double SutureThread::arcAlong(int c, const Eigen::Vector3d& p) const {
  const std::vector<Eigen::Vector3d>& path = channels_[size_t(c)].path;
  double best = std::numeric_limits<double>::infinity(), arc = 0, at = 0;
  for (size_t j = 0; j + 1 < path.size(); ++j) {
    const Eigen::Vector3d q = closestOn(path[j], path[j + 1], p);
    const double d = (q - p).norm();
    if (d < best) best = d, arc = at + (q - path[j]).norm();
    at += (path[j + 1] - path[j]).norm();
  }
  return best <= kInChannelM ? arc : -1;
}

void SutureThread::followTail(const Eigen::Vector3d& tail) {
  // The newest channel, not yet passed through: the tail draws the thread into it from the
  // entry, and through it once out of the exit.
  const int c = static_cast<int>(channels_.size()) - 1;
  const bool below = pad_.height(tail) < 0;
  if (partial_ < 0) {
    if (c < 0 || !below || (!passages_.empty() && passages_.front() == c)) return;
    const double arc = arcAlong(c, tail);
    if (arc < 0) return;
    partial_ = c;
    partial_arc_ = 0;
  }
  const ThreadChannel& ch = channels_[size_t(partial_)];
  if (below) {
    const double arc = arcAlong(partial_, tail);
    if (arc >= 0) {
      parts_[0].length -= arc - partial_arc_;
      partial_arc_ = arc;
    }
    return;
  }
  if (2 * partial_arc_ > ch.length()) {  // out of the exit: through
    parts_[0].length -= ch.length() - partial_arc_;
    Part p;
    p.x = p.px = {tail, ch.exit()};
    parts_.insert(parts_.begin(), p);
    passages_.insert(passages_.begin(), partial_);
  } else {  // drawn back out of the entry
    parts_[0].length += partial_arc_;
  }
  partial_ = -1;
  partial_arc_ = 0;
}

void SutureThread::placeEnds(const Eigen::Vector3d& tail) {
  for (size_t i = 0; i < parts_.size(); ++i) {
    Part& p = parts_[i];
    if (i > 0)
      p.a = channels_[size_t(passages_[i - 1])].entry();
    else
      p.a = partial_ >= 0 ? channels_[size_t(partial_)].entry() : tail;
    p.b = i < passages_.size() ? channels_[size_t(passages_[i])].exit() : p.x.back();
  }
}

void SutureThread::drawThrough() {
  const size_t n = parts_.size();
  std::vector<double> straight(n);
  for (size_t i = 0; i < n; ++i)
    straight[i] = parts_[i].free_end ? kKnotTailM : (parts_[i].b - parts_[i].a).norm();
  double lacking = 0;
  for (size_t i = 0; i < n; ++i) {
    double need = straight[i] - parts_[i].length;
    for (size_t j = i + 1; j < n && need > 0; ++j) {
      const double spare = parts_[j].length - straight[j];
      if (spare <= 0) continue;
      const double t = std::min(need, spare);
      parts_[j].length -= t;
      parts_[i].length += t;
      need -= t;
    }
    lacking += std::max(0.0, need);
  }
  stretch_ = lacking / s_.length_m;
}

void SutureThread::step(double h, const Eigen::Vector3d& tail) {
  tail_ = tail;
  followTail(tail);
  placeEnds(tail);
  drawThrough();
  for (Part& p : parts_) relax(p, h);
}

void SutureThread::relax(Part& p, double h) const {
  // A taut part lies straight between its ends; a slack one drapes onto the pad.
  const double len = std::max(p.length, p.free_end ? 0.0 : (p.b - p.a).norm());
  // No part has more points than the whole thread, however far a stretched one reaches (a
  // dropped needle falling away).
  const double drawn = std::min(len, s_.length_m);
  const int n = std::max(1, static_cast<int>(std::lround(drawn * s_.segments / s_.length_m)));
  if (static_cast<int>(p.x.size()) != n + 1) {
    p.x = resampledLine(p.x, n);
    p.px = p.x;
  }
  const double rest = len / n;
  const Eigen::Vector3d g(0, 0, -9.81);
  for (size_t i = 1; i < p.x.size(); ++i) {
    const Eigen::Vector3d v = kKeptVelocity * (p.x[i] - p.px[i]);
    p.px[i] = p.x[i];
    p.x[i] += v + h * h * g;
  }
  p.x.front() = p.px.front() = p.a;
  if (!p.free_end) p.x.back() = p.b;
  const size_t last = p.x.size() - 1;
  auto weight = [&](size_t i) { return i == 0 || (i == last && !p.free_end) ? 0.0 : 1.0; };
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (size_t j = 0; j < last; ++j) {
      const size_t k = sweep % 2 ? last - 1 - j : j;
      const double wa = weight(k), wb = weight(k + 1);
      const Eigen::Vector3d d = p.x[k + 1] - p.x[k];
      const double dn = d.norm();
      if (wa + wb == 0 || dn < 1e-12) continue;
      const Eigen::Vector3d corr = (dn - rest) / (wa + wb) * d / dn;
      p.x[k] += wa * corr;
      p.x[k + 1] -= wb * corr;
    }
    for (size_t i = 1; i < last + (p.free_end ? 1 : 0); ++i) {
      const double ht = pad_.height(p.x[i]);
      if (ht < s_.radius_m && pad_.onTop(p.x[i] - ht * pad_.normal))
        p.x[i] += (s_.radius_m - ht) * pad_.normal;
    }
  }
}

double SutureThread::loopRatio() const {
  if (passages_.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const Part& loop = parts_[1];
  const double straight = (loop.b - loop.a).norm();
  return straight > 1e-9 ? loop.length / straight : std::numeric_limits<double>::quiet_NaN();
}

std::optional<ThreadReach> SutureThread::reach() const {
  if (passages_.empty() || partial_ >= 0) return std::nullopt;
  ThreadReach r{channels_[size_t(passages_.front())].exit(), parts_.front().length};
  for (size_t i = 1; i < parts_.size(); ++i) {
    const Part& p = parts_[i];
    r.length_m += std::max(0.0, p.length - (p.free_end ? kKnotTailM : (p.b - p.a).norm()));
  }
  return r;
}

double SutureThread::accounted() const {
  double sum = partial_arc_;
  for (const Part& p : parts_) sum += p.length;
  for (int c : passages_) sum += channels_[size_t(c)].length();
  return sum;
}

std::vector<Eigen::Vector3d> SutureThread::points() const {
  std::vector<Eigen::Vector3d> out;
  auto add = [&](const Eigen::Vector3d& p) {
    if (out.empty() || (p - out.back()).norm() > 1e-12) out.push_back(p);
  };
  if (partial_ >= 0) {
    // From the tail back along the channel to its entry.
    const std::vector<Eigen::Vector3d>& path = channels_[size_t(partial_)].path;
    add(tail_);
    double at = lengthOf(path);
    for (size_t j = path.size(); j-- > 0;) {
      if (j + 1 < path.size()) at -= (path[j + 1] - path[j]).norm();
      if (at <= partial_arc_) add(path[j]);
    }
  }
  for (size_t i = 0; i < parts_.size(); ++i) {
    for (const Eigen::Vector3d& p : parts_[i].x) add(p);
    if (i < passages_.size()) {
      const std::vector<Eigen::Vector3d>& path = channels_[size_t(passages_[i])].path;
      for (size_t j = path.size(); j-- > 0;) add(path[j]);
    }
  }
  return out;
}

std::vector<ThreadCrossing> SutureThread::crossings() const {
  // From the far end (the last point) towards the needle, where the thread's height changes sign:
  // going down is an entry, coming up an exit.
  const std::vector<Eigen::Vector3d> x = points();
  std::vector<ThreadCrossing> out;
  double arc = 0;
  for (size_t k = x.size() - 1; k > 0; --k) {
    const Eigen::Vector3d &a = x[k], &b = x[k - 1];
    const double ha = pad_.height(a), hb = pad_.height(b);
    const Eigen::Vector3d at = crossingOf(a, b, ha, hb);
    // Over the pad's edge the thread only hangs below its plane: no crossing of the pad.
    auto over = [&](const Eigen::Vector3d& p, double h) { return pad_.onTop(p - h * pad_.normal); };
    if ((ha < 0) != (hb < 0) && over(a, ha) && over(b, hb)) {
      ThreadCrossing c;
      c.point = at;
      c.entry = ha >= 0;
      c.arc = arc + (c.point - a).norm();
      out.push_back(c);
    }
    arc += (b - a).norm();
  }
  return out;
}

}  // namespace nr
