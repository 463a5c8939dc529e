#include "world/scene_model.h"

#include <cstdio>
#include <fstream>
#include <mutex>

#include "core/input_error.h"
#include "world/scene_query.h"

namespace nr {
namespace {

int require(const mjModel* m, const std::string& file, mjtObj type, const std::string& name,
            const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw InputError(file, name, std::string("the scene has no ") + what + " of that name");
  return id;
}

// MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working directory; send
// warnings to stderr instead.
void warnToStderr(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

}  // namespace

SceneModel::~SceneModel() {
  if (model_) mj_deleteModel(model_);
  if (planning_model_) mj_deleteModel(planning_model_);
}

std::shared_ptr<const SceneModel> SceneModel::load(const std::string& path) {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = warnToStderr; });
  if (!std::ifstream(path).good()) throw InputError(path, "", "scene file not found or unreadable");
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw InputError(path, "", std::string("scene does not compile: ") + error);
  std::shared_ptr<SceneModel> s(new SceneModel());
  s->model_ = m;
  s->path_ = path;
  s->planning_model_ = mj_copyModel(nullptr, m);
  for (int g = 0; g < m->ngeom; ++g) s->planning_model_->geom_margin[g] = kPlanningClearance;

  for (int a = 1; a <= 2; ++a) {
    ArmIndex& arm = s->arms_[static_cast<size_t>(a - 1)];
    const std::string p = "psm" + std::to_string(a) + "_";
    for (int j = 0; j < 6; ++j) {
      const std::string jn = p + PsmKinematics::jointName(j);
      const int jid = require(m, path, mjOBJ_JOINT, jn, "joint");
      arm.joint[j] = jid;
      arm.qpos[j] = m->jnt_qposadr[jid];
      arm.dof[j] = m->jnt_dofadr[jid];
      arm.pos_actuator[j] = require(m, path, mjOBJ_ACTUATOR, jn + "_pos", "actuator");
      arm.vel_actuator[j] = require(m, path, mjOBJ_ACTUATOR, jn + "_vel", "actuator");
    }
    for (int k = 0; k < 2; ++k) {
      const std::string jn = p + "jaw" + std::to_string(k + 1);
      const int jid = require(m, path, mjOBJ_JOINT, jn, "joint");
      arm.jaw_joint[k] = jid;
      arm.jaw_qpos[k] = m->jnt_qposadr[jid];
      arm.jaw_dof[k] = m->jnt_dofadr[jid];
      arm.jaw_actuator[k] = require(m, path, mjOBJ_ACTUATOR, jn + "_pos", "actuator");
      arm.jaw_body[k] = m->jnt_bodyid[jid];
    }
    arm.rcm_site = require(m, path, mjOBJ_SITE, p + "rcm", "site");
    arm.tip_site = require(m, path, mjOBJ_SITE, p + "tool_tip", "site");
    arm.wrist_yaw_body = require(m, path, mjOBJ_BODY, p + "wrist_yaw_link", "body");
    arm.grasp_weld = require(m, path, mjOBJ_EQUALITY, p + "grasp", "weld");
    if (m->eq_type[arm.grasp_weld] != mjEQ_WELD)
      throw InputError(path, p + "grasp", "is not a weld equality constraint");
  }
  s->needle_body_ = require(m, path, mjOBJ_BODY, "needle", "body");
  const int free_joint = require(m, path, mjOBJ_JOINT, "needle_free", "joint");
  if (m->jnt_type[free_joint] != mjJNT_FREE)
    throw InputError(path, "needle_free", "is not a free joint");
  s->needle_qpos_ = m->jnt_qposadr[free_joint];
  s->needle_dof_ = m->jnt_dofadr[free_joint];
  const int endoscope_cam = require(m, path, mjOBJ_CAMERA, "endoscope", "camera");
  require(m, path, mjOBJ_CAMERA, "overview", "camera");

  // Which arm each body is on: walk up to the body whose parent is the world.
  s->body_arm_.assign(static_cast<size_t>(m->nbody), 0);
  for (int a = 1; a <= 2; ++a) {
    const int root = m->site_bodyid[s->arm(a).rcm_site];
    for (int b = 1; b < m->nbody; ++b) {
      for (int x = b; x > 0; x = m->body_parentid[x]) {
        if (x == root) {
          s->body_arm_[static_cast<size_t>(b)] = a;
          s->arms_[static_cast<size_t>(a - 1)].bodies.push_back(b);
          break;
        }
      }
    }
  }
  s->geom_role_.assign(static_cast<size_t>(m->ngeom), kOther);
  int needle_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == s->needle_body_) {
      s->geom_role_[static_cast<size_t>(g)] = kNeedle;
      ++needle_geoms;
    }
    for (int a = 1; a <= 2; ++a)
      for (int k = 0; k < 2; ++k)
        if (b == s->arm(a).jaw_body[k])
          s->geom_role_[static_cast<size_t>(g)] = a == 1 ? kJaw1 : kJaw2;
  }
  if (needle_geoms == 0) throw InputError(path, "needle", "body has no collision geoms");

  // The collision geoms each joint carries: those of the bodies in the subtree of its body.
  auto carried = [&](int joint) {
    std::vector<int> geoms;
    const int top = m->jnt_bodyid[joint];
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
      for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b])
        if (b == top) {
          geoms.push_back(g);
          break;
        }
    }
    return geoms;
  };
  for (ArmIndex& arm : s->arms_) {
    for (int j = 0; j < 6; ++j) arm.carried_geoms[static_cast<size_t>(j)] = carried(arm.joint[j]);
    for (int k = 0; k < 2; ++k)
      arm.jaw_carried_geoms[static_cast<size_t>(k)] = carried(arm.jaw_joint[k]);
  }
  for (int g = 0; g < m->ngeom; ++g)
    if (s->isNeedleGeom(g)) s->needle_geoms_.push_back(g);

  // Base frames are fixed: read them once at the reference configuration.
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  for (ArmIndex& arm : s->arms_) arm.base = sitePose(d, arm.rcm_site);
  mj_forward(m, d);  // camera frames need mj_camlight
  s->endoscope_.translation() = Eigen::Map<const Eigen::Vector3d>(d->cam_xpos + 3 * endoscope_cam);
  s->endoscope_.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->cam_xmat + 9 * endoscope_cam);
  s->endoscope_fovy_ = m->cam_fovy[endoscope_cam] * 3.14159265358979323846 / 180.0;
  mj_deleteData(d);
  return s;
}

std::string SceneModel::bodyName(int body) const {
  const char* n = mj_id2name(model_, mjOBJ_BODY, body);
  return n ? n : ("body#" + std::to_string(body));
}

int SceneModel::armOfBody(int body) const { return body_arm_.at(static_cast<size_t>(body)); }

}  // namespace nr
