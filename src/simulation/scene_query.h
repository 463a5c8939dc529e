// Owns geometric questions about one configuration of the world: both arms' joints and jaws and
// the needle pose go in, MuJoCo's kinematics and collision detection (no dynamics) run, and the
// answer is whether anything comes closer than the planning clearance (1 mm) that may not, with
// the offending bodies by name. One
// SceneQuery owns one mjData: give each thread its own; the SceneModel is shared.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "simulation/scene_model.h"

namespace nr {

struct SceneConfig {
  Joints q[2] = {PsmKinematics::home(), PsmKinematics::home()};  // PSM1, PSM2
  double jaw[2] = {0.0, 0.0};
  Pose needle = Pose::Identity();
};

// Contacts that are expected and not collisions: the jaws of an arm that holds the needle, or
// that is grasping or releasing it (its final approach, closing, opening and retreat).
struct AllowedContacts {
  bool jaws_needle[2] = {false, false};
  static AllowedContacts holding(int arm) {
    AllowedContacts a;
    a.jaws_needle[arm - 1] = true;
    return a;
  }
};

struct ContactPair {
  std::string body1, body2;
  double distance = 0;  // negative: penetration depth; positive: closer than the clearance
};

class SceneQuery {
 public:
  explicit SceneQuery(std::shared_ptr<const SceneModel> scene);
  ~SceneQuery();
  SceneQuery(const SceneQuery&) = delete;
  SceneQuery& operator=(const SceneQuery&) = delete;

  // Writes the configuration and runs forward kinematics only.
  void set(const SceneConfig& c);
  // set() + collision detection. Fills `why` (when given) with every disallowed pair. Does not
  // allocate unless `why` is given and there is a collision.
  bool inCollision(const SceneConfig& c, const AllowedContacts& allowed,
                   std::vector<ContactPair>* why = nullptr);
  // Frames after set(): the tool tip of an arm and the needle body, in the world.
  Pose tipPose(int arm) const;
  Pose needlePose() const;

  const SceneModel& scene() const { return *scene_; }
  const mjData* data() const { return data_; }
  long queries() const { return queries_; }

 private:
  std::shared_ptr<const SceneModel> scene_;
  mjData* data_ = nullptr;
  long queries_ = 0;
};

// Writes a configuration into any qpos (the executor uses it to start the simulation).
void writeConfig(const SceneModel& scene, const SceneConfig& c, double* qpos);
Pose sitePose(const mjData* d, int site);
Pose bodyPose(const mjData* d, int body);

}  // namespace nr
