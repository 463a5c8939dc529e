// Owns geometric questions about one instant of the world: both arms' joints and jaws and the
// needle pose go in, MuJoCo's kinematics and collision detection (no dynamics) run on the
// planning model, and the answer is whether anything comes closer than the planning clearance
// (1 mm) that may not, with the offending bodies by name. One SceneQuery owns one mjData: give
// each thread its own; the SceneModel is shared.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "world/scene_model.h"
#include "world/world_sample.h"

namespace nr {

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
  void set(const WorldSample& s);
  // set() + collision detection, allowing the contacts the sample allows. Fills `why` (when
  // given) with every disallowed pair. Does not allocate unless `why` is given and there is a
  // collision.
  bool inCollision(const WorldSample& s, std::vector<ContactPair>* why = nullptr);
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

// Writes an instant of the world into any qpos (the executor uses it to start the simulation).
void writeSample(const SceneModel& scene, const WorldSample& s, double* qpos);
Pose sitePose(const mjData* d, int site);
Pose bodyPose(const mjData* d, int body);

}  // namespace nr
