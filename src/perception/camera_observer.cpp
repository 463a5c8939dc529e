#include "perception/camera_observer.h"

#include <algorithm>
#include <chrono>

#include "scene/scene_query.h"

namespace nr {

TrackerLimits trackerLimitsFor(const NoiseSettings& noise) {
  TrackerLimits l;
  // The prior is the closure's spread, never below what the tracker itself resolves.
  l.prior_slide_m = std::max(noise.grasp_mm / 1000, CameraObserver::kSlideSigmaFloorM);
  l.prior_roll_rad = std::max(noise.grasp_deg * kDegToRad, CameraObserver::kRollSigmaFloorRad);
  // The search covers six spreads, and a perturbation's roll with room to spare.
  l.slide_range_m = std::max(l.slide_range_m, 6 * l.prior_slide_m);
  l.roll_range_rad = std::max(l.roll_range_rad, 6 * l.prior_roll_rad);
  if (noise.perturbation_rad) {
    l.prior_roll_rad = std::max(l.prior_roll_rad, *noise.perturbation_rad);
    l.roll_range_rad = std::max(l.roll_range_rad, *noise.perturbation_rad + l.roll_range_rad);
  }
  return l;
}

CameraObserver::CameraObserver(std::shared_ptr<const SceneModel> scene,
                               const CameraSettings& camera, const NoiseSettings& noise,
                               unsigned seed)
    : camera_(scene, camera.width, camera.height, camera.noise_sigma, seed),
      tracker_(scene, camera.width, camera.height, trackerLimitsFor(noise)),
      // A grasp not seen is the grasp meant, as uncertain as a closure makes it (never exact:
      // the loop must not take it for a measurement).
      prior_slide_m_(std::max(noise.grasp_mm / 1000, kSlideSigmaM)),
      prior_roll_rad_(std::max(noise.grasp_deg * kDegToRad, kRollSigmaRad)),
      pictures_(camera.pictures) {}

Observation CameraObserver::observe(const LookAt& at) {
  const auto t0 = std::chrono::steady_clock::now();
  StereoPair pictures = camera_.take(at.d);
  if (pictures_) pictures_(pictures, at.d);
  const GraspEstimate e =
      tracker_.estimate(pictures, readArms(*at.scene, at.d->qpos), at.arm, at.expected);
  Observation o;
  o.arm = at.arm;
  o.t = at.d->time;
  o.seen = e.seen;
  o.grasp = e.seen ? e.grasp : at.expected;
  o.slide_sigma_m = e.seen ? kSlideSigmaM : prior_slide_m_;
  o.roll_sigma_rad = e.seen ? kRollSigmaRad : prior_roll_rad_;
  LookRecord r(o, at);
  r.residual_px = e.residual_px;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.why_not = e.why_not;
  looks_.push_back(r);
  return o;
}

}  // namespace nr
