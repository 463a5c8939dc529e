#include "simulation/grasp_welds.h"

namespace nr {

void GraspWelds::releaseAll() {
  for (int a = 1; a <= 2; ++a) release(a);
}

void GraspWelds::release(int arm) { m_->eq_active[scene_.arm(arm).grasp_weld] = 0; }

bool GraspWelds::engage(int arm, const mjData* d, const Pose& needle_in_tip) {
  const ArmIndex& index = scene_.arm(arm);
  const int wrist = index.wrist_yaw_body, needle = scene_.needleBody();
  const Pose got = sitePose(d, index.tip_site).inverse() * bodyPose(d, needle);
  if (translationDistance(got, needle_in_tip) > kEngageM ||
      rotationDistance(got, needle_in_tip) > kEngageRad)
    return false;
  // relpose = the needle (body2) in the wrist's (body1) frame; anchor at the needle origin.
  mjtNum dif[3], pos[3], negq[4], quat[4];
  mju_sub3(dif, d->xpos + 3 * needle, d->xpos + 3 * wrist);
  mju_rotVecMatT(pos, dif, d->xmat + 9 * wrist);
  mju_negQuat(negq, d->xquat + 4 * wrist);
  mju_mulQuat(quat, negq, d->xquat + 4 * needle);
  mjtNum* data = m_->eq_data + mjNEQDATA * index.grasp_weld;
  mju_zero3(data);
  mju_copy3(data + 3, pos);
  mju_copy4(data + 6, quat);
  m_->eq_active[index.grasp_weld] = 1;
  return on(arm);
}

}  // namespace nr
