// Owns whether the suture thread touches an instrument: the thread, sampled every half
// millimetre along it, against the instruments' collision geoms (both arms' links and the
// endoscope; capsules, boxes, spheres and cylinders by their true distance, another shape by its
// bounding sphere) where a step's data puts them. A real thread catches on what it touches; ours
// passes through, so touching is a failure of the plan, not something the thread survives.
// Exempt, as the rule has it, are the jaws that hold the needle: an arm's whose weld
// holds it, and jaws at the needle's wire (its axis within the capture window's reach of the
// line along the jaws, from the tool tip back by their length), which are taking or letting go
// of it while their weld is off; a receiving arm's jaws closing near the swage close on the
// thread too, as a surgeon's do. So is the thread's first kSwageM along it, the stiff swage.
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
  static constexpr double kSampleM = 0.0005;  // along the thread, between its points
  explicit InstrumentGeoms(const SceneModel& scene);
  // The first instrument geom within `reach` of the thread through `points` (from the needle's
  // tail, points().front(), to its far end), the jaws of an arm with `holding[arm - 1]` skipped,
  // and jaws at the wire of the needle at pose `needle` as well.
  std::optional<InstrumentTouch> touch(const mjModel* m, const mjData* d,
                                       const std::vector<Eigen::Vector3d>& points, double reach,
                                       const std::array<bool, 2>& holding,
                                       const Eigen::Isometry3d& needle) const;

 private:
  // Whether `arm`'s jaws are at the wire of the needle at pose `needle`.
  bool jawsAtTheWire(const mjData* d, int arm, const Eigen::Isometry3d& needle) const;
  struct Geom {
    int id = -1;
    int jaw_arm = 0;  // 1 or 2 for a jaw of that arm
  };
  std::vector<Geom> geoms_;
  std::array<int, 2> tip_site_{-1, -1};
  std::array<double, 2> jaw_length_{0, 0};
  std::vector<Eigen::Vector3d> wire_;  // the wire's axis in the needle's frame, 0.5 mm apart
};

}  // namespace nr
