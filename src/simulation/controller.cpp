#include "simulation/controller.h"

#include <algorithm>

namespace nr {

bool TrajectoryController::advance(double t) {
  if (k_ + 1 >= tl_.samples.size() || tl_.samples[k_ + 1].t > t) return false;
  ++k_;
  return true;
}

void TrajectoryController::command(double t, ArmCommand out[2]) const {
  const TrajectorySample& s0 = tl_.samples[k_];
  const bool last = k_ + 1 >= tl_.samples.size();
  const TrajectorySample& s1 = last ? s0 : tl_.samples[k_ + 1];
  const double span = s1.t - s0.t;
  const bool moving = !last && span > 0;
  const double alpha = moving ? std::min(1.0, (t - s0.t) / span) : 0.0;
  for (int a = 0; a < 2; ++a) {
    out[a].q = s0.q[a] + alpha * (s1.q[a] - s0.q[a]);
    out[a].v = moving ? Joints((s1.q[a] - s0.q[a]) / span) : Joints::Zero();
    out[a].jaw = s0.jaw[a] + alpha * (s1.jaw[a] - s0.jaw[a]);
  }
}

void TrajectoryController::apply(const ArmCommand cmd[2], const mjModel* m, mjData* d) const {
  for (int number : kArmNumbers) {
    const ArmIndex& arm = scene_.arm(number);
    const ArmCommand& c = cmd[number - 1];
    for (size_t j = 0; j < 6; ++j) {
      d->ctrl[arm.pos_actuator[j]] = c.q[static_cast<int>(j)];
      d->ctrl[arm.vel_actuator[j]] = c.v[static_cast<int>(j)];
    }
    d->ctrl[arm.jaw_actuator[0]] = 0.5 * c.jaw;
    d->ctrl[arm.jaw_actuator[1]] = -0.5 * c.jaw;
  }
  mju_zero(d->qfrc_applied, m->nv);
  for (int a = 1; a <= 2; ++a) {
    const ArmIndex& arm = scene_.arm(a);
    for (int dof : arm.dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    for (int dof : arm.jaw_dof) d->qfrc_applied[dof] = d->qfrc_bias[dof];
  }
}

}  // namespace nr
