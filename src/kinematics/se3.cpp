#include "kinematics/se3.h"

#include <algorithm>
#include <cmath>

namespace nr {

Pose toPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& q) {
  Pose pose = Pose::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = position;
  return pose;
}

Eigen::Quaterniond quatFromWxyz(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized();
}

Pose toPose(const PoseData& p) { return toPose(p.position, quatFromWxyz(p.orientation_wxyz)); }

PoseData toPoseData(const Pose& pose) {
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  // One sign for the same rotation makes files and plans comparable.
  if (q.w() < 0) q.coeffs() *= -1;
  PoseData p;
  p.position = pose.translation();
  p.orientation_wxyz = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  return p;
}

double translationDistance(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

double rotationDistance(const Pose& a, const Pose& b) {
  // atan2 of the relative quaternion stays accurate for tiny angles, where acos does not.
  const Eigen::Quaterniond rel(Eigen::Quaterniond(a.linear()).normalized().conjugate() *
                               Eigen::Quaterniond(b.linear()).normalized());
  return 2.0 * std::atan2(rel.vec().norm(), std::abs(rel.w()));
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
  Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  const Eigen::Quaterniond q = qa.normalized().slerp(t, qb.normalized());
  return toPose((1.0 - t) * a.translation() + t * b.translation(), q);
}

}  // namespace nr
