#include "grasps/grasp_capture.h"

#include <algorithm>
#include <cmath>

namespace nr {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d wireTangent(double arc) {
  return Eigen::Vector3d(-std::sin(arc), std::cos(arc), 0);
}

}  // namespace

Eigen::Vector3d wirePoint(double arc) {
  return kNeedleRadius * Eigen::Vector3d(std::cos(arc), std::sin(arc), 0);
}

double nearestArc(const Eigen::Vector3d& p) {
  const double a = std::atan2(p.y(), p.x());
  // Below the arc's chord: the nearer end (angles past -pi/2 are nearer the tip at pi).
  return a >= 0 ? a : a < -kPi / 2 ? kPi : 0.0;
}

namespace {

// The arc angle of the wire point at the jaws of `grasp`: nearest the tip's z axis.
double arcAtJaws(const Eigen::Isometry3d& grasp) {
  return nearestArc(grasp.inverse().translation());
}

}  // namespace

Eigen::Vector3d jawPoint(const Grasp& aimed) {
  return aimed.needle_in_tip * wirePoint(aimed.params.arc);
}

std::optional<Eigen::Isometry3d> capturedGrasp(const Grasp& aimed,
                                               const Eigen::Isometry3d& needle_in_tip,
                                               const CaptureWindow& window) {
  const Eigen::Vector3d jaw = jawPoint(aimed);
  const double arc = nearestArc(needle_in_tip.inverse() * jaw);
  const Eigen::Vector3d wire = needle_in_tip * wirePoint(arc);
  const Eigen::Vector3d tangent = needle_in_tip.linear() * wireTangent(arc);
  const Eigen::Vector3d aimed_dir = aimed.needle_in_tip.linear() * wireTangent(aimed.params.arc);
  const double angle = std::acos(std::clamp(tangent.dot(aimed_dir), -1.0, 1.0));
  if ((wire - jaw).norm() > window.reach_m || angle > window.angle_rad) return std::nullopt;
  Eigen::Isometry3d caught = Eigen::Isometry3d::Identity();
  caught.linear() = Eigen::Quaterniond::FromTwoVectors(tangent, aimed_dir).toRotationMatrix() *
                    needle_in_tip.linear();
  caught.translation() = jaw - caught.linear() * wirePoint(arc);
  return caught;
}

Eigen::Isometry3d offsetGrasp(const Eigen::Isometry3d& grasp, double slide_m, double roll_rad) {
  const double arc = arcAtJaws(grasp);
  // Sliding the needle by s along its wire turns it about its own axis by s / r; the jaws then
  // hold the point s / r further back on the arc, kept on the needle.
  const double turn = std::clamp(slide_m / kNeedleRadius, arc - kPi, arc);
  Eigen::Isometry3d slid = grasp * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ());
  const double held = arc - turn;
  const Eigen::Vector3d at = slid * wirePoint(held);
  const Eigen::Vector3d axis = (slid.linear() * wireTangent(held)).normalized();
  Eigen::Isometry3d roll = Eigen::Isometry3d::Identity();
  roll.linear() = Eigen::AngleAxisd(roll_rad, axis).toRotationMatrix();
  roll.translation() = at - roll.linear() * at;  // about the axis through the jaw point
  return roll * slid;
}

NeedlePointErrors needlePointErrors(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  auto at = [&](double arc) { return (a * wirePoint(arc) - b * wirePoint(arc)).norm(); };
  return {at(kPi), at(0.5 * kPi), at(0)};
}

GraspDifference graspDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  GraspDifference d;
  const double arc_a = arcAtJaws(a), arc_b = arcAtJaws(b);
  d.slide_m = kNeedleRadius * std::abs(arc_a - arc_b);
  const Eigen::Vector3d na = a.linear().col(2), nb = b.linear().col(2);
  d.roll_rad = std::acos(std::clamp(na.dot(nb), -1.0, 1.0));
  d.sector = GraspSet::sectorOf(arc_b);
  return d;
}

}  // namespace nr
