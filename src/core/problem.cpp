#include "core/problem.h"

namespace nr {

std::vector<ThrowGoal> throwsAlong(const SutureGoal::Wound& wound, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d line = wound.to - wound.from;
  const Eigen::Vector3d d = line.normalized(), side = normal.normalized().cross(d);
  std::vector<ThrowGoal> out;
  for (int i = 0; i < wound.throws; ++i) {
    const double f = wound.throws > 1 ? static_cast<double>(i) / (wound.throws - 1) : 0.0;
    const Eigen::Vector3d m = wound.from + f * line;
    ThrowGoal t;
    t.spec.entry = m + 0.5 * wound.bite * side;
    t.spec.exit = m - 0.5 * wound.bite * side;
    t.spec.normal = normal;
    out.push_back(t);
  }
  return out;
}

}  // namespace nr
