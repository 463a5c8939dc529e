// Owns the observer that looks with the endoscope (--observer camera): after every closure, and
// whenever the loop asks, it takes both stereo pictures of the world as it is (with sensor
// noise) and hands them, with the arms' joints as the encoders give them, to the needle tracker.
// The loop receives the tracker's estimate; the truth stays here, beside it, for the report. It
// also tells the loop beforehand how much of a held needle it would see where.
#pragma once

#include <functional>
#include <memory>

#include "perception/needle_tracker.h"
#include "rendering/stereo_camera.h"
#include "simulation/grasp_noise.h"
#include "simulation/observer.h"

namespace nr {

struct CameraSettings {
  int width = 640, height = 480;  // --camera-size
  double noise_sigma = 2;         // --camera-noise, per channel on the 0-255 scale
  // Tests only: what the pictures go through before the tracker sees them (an occluder).
  std::function<void(StereoPair&, const mjData*)> pictures;
};

// The camera the noise settings name (--camera-size, --camera-noise).
inline CameraSettings cameraSettingsOf(const NoiseSettings& noise) {
  CameraSettings c;
  c.width = noise.camera_width;
  c.height = noise.camera_height;
  c.noise_sigma = noise.camera_noise;
  return c;
}

// The tracker's search and prior for runs under `noise`.
TrackerLimits trackerLimitsFor(const NoiseSettings& noise);

class CameraObserver : public Observer, public ViewPredictor {
 public:
  // The estimate's standard deviations as the loop weighs them: the tracker's accuracy on
  // regrasp-bench --tracking, rounded up.
  static constexpr double kSlideSigmaM = 0.00025, kRollSigmaRad = 1.3 * kDegToRad;
  // The least spread a prior has: about what the pictures resolve.
  static constexpr double kSlideSigmaFloorM = 0.0001, kRollSigmaFloorRad = 0.5 * kDegToRad;

  // `noise`: the grasp-error model's settings, whose spread is what a refused look leaves the
  // loop to believe about the grasp meant. Throws as StereoCamera and NeedleTracker do.
  CameraObserver(std::shared_ptr<const SceneModel> scene, const CameraSettings& camera,
                 const NoiseSettings& noise, unsigned seed);
  Observation observe(const LookAt& at) override;
  double visibleFraction(const ArmsState& arms, int arm, const Pose& grasp) override {
    return tracker_.visibleFraction(arms, arm, grasp);
  }

 private:
  StereoCamera camera_;
  NeedleTracker tracker_;
  double prior_slide_m_, prior_roll_rad_;
  std::function<void(StereoPair&, const mjData*)> pictures_;
};

}  // namespace nr
