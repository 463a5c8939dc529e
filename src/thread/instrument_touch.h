// Owns whether the suture thread touches an instrument: the thread's points against the
// instruments' collision geoms (capsules, boxes, spheres and cylinders exactly; another shape by
// its bounding sphere) where a step's data puts them. A real thread catches on what it touches;
// ours passes through, so touching is a failure of the plan, not something the thread survives.
// The jaws that hold the needle, and the thread within kSwageM of the needle's tail, are where
// the thread is held, and exempt: the swage is stiff, and jaws taking the needle by its tail end
// close around the wire a couple of millimetres from it. Jaws hold the needle from the moment
// they close on its wire (within kOnWireM of it), before their arm's weld switches on: a
// receiving arm's jaws closing near the swage close on the thread too, as a surgeon's do.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "scene/scene_model.h"

namespace nr {

// How far the point `p` lies outside geom `g` (negative inside).
double distanceToGeom(const mjModel* m, const mjData* d, int g, const Eigen::Vector3d& p);

struct InstrumentTouch {
  int geom = -1;
  double distance_m = 0;  // from the thread's axis to the geom's surface
};

class InstrumentGeoms {
 public:
  static constexpr double kSwageM = 0.003;
  // The capture window's reach (grasp_capture.h) beyond the wire's radius.
  static constexpr double kOnWireM = 0.002;
  explicit InstrumentGeoms(const SceneModel& scene);
  // The first instrument geom within `reach` of a point of the thread (from the needle's tail,
  // points().front(), to its far end), the jaws of an arm with `holding[arm - 1]` skipped, and
  // jaws on the wire of the needle at `needle` as well.
  std::optional<InstrumentTouch> touch(const mjModel* m, const mjData* d,
                                       const std::vector<Eigen::Vector3d>& points, double reach,
                                       const std::array<bool, 2>& holding,
                                       const Eigen::Isometry3d& needle) const;

 private:
  struct Geom {
    int id = -1;
    int jaw_arm = 0;  // 1 or 2 for a jaw of that arm
  };
  std::vector<Geom> geoms_;
};

}  // namespace nr
