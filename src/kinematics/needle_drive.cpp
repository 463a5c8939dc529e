#include "kinematics/needle_drive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nr {

double arcLowestHeight(const Pose& needle, double r, const Eigen::Vector3d& p0,
                       const Eigen::Vector3d& n) {
  const double base = n.dot(needle.translation() - p0);
  const double alpha = n.dot(needle.linear().col(0)), beta = n.dot(needle.linear().col(1));
  double lowest = base + r * std::min(alpha, -alpha);  // the two ends, t = 0 and t = pi
  // The sinusoid's minimum, where it falls on the arc.
  double t = std::atan2(beta, alpha) + NeedleDrive::kPi;
  if (t >= 2 * NeedleDrive::kPi) t -= 2 * NeedleDrive::kPi;
  if (t <= NeedleDrive::kPi) lowest = std::min(lowest, base - r * std::hypot(alpha, beta));
  return lowest;
}

NeedleDrive::NeedleDrive(const StitchSpec& stitch, double radius, double psi_out,
                         const Pose& offset)
    : stitch_(stitch), r_(radius), psi_out_(psi_out) {
  if (!(stitch.normal.norm() > 1e-12)) throw std::invalid_argument("the normal has zero length");
  n_ = stitch.normal.normalized();
  const Eigen::Vector3d d = stitch.exit - stitch.entry;
  w_ = d.norm();
  if (!(w_ > 1e-9)) throw std::invalid_argument("entry and exit are the same point");
  if (!(w_ < 2 * r_)) throw std::invalid_argument("the bite is not shorter than the needle's span");
  u_ = d / w_;
  // The circle's plane holds u and the part of n across it, so that it passes exactly through
  // both points even when they are a hair off the surface plane.
  const Eigen::Vector3d up = n_ - n_.dot(u_) * u_;
  if (!(up.norm() > 1e-9)) throw std::invalid_argument("the bite runs along the normal");
  const Eigen::Vector3d m = up.normalized();
  const double h = std::sqrt(r_ * r_ - 0.25 * w_ * w_);
  c_ = 0.5 * (stitch.entry + stitch.exit) + h * m;
  a_ = u_.cross(m).normalized();
  const Eigen::Vector3d x0 = (c_ - stitch.entry) / r_;
  r0_.col(0) = x0;
  r0_.col(2) = a_;
  r0_.col(1) = a_.cross(x0);
  const Eigen::Vector3d ce = stitch.entry - c_, cx = stitch.exit - c_;
  beta_ = std::atan2(ce.cross(cx).dot(a_), ce.dot(cx));
  if (beta_ < 0) beta_ += 2 * kPi;
  // The pre-drive pose: back-rotate in quarter degrees until every point is lifted, then
  // bisect the last quarter.
  constexpr double kScan = kPi / 720;
  double lo = 0;
  for (double psi0 = kScan; psi0 <= kPi; psi0 += kScan) {
    if (lowestHeight(needleAt(-psi0)) >= kPreDriveLift) {
      double hi = psi0;
      for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        (lowestHeight(needleAt(-mid)) >= kPreDriveLift ? hi : lo) = mid;
      }
      psi_start_ = -hi;
      offset_ = offset;
      return;
    }
    lo = psi0;
  }
  throw std::invalid_argument("no back-rotation lifts the whole needle off the surface");
}

Pose NeedleDrive::needleAt(double psi) const {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(psi, a_).toRotationMatrix() * r0_;
  p.translation() = c_;
  return p * offset_;
}

Eigen::Vector3d NeedleDrive::tipAt(double psi) const {
  return needleAt(psi) * Eigen::Vector3d(-r_, 0, 0);
}

std::vector<double> NeedleDrive::samplePsis() const {
  std::vector<double> out{psi_start_};
  for (const auto& [from, to] : {std::make_pair(psi_start_, 0.0), std::make_pair(0.0, beta_),
                                 std::make_pair(beta_, psiEnd())}) {
    const int n = std::max(1, static_cast<int>(std::ceil((to - from) / kMaxStep - 1e-9)));
    for (int i = 1; i <= n; ++i) out.push_back(i == n ? to : from + (to - from) * i / n);
  }
  return out;
}

Pose NeedleDrive::pulledPose() const {
  Pose p = needleAt(psiPull());
  p.translation() += std::max(0.0, kPullLift - lowestHeight(p)) * n_;
  return p;
}

int NeedleDrive::pullSteps() const {
  return std::max(1, static_cast<int>(std::ceil((psiPull() - psiEnd()) / kMaxStep - 1e-9)));
}

double NeedleDrive::pullPsi(size_t i) const {
  const int n = pullSteps();
  return static_cast<int>(i) >= n ? psiPull() : psiEnd() + (psiPull() - psiEnd()) * i / n;
}

size_t NeedleDrive::pullIndex(double psi) const {
  const int n = pullSteps();
  const double f = (psi - psiEnd()) / (psiPull() - psiEnd());
  return static_cast<size_t>(std::clamp(static_cast<int>(std::lround(f * n)), 0, n));
}

std::vector<Pose> NeedleDrive::pullPoses(double psi_from, double psi_to) const {
  std::vector<Pose> all = pullPoses();
  const size_t a = pullIndex(psi_from), b = pullIndex(psi_to);
  const size_t end = b == static_cast<size_t>(pullSteps()) ? all.size() : b + 1;
  if (a >= end) return {};
  return std::vector<Pose>(all.begin() + static_cast<long>(a),
                           all.begin() + static_cast<long>(end));
}

std::vector<Pose> NeedleDrive::pullPoses(size_t* turns) const {
  std::vector<Pose> out;
  const int n = pullSteps();
  for (int i = 0; i <= n; ++i) out.push_back(needleAt(pullPsi(static_cast<size_t>(i))));
  if (turns) *turns = out.size();
  const Pose top = needleAt(psiPull()), lifted = pulledPose();
  const double lift = (lifted.translation() - top.translation()).norm();
  if (lift == 0) return out;
  const int m = std::max(1, static_cast<int>(std::ceil(lift / kMaxLiftStep - 1e-9)));
  for (int i = 1; i <= m; ++i) {
    Pose p = top;
    p.translation() += (lifted.translation() - top.translation()) * (static_cast<double>(i) / m);
    out.push_back(i == m ? lifted : p);
  }
  return out;
}

double NeedleDrive::offCircle(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d v = p - c_;
  const double z = v.dot(a_);
  return std::hypot((v - z * a_).norm() - r_, z);
}

bool NeedleDrive::onCircle(const Pose& needle, double tol_m, double tol_rad) const {
  const Pose on_track = needle * offset_.inverse();
  const Eigen::Vector3d z = on_track.linear().col(2);
  return (on_track.translation() - c_).norm() <= tol_m &&
         std::atan2(z.cross(a_).norm(), z.dot(a_)) <= tol_rad;
}

double NeedleDrive::lowestHeight(const Pose& needle) const {
  return arcLowestHeight(needle, r_, stitch_.entry, n_);
}

}  // namespace nr
