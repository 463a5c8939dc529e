// The endoscope's stereo pictures and the needle tracker: the pinhole model against what MuJoCo
// draws, the grasp found from the pictures, a needle moved 1 mm found 1 mm away, and pictures
// that cannot be trusted (an occluded needle, mirrored or swapped views) refused.
#include <gtest/gtest.h>

#include "grasps/grasp_capture.h"
#include "hidden_needle.h"
#include "perception/needle_tracker.h"
#include "rendering/stereo_camera.h"
#include "scene/scene_query.h"
#include "scene_fixture.h"
#include "world/problem_generator.h"

namespace nr {
namespace {

using PerceptionTest = SceneFixture;

// A held needle in the endoscope's view: arm, grasp meant, joints, and a world to draw it in with
// the grasp really held moved by (slide, roll) from the one meant.
struct HeldNeedle {
  int arm = 1, grasp = 0;
  WorldSample sample;
  OwnedData d;
  Pose expected = Pose::Identity(), truth = Pose::Identity();
};

HeldNeedle heldNeedleOf(const World& world, unsigned seed, double slide_m, double roll_rad) {
  ProblemGenerator gen(world, seed);
  HeldNeedle h;
  h.arm = gen.drawArm();
  const StateSpec spec = gen.drawState(h.arm, [](int) { return true; });
  h.grasp = spec.grasp;
  h.expected = world.grasps[h.grasp].needle_in_tip;
  h.truth = offsetGrasp(h.expected, slide_m, roll_rad);
  h.sample = world.holding(HeldBy{h.arm, h.grasp}, *spec.joints,
                           heldNeedle(world.base(h.arm), *spec.joints, h.truth));
  h.d = makeData(world.scene->model());
  writeSample(*world.scene, h.sample, h.d->qpos);
  return h;
}

// The noise sigma of the sensor (INTERFACES.md's default), and a fixed seed for its draws.
constexpr double kSensorSigma = 2.0;
constexpr unsigned kCameraSeed = 7;

TEST_F(PerceptionTest, ThePinholeModelPutsTheNeedleWhereMuJoCoDrawsIt) {
  const HeldNeedle h = heldNeedleOf(ctx(), 11, 0, 0);
  OffscreenRenderer r(scene_, 640, 480);
  const std::vector<int> ids = r.renderGeomIds(h.d.get(), kLeftCamera);
  const PinholeView cam = pinholeOf(*scene_, kLeftCamera, 640, 480);
  const mjModel* m = scene_->model();
  int on_needle = 0, drawn = 0;
  for (int k = 0; k < 32; ++k) {
    const double t = 3.14159265358979 * (k + 0.5) / 32;
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project(h.sample.needle * Eigen::Vector3d(kNeedleRadius * std::cos(t),
                                                              kNeedleRadius * std::sin(t), 0),
                            px));
    if (px.x() < 0 || px.y() < 0 || px.x() >= 640 || px.y() >= 480) continue;
    const int id = ids[static_cast<size_t>(px.y()) * 640 + static_cast<size_t>(px.x())];
    ++drawn;
    // The jaws may hide a few points of the wire; all others are the needle's pixels.
    if (id >= 0 && m->geom_bodyid[id] == scene_->needleBody()) ++on_needle;
  }
  EXPECT_GE(drawn, 28);
  EXPECT_GE(on_needle, drawn - 6);
}

// The instruments' silhouettes projected from the joints cover what MuJoCo draws of them (the
// wire is never looked for there), and not much more: all but 0.5% of the drawn instrument
// pixels inside (the silhouettes approximate the drawn shapes to a pixel), the silhouettes at
// most twice the drawn area (they are widened by 2 px for blended edges).
TEST_F(PerceptionTest, TheInstrumentSilhouettesCoverWhatMuJoCoDrawsOfThem) {
  NeedleTracker tracker(scene_, 640, 480);
  OffscreenRenderer r(scene_, 640, 480);
  const mjModel* m = scene_->model();
  for (unsigned seed : {11u, 12u, 13u}) {
    const HeldNeedle h = heldNeedleOf(ctx(), seed, 0, 0);
    for (bool left : {true, false}) {
      const std::vector<bool> mask = tracker.instrumentPixels(h.sample, left);
      const std::vector<int> ids = r.renderGeomIds(h.d.get(), left ? kLeftCamera : kRightCamera);
      size_t drawn = 0, covered = 0, masked = 0;
      for (size_t i = 0; i < ids.size(); ++i) {
        masked += mask[i] ? 1 : 0;
        if (ids[i] < 0) continue;
        const int body = m->geom_bodyid[ids[i]];
        bool instrument = false;
        for (int arm : {1, 2})
          for (int b : scene_->arm(arm).bodies) instrument = instrument || b == body;
        if (!instrument) continue;
        ++drawn;
        covered += mask[i] ? 1 : 0;
      }
      ASSERT_GT(drawn, 100u) << "seed " << seed;
      EXPECT_GE(covered, drawn * 995 / 1000) << "seed " << seed << (left ? " left" : " right");
      EXPECT_LE(masked, 2 * drawn) << "seed " << seed << (left ? " left" : " right");
    }
  }
}

// Tolerances: one pixel is about 0.2 mm at the needle's distance (80 mm, f = 416 px); the fit
// over some 100 points of two views is about a pixel at the needle's ends, which alone decide
// the slide. States whose needle is whole in both views (in seed 11's, an end is off the
// picture, and the slide is the prior's).
TEST_F(PerceptionTest, TheTrackerFindsTheGraspHeld) {
  StereoCamera camera(scene_, 640, 480, kSensorSigma, kCameraSeed);
  NeedleTracker tracker(scene_, 640, 480);
  for (unsigned seed : {12u, 13u, 14u, 15u}) {
    const HeldNeedle h = heldNeedleOf(ctx(), seed, 0.0007, 3 * kDegToRad);
    const GraspEstimate e = tracker.estimate(camera.take(h.d.get()), h.sample, h.arm, h.expected);
    ASSERT_TRUE(e.seen) << "seed " << seed << ": " << e.why_not;
    EXPECT_NEAR(e.slide_m, 0.0007, 0.0002) << "seed " << seed;
    EXPECT_NEAR(e.roll_rad, 3 * kDegToRad, 1.5 * kDegToRad) << "seed " << seed;
    EXPECT_LT(e.residual_px, 1.0) << "seed " << seed;
  }
}

// Seed 11's needle has an end off the picture: its slide is the prior's, and the tracker says so;
// the needles of seeds 12, 14 and 15 are whole in both views, and their slides are decided. (Seed
// 13's, seen more nearly along its ends, rises 13 px^2: a call on the safe side.)
TEST_F(PerceptionTest, TheTrackerSaysWhatThePicturesDoNotDecide) {
  StereoCamera camera(scene_, 640, 480, kSensorSigma, kCameraSeed);
  NeedleTracker tracker(scene_, 640, 480);
  const HeldNeedle cut = heldNeedleOf(ctx(), 11, 0.0007, 0);
  const GraspEstimate e =
      tracker.estimate(camera.take(cut.d.get()), cut.sample, cut.arm, cut.expected);
  ASSERT_TRUE(e.seen) << e.why_not;
  EXPECT_FALSE(e.slide_decided) << "rise " << e.slide_rise_px2 << " px^2";
  for (unsigned seed : {12u, 14u, 15u}) {
    const HeldNeedle h = heldNeedleOf(ctx(), seed, 0.0007, 0);
    const GraspEstimate w = tracker.estimate(camera.take(h.d.get()), h.sample, h.arm, h.expected);
    ASSERT_TRUE(w.seen) << w.why_not;
    EXPECT_TRUE(w.slide_decided) << "seed " << seed << ": rise " << w.slide_rise_px2 << " px^2";
  }
}

TEST_F(PerceptionTest, ANeedleMovedOneMillimetreIsSeenOneMillimetreAway) {
  StereoCamera camera(scene_, 640, 480, kSensorSigma, kCameraSeed);
  NeedleTracker tracker(scene_, 640, 480);
  const HeldNeedle at = heldNeedleOf(ctx(), 12, 0, 0);
  const HeldNeedle moved = heldNeedleOf(ctx(), 12, 0.001, 0);
  const GraspEstimate a = tracker.estimate(camera.take(at.d.get()), at.sample, at.arm, at.expected);
  const GraspEstimate b =
      tracker.estimate(camera.take(moved.d.get()), moved.sample, moved.arm, moved.expected);
  ASSERT_TRUE(a.seen && b.seen) << a.why_not << b.why_not;
  // The tail (arc angle 0 of the needle frame), as every point of the wire, moves 1 mm along it.
  EXPECT_NEAR((needleTail(b.needle) - needleTail(a.needle)).norm(), 0.001, 0.0002);
  EXPECT_NEAR(b.slide_m - a.slide_m, 0.001, 0.0002);
}

TEST_F(PerceptionTest, ANeedleHiddenFromTheEndoscopeIsRefused) {
  StereoCamera camera(scene_, 640, 480, kSensorSigma, kCameraSeed);
  NeedleTracker tracker(scene_, 640, 480);
  OffscreenRenderer r(scene_, 640, 480);
  const HeldNeedle h = heldNeedleOf(ctx(), 11, 0, 0);
  StereoPair p = camera.take(h.d.get());
  test::hideNeedle(r, *scene_, h.d.get(), p);
  const GraspEstimate e = tracker.estimate(p, h.sample, h.arm, h.expected);
  EXPECT_FALSE(e.seen);
  EXPECT_NE(e.why_not.find("too little of the wire"), std::string::npos) << e.why_not;
}

TEST_F(PerceptionTest, MirroredOrSwappedPicturesAreRefused) {
  StereoCamera camera(scene_, 640, 480, kSensorSigma, kCameraSeed);
  NeedleTracker tracker(scene_, 640, 480);
  for (unsigned seed : {11u, 12u, 13u}) {
    const HeldNeedle h = heldNeedleOf(ctx(), seed, 0, 0);
    const StereoPair p = camera.take(h.d.get());
    StereoPair mirrored = p;
    for (Image* img : {&mirrored.left, &mirrored.right})
      for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width / 2; ++x)
          for (int c = 0; c < 3; ++c)
            std::swap(img->rgb[3 * (static_cast<size_t>(y) * img->width + x) + c],
                      img->rgb[3 * (static_cast<size_t>(y) * img->width + img->width - 1 - x) + c]);
    EXPECT_FALSE(tracker.estimate(mirrored, h.sample, h.arm, h.expected).seen) << "seed " << seed;
    const StereoPair swapped{p.right, p.left};
    EXPECT_FALSE(tracker.estimate(swapped, h.sample, h.arm, h.expected).seen) << "seed " << seed;
  }
}

TEST_F(PerceptionTest, PicturesOfAnotherSizeAreRefusedAsBadInput) {
  NeedleTracker tracker(scene_, 320, 240);
  StereoCamera camera(scene_, 640, 480, 0, kCameraSeed);
  const HeldNeedle h = heldNeedleOf(ctx(), 11, 0, 0);
  EXPECT_THROW(tracker.estimate(camera.take(h.d.get()), h.sample, h.arm, h.expected),
               std::invalid_argument);
  EXPECT_THROW(StereoCamera(scene_, 640, 480, -1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace nr
