// Owns the compiled MuJoCo world (one mjModel, shared read-only by every query, executor and
// renderer) and the index of the names in it that the rest of the project relies on: each arm's
// joints, actuators, sites, bodies and grasp weld, and the needle's body and geoms.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grasps/grasp_set.h"
#include "kinematics/needle_drive.h"
#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

struct ArmIndex {
  std::array<int, 6> joint{}, qpos{}, dof{}, pos_actuator{}, vel_actuator{};
  std::array<int, 2> jaw_joint{}, jaw_qpos{}, jaw_dof{}, jaw_actuator{}, jaw_body{};
  // The collision geoms each joint moves (those of the bodies below it), for motion bounds.
  std::array<std::vector<int>, 6> carried_geoms;
  std::array<std::vector<int>, 2> jaw_carried_geoms;
  int rcm_site = -1, tip_site = -1, wrist_yaw_body = -1, grasp_weld = -1;
  Pose base = Pose::Identity();  // the RCM frame in the world, read from the model
  std::vector<int> bodies;       // every body of this arm
};

// A body with collision geometry, as the motion checks see it: what moves it and which of its
// geoms answer for it (a jaw body's enclosing capsule included).
struct CollisionPart {
  int body = -1;  // MuJoCo body id
  // A sphere in the body's frame holding all its geoms: the reach of a many-geom body (the
  // needle's sixteen capsules) from one distance instead of one per geom.
  Eigen::Vector3d sphere_centre = Eigen::Vector3d::Zero();
  double sphere_radius = 0;
  int arm = 0;   // 1 or 2 for a link of that arm; 0 for a static body; -1 for the needle
  int jaw = -1;  // 0 or 1 for that arm's jaw body, -1 otherwise
  std::vector<int> geoms;
  bool carried_by[6] = {};  // which of its arm's DH joints move it
};

// One geom pair a query asks the narrow phase, in the order MuJoCo's collision table wants
// (geom_type[g1] <= geom_type[g2]), with the margin mj_collision would give it.
struct GeomPair {
  int g1 = -1, g2 = -1;
  double margin = 0;
};
// The geom pairs joining two collision parts, asked only when the parts' bounding spheres come
// within `margin` (the largest of their pairs').
struct PartPairGeoms {
  int a = -1, b = -1;
  double margin = 0;
  std::vector<GeomPair> pairs;
};

// The tissue pad of a suture scene (scenes/suture_pad.xml): a static box, read at load. The
// needle is kept off it geometrically (World), instruments by collision.
struct TissuePad {
  int geom = -1;
  // The tissue_hold weld (the pad's body to the needle), which holds a needle in the tissue that
  // no arm holds; -1 when the scene has none.
  int hold_weld = -1;
  int body = -1;
  Eigen::Vector3d top = Eigen::Vector3d::Zero();       // the centre of its top face, in the world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // the top face's outward normal
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // its frame in the world
  double half_x = 0, half_y = 0, half_z = 0;
  // Height of a point above the top face's plane.
  double height(const Eigen::Vector3d& p) const { return normal.dot(p - top); }
  // How far the needle's wire, at its lowest, is above the top face's plane (negative: in).
  double needleHeight(const Pose& needle) const {
    return arcLowestHeight(needle, kNeedleRadius, top, normal) - kNeedleWireRadius;
  }
  // Whether a point of the top face's plane lies on the face, `margin` inside its edges.
  bool onTop(const Eigen::Vector3d& p, double margin = 0) const {
    const Eigen::Vector3d v = axes.transpose() * (p - top);
    return std::abs(v.x()) <= half_x - margin && std::abs(v.y()) <= half_y - margin;
  }
};

// An mjData that frees itself: MuJoCo's model/data discipline, the data owned by its one user.
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using OwnedData = std::unique_ptr<mjData, DataDeleter>;
inline OwnedData makeData(const mjModel* m) { return OwnedData(mj_makeData(m)); }

// A frame of a computed mjData (after mj_kinematics) in the world.
Pose sitePose(const mjData* d, int site);
Pose bodyPose(const mjData* d, int body);

// MuJoCo's warnings go to MUJOCO_LOG.TXT in the working folder by default; the tools call this
// once, from main(), to print them on stderr instead (a process-wide setting of MuJoCo's).
void sendMujocoWarningsToStderr();

class SceneModel {
 public:
  // Compiles the MJCF file. Throws InputError naming the file and what is wrong (compile error,
  // a required name missing).
  static std::shared_ptr<const SceneModel> load(const std::string& path);
  ~SceneModel();
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  // The physical model: dynamics and rendering.
  const mjModel* model() const { return model_; }

  // What planning keeps: nothing comes within kPlanningClearance of what it may not touch
  // (executed motion deviates from the plan by a few tenths of a millimetre, and a plan must
  // keep its distance by more).
  static constexpr double kPlanningClearance = 0.001;
  // Planning queries ask MuJoCo for every pair closer than kQueryMargin (the geom margin of the
  // planning models), so that a query also says how far the nearest pair is, up to this much:
  // that distance lets a motion check skip configurations that cannot come close.
  static constexpr double kQueryMargin = 0.02;
  // ... and the bound of the outer half of each shaft (psmN_shaft_outer), which swings
  // furthest when the outer joints turn and is far from everything, further still. Real
  // geometry is asked only to the planning clearance; bounds (planning-only capsules enclosing
  // each collision geom, models/psm.xml) answer how far apart parts are.
  static constexpr double kFarQueryMargin = 0.06;
  // The planning models: copies of the physical model with the query margin on every geom, one
  // per variant of which pairs need asking, so that pairs whose answer is known never reach
  // MuJoCo's narrow phase. Variant bits: kJaws1Allowed / kJaws2Allowed (that arm's jaws may
  // touch the needle: it holds it, or is in its grasp zone), kArm1Home / kArm2Home (that arm is
  // at home, where it is further than the query margin from every static geom, checked at
  // load; otherwise those bits change nothing). All share one size of mjData.
  enum Variant : unsigned { kJaws1Allowed = 1, kJaws2Allowed = 2, kArm1Home = 4, kArm2Home = 8 };
  static constexpr unsigned kVariants = 16;
  const mjModel* planningModel(unsigned variant = 0) const { return planning_models_[variant]; }
  // The same variants asked only to the planning clearance: the same verdict, no distances.
  const mjModel* clearanceModel(unsigned variant) const { return clearance_models_[variant]; }
  const std::string& path() const { return path_; }
  const ArmIndex& arm(int arm) const { return arms_.at(static_cast<size_t>(arm - 1)); }
  int needleBody() const { return needle_body_; }
  int needleQpos() const { return needle_qpos_; }
  bool isNeedleGeom(int geom) const { return geom_role_[static_cast<size_t>(geom)] == kNeedle; }
  const std::vector<int>& needleGeoms() const { return needle_geoms_; }
  // 1 or 2 when the geom is one of that arm's jaws, else 0.
  int jawArmOfGeom(int geom) const {
    const int r = geom_role_[static_cast<size_t>(geom)];
    return r == kJaw1 ? 1 : r == kJaw2 ? 2 : 0;
  }
  // Every body with collision geometry; a geom's index into it (-1: none).
  const std::vector<CollisionPart>& collisionParts() const { return collision_parts_; }
  int collisionPartOfGeom(int geom) const { return geom_part_[static_cast<size_t>(geom)]; }
  // Whether a planning query of this variant asks any geom pair of two collision bodies, and
  // every such pair (a < b).
  bool asked(unsigned variant, int a, int b) const {
    return asked_[variant]
                 [static_cast<size_t>(a) * collision_parts_.size() + static_cast<size_t>(b)];
  }
  const std::vector<std::pair<int, int>>& askedPairs(unsigned variant) const {
    return asked_pairs_[variant];
  }
  // How far apart two parts are at least when a query of this variant reports no contact
  // between them: the smallest margin their asked geom pairs are asked to, real geometry's
  // (the clearance) and bounds' (infinite where the variant asks none).
  double pairFloor(unsigned variant, int a, int b) const {
    return floor_[variant]
                 [static_cast<size_t>(a) * collision_parts_.size() + static_cast<size_t>(b)];
  }
  double boundPairFloor(unsigned variant, int a, int b) const {
    return bound_floor_[variant]
                       [static_cast<size_t>(a) * collision_parts_.size() + static_cast<size_t>(b)];
  }
  // The narrow phase a query of this variant runs in place of mj_collision: every geom pair that
  // MuJoCo's own filters pass on that model (contact bits; not one weld body, nor a weld body
  // and its weld parent; not excluded), grouped by part pair. It gives mj_collision's contacts
  // (tested) without its broad phase, whose sort costs more than the pairs it saves here.
  const std::vector<PartPairGeoms>& narrowPairs(unsigned variant, bool distances) const {
    return (distances ? planning_pairs_ : clearance_pairs_)[variant];
  }
  // Whether the geom is a bound: a planning-only capsule enclosing a collision geom (named
  // after it with "_bound"), or a stretch of the needle ("needle_bound_k").
  bool isBoundGeom(int geom) const { return bound_of_[static_cast<size_t>(geom)] != -1; }
  std::string bodyName(int body) const;
  // The endoscope camera in the world (looking along its -z) and its vertical field of view.
  const Pose& endoscopeCamera() const { return endoscope_; }
  double endoscopeFovyRad() const { return endoscope_fovy_; }
  // Which arm (1, 2) a body belongs to, 0 for neither.
  int armOfBody(int body) const;
  // The geom named "tissue_pad", when the scene has one.
  const std::optional<TissuePad>& tissuePad() const { return pad_; }

 private:
  enum Role { kOther = 0, kNeedle, kJaw1, kJaw2 };
  static constexpr int kNeedleBound = -2;
  std::vector<int> bound_of_;  // per geom: the geom it bounds, kNeedleBound, or -1
  SceneModel() = default;
  // The steps of load(), in order, each on model_ and throwing InputError naming the element.
  void indexArms();
  int indexNeedleAndCameras();  // returns the endoscope camera's id
  void indexBodiesOfArms();
  void indexBounds();
  void indexGeomRoles();
  void indexCarriedGeoms();
  void makeCollisionParts();
  void readFixedFrames(int endoscope_camera);
  // The first `variants` planning and clearance models (each two copies of the scene's model).
  void makePlanningModels(unsigned variants = kVariants);
  void makeVariant(unsigned variant);
  void indexAskedPairs(unsigned variant);
  // The planning models' collision filter group of a geom, and whether a variant lets two
  // groups collide.
  int filterGroup(int geom) const;
  bool groupsCollide(int a, int b, unsigned variant) const;
  bool homeIsClearOfStaticGeoms() const;
  mjModel* model_ = nullptr;
  std::array<mjModel*, kVariants> planning_models_{};
  std::array<mjModel*, kVariants> clearance_models_{};
  std::array<std::vector<PartPairGeoms>, kVariants> planning_pairs_, clearance_pairs_;
  std::vector<PartPairGeoms> narrowPairsOf(const mjModel* m) const;
  std::string path_;
  std::array<ArmIndex, 2> arms_;
  int needle_body_ = -1, needle_qpos_ = -1;
  std::vector<int> geom_role_;
  std::vector<int> needle_geoms_;
  std::vector<CollisionPart> collision_parts_;
  std::vector<int> geom_part_;
  std::array<std::vector<bool>, kVariants> asked_;
  std::array<std::vector<std::pair<int, int>>, kVariants> asked_pairs_;
  std::array<std::vector<double>, kVariants> floor_, bound_floor_;
  int needle_part_ = -1;
  std::vector<int> body_arm_;
  bool home_clear_ = false;
  std::set<int> far_geoms_;  // asked to kFarQueryMargin
  std::optional<TissuePad> pad_;
  Pose endoscope_ = Pose::Identity();
  double endoscope_fovy_ = 1.0;
};

}  // namespace nr
