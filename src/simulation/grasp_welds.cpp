#include "simulation/grasp_welds.h"

namespace nr {

void GraspWelds::releaseAll() {
  for (int a = 1; a <= 2; ++a) release(a);
  releaseTissue();
}

void GraspWelds::release(int arm) {
  m_->eq_active[scene_.arm(arm).grasp_weld] = 0;
  held_(arm).reset();
  pending_(arm).reset();
}

void GraspWelds::settle(const mjData* d) {
  for (int arm : kArmNumbers) {
    if (!on(arm) || !pending_(arm) || on(otherArm(arm))) continue;
    weld(arm, d, *pending_(arm));
    pending_(arm).reset();
    settled_at_ = d->time;
  }
}

bool GraspWelds::engage(int arm, const mjData* d, const Pose& needle_in_tip) {
  const ArmIndex& index = scene_.arm(arm);
  const Pose got = sitePose(d, index.tip_site).inverse() * bodyPose(d, scene_.needleBody());
  if (translationDistance(got, needle_in_tip) > kEngageM ||
      rotationDistance(got, needle_in_tip) > kEngageRad)
    return false;
  weldHere(index.grasp_weld, index.wrist_yaw_body, d);
  held_(arm).reset();
  return on(arm);
}

void GraspWelds::weldHere(int eq, int body1, const mjData* d) {
  // relpose = the needle (body2) in body1's frame; anchor at the needle origin.
  const int needle = scene_.needleBody();
  mjtNum dif[3], pos[3], negq[4], quat[4];
  mju_sub3(dif, d->xpos + 3 * needle, d->xpos + 3 * body1);
  mju_rotVecMatT(pos, dif, d->xmat + 9 * body1);
  mju_negQuat(negq, d->xquat + 4 * body1);
  mju_mulQuat(quat, negq, d->xquat + 4 * needle);
  mjtNum* data = m_->eq_data + mjNEQDATA * eq;
  mju_zero3(data);
  mju_copy3(data + 3, pos);
  mju_copy4(data + 6, quat);
  m_->eq_active[eq] = 1;
}

bool GraspWelds::holdInTissue(const mjData* d) {
  const std::optional<TissuePad>& pad = scene_.tissuePad();
  if (!pad || pad->hold_weld < 0) return false;
  if (!m_->eq_active[pad->hold_weld]) weldHere(pad->hold_weld, pad->body, d);
  return true;
}

void GraspWelds::releaseTissue() {
  const std::optional<TissuePad>& pad = scene_.tissuePad();
  if (pad && pad->hold_weld >= 0) m_->eq_active[pad->hold_weld] = 0;
}

bool GraspWelds::tissueHolds() const {
  const std::optional<TissuePad>& pad = scene_.tissuePad();
  return pad && pad->hold_weld >= 0 && m_->eq_active[pad->hold_weld] != 0;
}

void GraspWelds::hold(int arm, const mjData* d, const Pose& needle_in_tip) {
  const Pose now =
      sitePose(d, scene_.arm(arm).tip_site).inverse() * bodyPose(d, scene_.needleBody());
  if (on(otherArm(arm))) {
    weld(arm, d, now);
    held_(arm) = now;
    pending_(arm) = needle_in_tip;
    return;
  }
  weld(arm, d, needle_in_tip);
  held_(arm) = needle_in_tip;
  settled_at_ = d->time;
}

void GraspWelds::weld(int arm, const mjData* d, const Pose& needle_in_tip) {
  const ArmIndex& index = scene_.arm(arm);
  // relpose = the needle (body2) in the wrist's (body1) frame; anchor at the needle origin.
  const Pose wrist = bodyPose(d, index.wrist_yaw_body);
  const Pose in_wrist = wrist.inverse() * sitePose(d, index.tip_site) * needle_in_tip;
  const Eigen::Quaterniond q(in_wrist.linear());
  mjtNum* data = m_->eq_data + mjNEQDATA * index.grasp_weld;
  mju_zero3(data);
  for (int i = 0; i < 3; ++i) data[3 + i] = in_wrist.translation()[i];
  data[6] = q.w();
  data[7] = q.x();
  data[8] = q.y();
  data[9] = q.z();
  m_->eq_active[index.grasp_weld] = 1;
  if (held_(arm)) held_(arm) = needle_in_tip;
}

}  // namespace nr
