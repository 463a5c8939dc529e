// Owns seeing a held needle in the endoscope's stereo pictures: with the holder's jaws known from
// its joints, a held needle has two unknowns, the slide along the wire and the roll about it
// (docs/DESIGN.md, "Seeing the needle"). The tracker segments the wire (grey pixels; the
// instruments masked by their silhouettes projected from the joints), fits the projected arc to it
// in both views (a distance transform; a coarse grid over slide and roll, then Gauss-Newton) and
// judges the fit by its residual. It refuses to answer when it cannot see: too little of the
// wire where the arc falls, or a residual over its limit; and it says which of slide and roll the
// pictures decide. No learned model.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/plan.h"
#include "rendering/stereo_camera.h"
#include "scene/scene_model.h"

namespace nr {

// A camera of the scene as a pinhole (MuJoCo's: looking along its -z, y up, square pixels from
// fovy), in pixel coordinates with (0, 0) the top left corner of the top left pixel.
struct PinholeView {
  Eigen::Matrix3d world_from_camera = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double focal_px = 1;
  int width = 0, height = 0;
  // False for a point behind the camera.
  bool project(const Eigen::Vector3d& world, Eigen::Vector2d& pixel) const;
  // A point of the world in the camera's frame.
  Eigen::Vector3d inCamera(const Eigen::Vector3d& world) const {
    return world_from_camera.transpose() * (world - position);
  }
  // The pixel of a point in the camera's frame, ahead of the lens (c.z() < 0).
  Eigen::Vector2d imageOf(const Eigen::Vector3d& c) const {
    return {0.5 * width + focal_px * c.x() / -c.z(), 0.5 * height - focal_px * c.y() / -c.z()};
  }
};
// Throws std::invalid_argument for an unknown camera.
PinholeView pinholeOf(const SceneModel& scene, const char* camera, int width, int height);

// What the tracker made of one pair of pictures. Slide and roll are relative to the grasp it was
// told to expect; `grasp` is the needle in the holder's tool tip, `needle` in the world.
struct GraspEstimate {
  bool seen = false;
  std::string why_not;  // when not seen
  double slide_m = 0, roll_rad = 0;
  double slide_sigma_m = 0, roll_sigma_rad = 0;  // the fit's standard deviations
  // Whether the pictures alone decide each (otherwise the answer there is the prior's), by how
  // much the fit's cost over them rises a closure's spread away (px^2).
  bool slide_decided = false, roll_decided = false;
  double slide_rise_px2 = 0, roll_rise_px2 = 0;
  Pose grasp = Pose::Identity(), needle = Pose::Identity();
  double residual_px = 0;    // RMS distance of the arc's visible points to the wire's centre
  double seen_fraction = 0;  // of the arc's points in both views, those that fall on the wire
  double time_s = 0;         // the estimate's own time (segmenting, masking, fitting)
};

struct TrackerLimits {
  double slide_range_m = 0.003;  // the search: +- this about the expected grasp ...
  double roll_range_rad = 0.26;  // ... and +- this (15 deg)
  // What a closure makes of the grasp expected (the grasp-error model's spread): the prior the
  // fit falls back on where the pictures do not decide (an end of the needle hidden or off the
  // picture leaves the slide along its own circle open).
  double prior_slide_m = 0.0005, prior_roll_rad = 0.0436;  // 0.5 mm, 2.5 deg
  double min_seen_fraction = 0.3;  // fewer of the arc's points on the wire: not seen
  double max_residual_px = 1.5;    // a worse fit: not seen
};

class NeedleTracker {
 public:
  // Throws std::invalid_argument when the scene has no stereo pair.
  NeedleTracker(std::shared_ptr<const SceneModel> scene, int width, int height,
                TrackerLimits limits = {});
  // The grasp of arm `arm` (1 or 2) from `pictures`, the arms' joints and jaws `arms` (both
  // arms: either may hide the wire), near `expected` (the needle in the tool tip the plan
  // meant). Pictures of another size than the tracker's throw std::invalid_argument.
  GraspEstimate estimate(const StereoPair& pictures, const ArmsState& arms, int arm,
                         const Pose& expected);

  // A point of the fit in the needle's frame: on the needle, or on its circle past an end (at
  // `end`), where the picture must show no wire nearer than the end's rounded cap.
  struct ArcPoint {
    Eigen::Vector3d p;
    bool past = false;
    Eigen::Vector3d end;
  };
  static std::vector<ArcPoint> arcPoints();

  // The least, over both views, of the share of the needle's points of the fit that fall in the
  // picture and outside the instruments' silhouettes, held by `arm` with `grasp` (the needle in
  // its tool tip) at the joints `arms`: what the tracker expects to see before it looks.
  double visibleFraction(const ArmsState& arms, int arm, const Pose& grasp);

  // Pixels (row-major, top row first) a picture's segmentation calls wire, before masking.
  static std::vector<bool> wirePixels(const Image& picture);
  // Pixels the instruments hide in the left or right view (their silhouettes from the joints,
  // widened by the blended edge), as the fit masks them.
  std::vector<bool> instrumentPixels(const ArmsState& arms, bool left);

 private:
  struct View;
  void instrumentMasks(const ArmsState& arms, View& left, View& right);

  std::shared_ptr<const SceneModel> scene_;
  OwnedData scratch_;                  // the arms at the joints given
  std::vector<int> instrument_geoms_;  // what is drawn of the instruments: their silhouettes
  PinholeView left_, right_;
  TrackerLimits limits_;
};

}  // namespace nr
