#include "world/scene_query.h"

namespace nr {

Pose sitePose(const mjData* d, int site) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
  p.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
  return p;
}

Pose bodyPose(const mjData* d, int body) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
  p.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  return p;
}

void writeSample(const SceneModel& scene, const WorldSample& c, double* qpos) {
  for (int a = 1; a <= 2; ++a) {
    const ArmIndex& arm = scene.arm(a);
    for (int j = 0; j < 6; ++j) qpos[arm.qpos[static_cast<size_t>(j)]] = c.q[a - 1][j];
    qpos[arm.jaw_qpos[0]] = 0.5 * c.jaw[a - 1];
    qpos[arm.jaw_qpos[1]] = -0.5 * c.jaw[a - 1];
  }
  const PoseData n = toPoseData(c.needle);
  double* q = qpos + scene.needleQpos();
  for (int i = 0; i < 3; ++i) q[i] = n.position[i];
  for (int i = 0; i < 4; ++i) q[3 + i] = n.orientation_wxyz[i];
}

SceneQuery::SceneQuery(std::shared_ptr<const SceneModel> scene)
    : scene_(std::move(scene)), data_(mj_makeData(scene_->planningModel())) {}

SceneQuery::~SceneQuery() { mj_deleteData(data_); }

void SceneQuery::set(const WorldSample& c) {
  writeSample(*scene_, c, data_->qpos);
  mj_kinematics(scene_->planningModel(), data_);
}

bool SceneQuery::inCollision(const WorldSample& c, std::vector<ContactPair>* why) {
  ++queries_;
  const AllowedContacts allowed = c.allowed();
  set(c);
  const mjModel* m = scene_->planningModel();
  mj_collision(m, data_);
  bool hit = false;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& k = data_->contact[i];
    const int jaw_arm = scene_->jawArmOfGeom(k.geom1) | scene_->jawArmOfGeom(k.geom2);
    const bool needle = scene_->isNeedleGeom(k.geom1) || scene_->isNeedleGeom(k.geom2);
    if (needle && jaw_arm != 0 && allowed.jaws_needle[jaw_arm - 1]) continue;
    hit = true;
    if (!why) return true;
    why->push_back(ContactPair{scene_->bodyName(m->geom_bodyid[k.geom1]),
                               scene_->bodyName(m->geom_bodyid[k.geom2]), k.dist});
  }
  return hit;
}

Pose SceneQuery::tipPose(int arm) const { return sitePose(data_, scene_->arm(arm).tip_site); }
Pose SceneQuery::needlePose() const { return bodyPose(data_, scene_->needleBody()); }

}  // namespace nr
