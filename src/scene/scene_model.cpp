#include "scene/scene_model.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "core/input_error.h"
#include "scene/scene_files.h"

namespace nr {
namespace {

int require(const mjModel* m, const std::string& file, mjtObj type, const std::string& name,
            const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw InputError(file, name, std::string("the scene has no ") + what + " of that name");
  return id;
}

void warnToStderr(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

}  // namespace

void sendMujocoWarningsToStderr() { mju_user_warning = warnToStderr; }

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

SceneModel::~SceneModel() {
  if (model_) mj_deleteModel(model_);
  for (const auto* models : {&planning_models_, &clearance_models_})
    for (mjModel* m : *models)
      if (m) mj_deleteModel(m);
}

std::shared_ptr<const SceneModel> SceneModel::load(const std::string& path) {
  checkSceneFiles(path);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw InputError(path, "", std::string("scene does not compile: ") + error);
  std::shared_ptr<SceneModel> s(new SceneModel());
  s->model_ = m;
  s->path_ = path;
  checkCompiledScene(m, path);
  s->indexArms();
  const int endoscope_camera = s->indexNeedleAndCameras();
  s->indexBodiesOfArms();
  s->indexBounds();
  s->indexGeomRoles();
  s->indexCarriedGeoms();
  s->makeCollisionParts();
  s->readFixedFrames(endoscope_camera);
  // The home check asks variant 0 alone; every variant depends on its answer. Copying a model
  // is most of a scene's load time.
  s->makePlanningModels(1);
  s->home_clear_ = s->homeIsClearOfStaticGeoms();
  s->makePlanningModels();
  return s;
}

void SceneModel::indexArms() {
  const mjModel* m = model_;
  for (int a = 1; a <= 2; ++a) {
    ArmIndex& arm = arms_[static_cast<size_t>(a - 1)];
    const std::string p = "psm" + std::to_string(a) + "_";
    for (int j = 0; j < 6; ++j) {
      const std::string jn = p + PsmKinematics::jointName(j);
      const int jid = require(m, path_, mjOBJ_JOINT, jn, "joint");
      arm.joint[j] = jid;
      arm.qpos[j] = m->jnt_qposadr[jid];
      arm.dof[j] = m->jnt_dofadr[jid];
      arm.pos_actuator[j] = require(m, path_, mjOBJ_ACTUATOR, jn + "_pos", "actuator");
      arm.vel_actuator[j] = require(m, path_, mjOBJ_ACTUATOR, jn + "_vel", "actuator");
    }
    for (int k = 0; k < 2; ++k) {
      const std::string jn = p + "jaw" + std::to_string(k + 1);
      const int jid = require(m, path_, mjOBJ_JOINT, jn, "joint");
      arm.jaw_joint[k] = jid;
      arm.jaw_qpos[k] = m->jnt_qposadr[jid];
      arm.jaw_dof[k] = m->jnt_dofadr[jid];
      arm.jaw_actuator[k] = require(m, path_, mjOBJ_ACTUATOR, jn + "_pos", "actuator");
      arm.jaw_body[k] = m->jnt_bodyid[jid];
    }
    arm.rcm_site = require(m, path_, mjOBJ_SITE, p + "rcm", "site");
    arm.tip_site = require(m, path_, mjOBJ_SITE, p + "tool_tip", "site");
    arm.wrist_yaw_body = require(m, path_, mjOBJ_BODY, p + "wrist_yaw_link", "body");
    arm.grasp_weld = require(m, path_, mjOBJ_EQUALITY, p + "grasp", "weld");
    if (m->eq_type[arm.grasp_weld] != mjEQ_WELD)
      throw InputError(path_, p + "grasp", "is not a weld equality constraint");
  }
}

int SceneModel::indexNeedleAndCameras() {
  const mjModel* m = model_;
  needle_body_ = require(m, path_, mjOBJ_BODY, "needle", "body");
  const int free_joint = require(m, path_, mjOBJ_JOINT, "needle_free", "joint");
  if (m->jnt_type[free_joint] != mjJNT_FREE)
    throw InputError(path_, "needle_free", "is not a free joint");
  needle_qpos_ = m->jnt_qposadr[free_joint];
  require(m, path_, mjOBJ_CAMERA, "overview", "camera");
  require(m, path_, mjOBJ_CAMERA, "closeup", "camera");
  return require(m, path_, mjOBJ_CAMERA, "endoscope", "camera");
}

void SceneModel::indexBodiesOfArms() {
  // Which arm each body is on: walk up to the body whose parent is the world.
  const mjModel* m = model_;
  body_arm_.assign(static_cast<size_t>(m->nbody), 0);
  for (int a = 1; a <= 2; ++a) {
    const int root = m->site_bodyid[arm(a).rcm_site];
    for (int b = 1; b < m->nbody; ++b) {
      for (int x = b; x > 0; x = m->body_parentid[x]) {
        if (x == root) {
          body_arm_[static_cast<size_t>(b)] = a;
          arms_[static_cast<size_t>(a - 1)].bodies.push_back(b);
          break;
        }
      }
    }
  }
}

void SceneModel::indexBounds() {
  // Bounds: "X_bound" encloses geom X (on X's body), "needle_bound_k" a stretch of the needle.
  const mjModel* m = model_;
  bound_of_.assign(static_cast<size_t>(m->ngeom), -1);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string name = n ? n : "";
    if (name.size() < 6 || name.compare(name.size() - 6, 6, "_bound") != 0) {
      if (name.rfind("needle_bound_", 0) != 0) continue;
      if (m->geom_bodyid[g] != needle_body_)
        throw InputError(path_, name, "a needle bound must be on the needle body");
      bound_of_[static_cast<size_t>(g)] = kNeedleBound;
      continue;
    }
    const int real = mj_name2id(m, mjOBJ_GEOM, name.substr(0, name.size() - 6).c_str());
    // A capsule enclosing its geom; or, for a static box, the plane of its top face (the
    // half-space below it holds the box).
    const bool plane_of_box = real >= 0 && m->geom_type[g] == mjGEOM_PLANE &&
                              m->geom_type[real] == mjGEOM_BOX &&
                              m->body_weldid[m->geom_bodyid[g]] == 0;
    if (real < 0 || m->geom_bodyid[real] != m->geom_bodyid[g] ||
        (m->geom_type[g] != mjGEOM_CAPSULE && !plane_of_box))
      throw InputError(path_, name,
                       "a bound must be a capsule on the body of the geom it is named after (or "
                       "the top plane of a static box)");
    if (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0)
      throw InputError(path_, name, "a bound must not collide in physics (contype 0)");
    bound_of_[static_cast<size_t>(g)] = real;
  }
}

void SceneModel::indexGeomRoles() {
  const mjModel* m = model_;
  geom_role_.assign(static_cast<size_t>(m->ngeom), kOther);
  int needle_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (isBoundGeom(g)) continue;
    const int b = m->geom_bodyid[g];
    if (b == needle_body_) {
      geom_role_[static_cast<size_t>(g)] = kNeedle;
      ++needle_geoms;
    }
    for (int a = 1; a <= 2; ++a)
      for (int k = 0; k < 2; ++k)
        if (b == arm(a).jaw_body[k]) geom_role_[static_cast<size_t>(g)] = a == 1 ? kJaw1 : kJaw2;
  }
  if (needle_geoms == 0) throw InputError(path_, "needle", "body has no collision geoms");
  for (int a = 1; a <= 2; ++a)
    for (int k = 1; k <= 2; ++k)
      require(m, path_, mjOBJ_GEOM,
              "psm" + std::to_string(a) + "_jaw" + std::to_string(k) + "_bound", "geom");
  for (int g = 0; g < m->ngeom; ++g)
    if (isNeedleGeom(g)) needle_geoms_.push_back(g);
}

void SceneModel::indexCarriedGeoms() {
  // The collision geoms each joint carries: those of the bodies in the subtree of its body.
  const mjModel* m = model_;
  auto carried = [m](int joint) {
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
  for (ArmIndex& arm : arms_) {
    for (int j = 0; j < 6; ++j) arm.carried_geoms[static_cast<size_t>(j)] = carried(arm.joint[j]);
    for (int k = 0; k < 2; ++k)
      arm.jaw_carried_geoms[static_cast<size_t>(k)] = carried(arm.jaw_joint[k]);
  }
}

void SceneModel::makeCollisionParts() {
  // Each geom that collides is one part, but the needle's capsules make one part and so do a
  // jaw's box and its bound (they move as one and answer as one); a bound belongs to the part
  // of the geom it encloses.
  const mjModel* m = model_;
  geom_part_.assign(static_cast<size_t>(m->ngeom), -1);
  for (int g = 0; g < m->ngeom; ++g) {
    const bool collides = m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
    if (!collides || isBoundGeom(g)) continue;
    const int b = m->geom_bodyid[g];
    const bool grouped = b == needle_body_ || jawArmOfGeom(g) != 0;
    int index = -1;
    for (size_t i = 0; grouped && i < collision_parts_.size(); ++i)
      if (collision_parts_[i].body == b) index = static_cast<int>(i);
    if (index < 0) {
      CollisionPart cb;
      cb.body = b;
      cb.arm = b == needle_body_ ? -1 : armOfBody(b);
      if (cb.arm > 0) {
        const ArmIndex& on = arm(cb.arm);
        for (int k = 0; k < 2; ++k)
          if (on.jaw_body[static_cast<size_t>(k)] == b) cb.jaw = k;
        for (size_t j = 0; j < 6; ++j) {
          const std::vector<int>& c = on.carried_geoms[j];
          cb.carried_by[j] = std::find(c.begin(), c.end(), g) != c.end();
        }
      }
      index = static_cast<int>(collision_parts_.size());
      collision_parts_.push_back(cb);
    }
    collision_parts_[static_cast<size_t>(index)].geoms.push_back(g);
    geom_part_[static_cast<size_t>(g)] = index;
    if (b == needle_body_) needle_part_ = index;
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const int real = bound_of_[static_cast<size_t>(g)];
    if (real == -1) continue;
    const int part = real == kNeedleBound ? needle_part_ : geom_part_[static_cast<size_t>(real)];
    if (part < 0)
      throw InputError(path_, mj_id2name(m, mjOBJ_GEOM, g), "bounds a geom that never collides");
    collision_parts_[static_cast<size_t>(part)].geoms.push_back(g);
    geom_part_[static_cast<size_t>(g)] = part;
  }
  // Each part's bounding sphere, centred at the mean of its geoms' centres (body frame).
  for (CollisionPart& cb : collision_parts_) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int g : cb.geoms) c += Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * g);
    c /= static_cast<double>(cb.geoms.size());
    cb.sphere_centre = c;
    for (int g : cb.geoms)
      cb.sphere_radius =
          m->geom_type[g] == mjGEOM_PLANE
              ? std::numeric_limits<double>::infinity()  // a plane has no bounding sphere
              : std::max(cb.sphere_radius,
                         (Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * g) - c).norm() +
                             m->geom_rbound[g]);
  }
}

void SceneModel::readFixedFrames(int endoscope_camera) {
  // Base frames, the camera and the pad are fixed: read them once at the reference
  // configuration.
  const mjModel* m = model_;
  const OwnedData data = makeData(m);
  mjData* d = data.get();
  mj_kinematics(m, d);
  for (ArmIndex& arm : arms_) arm.base = sitePose(d, arm.rcm_site);
  mj_forward(m, d);  // camera frames need mj_camlight
  endoscope_.translation() = Eigen::Map<const Eigen::Vector3d>(d->cam_xpos + 3 * endoscope_camera);
  endoscope_.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->cam_xmat + 9 * endoscope_camera);
  endoscope_fovy_ = m->cam_fovy[endoscope_camera] * 3.14159265358979323846 / 180.0;
  const int pad = mj_name2id(m, mjOBJ_GEOM, "tissue_pad");
  if (pad >= 0) {
    if (m->geom_type[pad] != mjGEOM_BOX || m->body_weldid[m->geom_bodyid[pad]] != 0)
      throw InputError(path_, "tissue_pad", "must be a box on a static body");
    TissuePad t;
    t.geom = pad;
    t.body = m->geom_bodyid[pad];
    t.hold_weld = mj_name2id(m, mjOBJ_EQUALITY, "tissue_hold");
    if (t.hold_weld >= 0 &&
        (m->eq_type[t.hold_weld] != mjEQ_WELD || m->eq_obj1id[t.hold_weld] != t.body ||
         m->eq_obj2id[t.hold_weld] != needle_body_))
      throw InputError(path_, "tissue_hold",
                       "must be a weld from the tissue pad's body to the needle");
    t.axes = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * pad);
    t.half_x = m->geom_size[3 * pad];
    t.half_y = m->geom_size[3 * pad + 1];
    t.half_z = m->geom_size[3 * pad + 2];
    t.normal = t.axes.col(2);
    t.top = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * pad) + t.half_z * t.normal;
    pad_ = t;
  }
}

bool SceneModel::homeIsClearOfStaticGeoms() const {
  const mjModel* m = planning_models_[0];
  const OwnedData data = makeData(m);
  mjData* d = data.get();
  mju_copy(d->qpos, m->qpos0, m->nq);  // arms at zero joints: home but for the insertion
  for (const ArmIndex& arm : arms_)
    for (int j = 0; j < 6; ++j)
      d->qpos[arm.qpos[static_cast<size_t>(j)]] = PsmKinematics::home()[j];
  d->qpos[needle_qpos_ + 2] = 10.0;  // the needle far away
  mj_kinematics(m, d);
  mj_collision(m, d);
  bool clear = true;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
    auto isStatic = [&](int b) { return armOfBody(b) == 0 && b != needle_body_; };
    if ((isStatic(b1) && armOfBody(b2) != 0) || (isStatic(b2) && armOfBody(b1) != 0)) clear = false;
  }
  return clear;
}

namespace {

// The planning models' collision filter: each collision geom belongs to one group, its bounds to
// the same group in the bounds' own bits (real geometry is asked against real, bounds against
// bounds); a variant decides which groups collide. The tissue pad is static but never asked
// against the needle (World checks the needle against its top plane).
enum FilterGroup {
  kStaticGroup,
  kArm1Group,
  kJaw1Group,
  kArm2Group,
  kJaw2Group,
  kNeedleGroup,
  kPadGroup,
  kGroups
};
constexpr int kBoundBits = 8;

int armOfGroup(int group) {
  return group == kArm1Group || group == kJaw1Group   ? 1
         : group == kArm2Group || group == kJaw2Group ? 2
                                                      : 0;
}

}  // namespace

void SceneModel::makePlanningModels(unsigned variants) {
  far_geoms_.clear();
  for (int a = 1; a <= 2; ++a) {
    const int g =
        mj_name2id(model_, mjOBJ_GEOM, ("psm" + std::to_string(a) + "_shaft_outer").c_str());
    if (g >= 0) far_geoms_.insert(g);
  }
  for (auto* models : {&planning_models_, &clearance_models_})
    for (mjModel*& old : *models)
      if (old) mj_deleteModel(old), old = nullptr;
  for (unsigned v = 0; v < variants; ++v) {
    makeVariant(v);
    indexAskedPairs(v);
  }
}

int SceneModel::filterGroup(int g) const {
  const int real = bound_of_[static_cast<size_t>(g)];
  if (real == kNeedleBound) return kNeedleGroup;
  if (real >= 0) g = real;
  if (pad_ && g == pad_->geom) return kPadGroup;
  if (isNeedleGeom(g)) return kNeedleGroup;
  const int jaw = jawArmOfGeom(g);
  if (jaw != 0) return jaw == 1 ? kJaw1Group : kJaw2Group;
  const int arm = armOfBody(model_->geom_bodyid[g]);
  return arm == 0 ? kStaticGroup : arm == 1 ? kArm1Group : kArm2Group;
}

bool SceneModel::groupsCollide(int a, int b, unsigned variant) const {
  if (a > b) std::swap(a, b);
  if (b == kPadGroup) {  // like a static geom, but not against the needle
    if (a == kNeedleGroup || a == kStaticGroup || a == kPadGroup) return false;
    b = a;
    a = kStaticGroup;
  }
  if (a == kStaticGroup && b == kStaticGroup) return false;
  if (a == kStaticGroup && armOfGroup(b) != 0)
    return !(variant & (armOfGroup(b) == 1 ? kArm1Home : kArm2Home)) || !home_clear_;
  if ((a == kJaw1Group || a == kJaw2Group) && b == kNeedleGroup)
    return !(variant & (a == kJaw1Group ? kJaws1Allowed : kJaws2Allowed));
  return true;
}

void SceneModel::makeVariant(unsigned v) {
  mjModel* p = mj_copyModel(nullptr, model_);
  mjModel* c = mj_copyModel(nullptr, model_);
  // Every pair within the margin becomes a contact: room for all of them.
  p->nconmax = c->nconmax = std::max(p->nconmax, 1000);
  for (int g = 0; g < p->ngeom; ++g) {
    const bool bound = isBoundGeom(g);
    const bool collides = model_->geom_contype[g] != 0 || model_->geom_conaffinity[g] != 0;
    if (!collides && !bound) continue;
    const int group = filterGroup(g), shift = bound ? kBoundBits : 0;
    int affinity = 0;
    for (int h = 0; h < kGroups; ++h)
      if (groupsCollide(group, h, v)) affinity |= 1 << (h + shift);
    // Real geometry only to the clearance (the verdict); bounds to the query margins (the
    // distances), the outer shaft's further.
    const int real = bound ? bound_of_[static_cast<size_t>(g)] : -1;
    p->geom_margin[g] = !bound                   ? kPlanningClearance
                        : far_geoms_.count(real) ? kFarQueryMargin
                                                 : kQueryMargin;
    p->geom_contype[g] = 1 << (group + shift);
    p->geom_conaffinity[g] = affinity;
    // The clearance models: the same real geometry, no bounds: the verdict alone.
    c->geom_margin[g] = kPlanningClearance;
    c->geom_contype[g] = bound ? 0 : p->geom_contype[g];
    c->geom_conaffinity[g] = bound ? 0 : affinity;
  }
  planning_models_[v] = p;
  clearance_models_[v] = c;
  planning_pairs_[v] = narrowPairsOf(p);
  clearance_pairs_[v] = narrowPairsOf(c);
}

void SceneModel::indexAskedPairs(unsigned v) {
  // Which part pairs this variant asks: a geom pair with compatible bits, not within one arm
  // (excluded or parent and child by construction) and not within one part. Not reported, a
  // pair is at least as far as its margin: its geoms' (the clearance), its bounds'.
  const mjModel* p = planning_models_[v];
  const size_t n = collision_parts_.size();
  asked_[v].assign(n * n, false);
  floor_[v].assign(n * n, std::numeric_limits<double>::infinity());
  bound_floor_[v] = floor_[v];
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b) {
      const CollisionPart &pa = collision_parts_[a], &pb = collision_parts_[b];
      if (a == b || (pa.arm == pb.arm && pa.arm != -1)) continue;
      double real = std::numeric_limits<double>::infinity(), bounds = real;
      for (int g1 : pa.geoms)
        for (int g2 : pb.geoms)
          if ((p->geom_contype[g1] & p->geom_conaffinity[g2]) ||
              (p->geom_contype[g2] & p->geom_conaffinity[g1])) {
            asked_[v][a * n + b] = true;
            double& f = isBoundGeom(g1) ? bounds : real;
            f = std::min(f, std::max(p->geom_margin[g1], p->geom_margin[g2]));
          }
      floor_[v][a * n + b] = real;
      bound_floor_[v][a * n + b] = bounds;
    }
  asked_pairs_[v].clear();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      if (asked_[v][a * n + b])
        asked_pairs_[v].emplace_back(static_cast<int>(a), static_cast<int>(b));
}

std::vector<PartPairGeoms> SceneModel::narrowPairsOf(const mjModel* m) const {
  // Explicit <pair> elements would need their own margins and gaps; the scenes have none.
  if (m->npair != 0)
    throw InputError(path_, "contact/pair", "explicit contact pairs are not supported");
  const bool filter_parent = !(m->opt.disableflags & mjDSBL_FILTERPARENT);
  auto excluded = [m](int b1, int b2) {
    const int signature = ((std::min(b1, b2) + 1) << 16) + std::max(b1, b2) + 1;  // mjmodel.h
    for (int k = 0; k < m->nexclude; ++k)
      if (m->exclude_signature[k] == signature) return true;
    return false;
  };
  auto filtered = [&](int g1, int g2) {
    if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
        !(m->geom_contype[g2] & m->geom_conaffinity[g1]))
      return true;
    const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
    const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
    if (w1 == w2) return true;
    const int p1 = m->body_weldid[m->body_parentid[w1]], p2 = m->body_weldid[m->body_parentid[w2]];
    if (filter_parent && w1 != 0 && w2 != 0 && (w1 == p2 || w2 == p1)) return true;
    return excluded(b1, b2);
  };
  std::vector<PartPairGeoms> out;
  const size_t n = collision_parts_.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b) {
      PartPairGeoms group;
      group.a = static_cast<int>(a);
      group.b = static_cast<int>(b);
      for (int g1 : collision_parts_[a].geoms)
        for (int g2 : collision_parts_[b].geoms) {
          if (filtered(g1, g2)) continue;
          GeomPair p;
          const bool swap = m->geom_type[g1] > m->geom_type[g2];
          p.g1 = swap ? g2 : g1;
          p.g2 = swap ? g1 : g2;
          p.margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
          if (!mjCOLLISIONFUNC[m->geom_type[p.g1]][m->geom_type[p.g2]]) continue;
          group.margin = std::max(group.margin, p.margin);
          group.pairs.push_back(p);
        }
      if (!group.pairs.empty()) out.push_back(std::move(group));
    }
  return out;
}

std::string SceneModel::bodyName(int body) const {
  const char* n = mj_id2name(model_, mjOBJ_BODY, body);
  return n ? n : ("body#" + std::to_string(body));
}

int SceneModel::armOfBody(int body) const { return body_arm_.at(static_cast<size_t>(body)); }

}  // namespace nr
