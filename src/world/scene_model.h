// Owns the compiled MuJoCo world (one mjModel, shared read-only by every query, executor and
// renderer) and the index of the names in it that the rest of the project relies on: each arm's
// joints, actuators, sites, bodies and grasp weld, and the needle's body and geoms.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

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
  // The same model with every geom's margin set to the planning clearance, so that collision
  // queries report pairs closer than that: executed motion deviates from the plan by a few
  // tenths of a millimetre, and a plan must keep its distance by more.
  const mjModel* planningModel() const { return planning_model_; }
  static constexpr double kPlanningClearance = 0.001;
  const std::string& path() const { return path_; }
  const ArmIndex& arm(int arm) const { return arms_.at(static_cast<size_t>(arm - 1)); }
  int needleBody() const { return needle_body_; }
  int needleQpos() const { return needle_qpos_; }
  int needleDof() const { return needle_dof_; }
  bool isNeedleGeom(int geom) const { return geom_role_[static_cast<size_t>(geom)] == kNeedle; }
  const std::vector<int>& needleGeoms() const { return needle_geoms_; }
  // 1 or 2 when the geom is one of that arm's jaws, else 0.
  int jawArmOfGeom(int geom) const {
    const int r = geom_role_[static_cast<size_t>(geom)];
    return r == kJaw1 ? 1 : r == kJaw2 ? 2 : 0;
  }
  std::string bodyName(int body) const;
  // The endoscope camera in the world (looking along its -z) and its vertical field of view.
  const Pose& endoscopeCamera() const { return endoscope_; }
  double endoscopeFovyRad() const { return endoscope_fovy_; }
  // Which arm (1, 2) a body belongs to, 0 for neither.
  int armOfBody(int body) const;

 private:
  enum Role { kOther = 0, kNeedle, kJaw1, kJaw2 };
  SceneModel() = default;
  mjModel* model_ = nullptr;
  mjModel* planning_model_ = nullptr;
  std::string path_;
  std::array<ArmIndex, 2> arms_;
  int needle_body_ = -1, needle_qpos_ = -1, needle_dof_ = -1;
  std::vector<int> geom_role_;
  std::vector<int> needle_geoms_;
  std::vector<int> body_arm_;
  Pose endoscope_ = Pose::Identity();
  double endoscope_fovy_ = 1.0;
};

}  // namespace nr
