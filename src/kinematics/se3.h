// Owns the small SE(3) helpers every other part shares: pose <-> (position, wxyz quaternion),
// pose distances in metres and radians, and geodesic interpolation.
#pragma once

#include <Eigen/Geometry>

namespace nr {

using Pose = Eigen::Isometry3d;

// Files and messages speak degrees where people read them; the code computes in radians.
inline constexpr double kRadToDeg = 57.295779513082320876;
inline constexpr double kDegToRad = 0.017453292519943295769;

// A pose as it appears in files and in MuJoCo's qpos: position and unit quaternion [w x y z].
struct PoseData {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d orientation_wxyz = Eigen::Vector4d(1, 0, 0, 0);
};

Pose toPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& q);
Pose toPose(const PoseData& p);
PoseData toPoseData(const Pose& pose);
Eigen::Quaterniond quatFromWxyz(const Eigen::Vector4d& wxyz);

double translationDistance(const Pose& a, const Pose& b);
// Rotation angle between the two orientations, in [0, pi].
double rotationDistance(const Pose& a, const Pose& b);
// Straight line in position, slerp in orientation.
Pose interpolate(const Pose& a, const Pose& b, double t);

}  // namespace nr
