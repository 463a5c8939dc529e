#include <gtest/gtest.h>

#include <cmath>

#include "grasps/grasp_capture.h"
#include "hidden_needle.h"
#include "io/paths.h"
#include "pipeline/pipeline.h"
#include "scene/scene_query.h"
#include "scene_fixture.h"
#include "simulation/grasp_noise.h"
#include "simulation/monitor.h"
#include "tasks/goals.h"
#include "tasks/stitch/stitch_bench.h"
#include "tasks/stitch/stitch_task.h"
#include "tasks/suture/suture_bench.h"
#include "tasks/suture/suture_goal.h"
#include "tasks/suture/suture_task.h"
#include "uncertainty/belief.h"
#include "world/problem_generator.h"

namespace nr {
namespace {

constexpr double kDeg = 0.017453292519943295;

// The aimed grasp's needle moved by `offset` in the tool-tip frame.
Pose shifted(const Grasp& g, const Eigen::Vector3d& offset) {
  Pose p = g.needle_in_tip;
  p.translation() += offset;
  return p;
}

// The wire leaves the jaws along tip x, so tip y is across the jaws.
TEST(Capture, AWireHalfAMillimetreInsideTheWindowIsCaught) {
  const Grasp& g = GraspSet::paper()[10];
  EXPECT_TRUE(capturedGrasp(g, shifted(g, Eigen::Vector3d(0, 0.0005, 0))).has_value());
  EXPECT_TRUE(capturedGrasp(g, shifted(g, Eigen::Vector3d(0, 0.001, 0))).has_value());
}

TEST(Capture, AWireJustOutsideTheWindowIsAMiss) {
  const Grasp& g = GraspSet::paper()[10];
  EXPECT_FALSE(capturedGrasp(g, shifted(g, Eigen::Vector3d(0, 0.00151, 0))).has_value());
  EXPECT_FALSE(capturedGrasp(g, shifted(g, Eigen::Vector3d(0, 0, 0.002))).has_value());
  // In reach but crossing the jaws at 35 deg (the window is 30 deg).
  Pose crossed = g.needle_in_tip;
  const Eigen::Vector3d jaw = jawPoint(g);
  crossed = Eigen::Translation3d(jaw) * Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d::UnitZ()) *
            Eigen::Translation3d(-jaw) * crossed;
  EXPECT_FALSE(capturedGrasp(g, crossed).has_value());
}

// The needle turned 10 deg in its plane about its tail (the swage, arc angle 0): the base stays,
// the tip (arc angle pi, the far end of the 24 mm chord) moves 2 x 24 mm x sin 5 deg.
TEST(Capture, ATurnAboutTheTailMovesTheTipAndNotTheBase) {
  const Eigen::Vector3d tail(kNeedleRadius, 0, 0);
  const Pose turned = Eigen::Translation3d(tail) *
                      Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ()) *
                      Eigen::Translation3d(-tail);
  const NeedlePointErrors e = needlePointErrors(Pose::Identity(), turned);
  EXPECT_NEAR(e.base_m, 0, 1e-12);
  EXPECT_NEAR(e.tip_m, 2 * 2 * kNeedleRadius * std::sin(5 * kDeg), 1e-12);
  EXPECT_GT(e.middle_m, 0);
  EXPECT_LT(e.middle_m, e.tip_m);
}

TEST(Capture, TheCaughtGraspIsTheWireStraightenedIntoTheJaws) {
  const Grasp& g = GraspSet::paper()[10];
  const Eigen::Vector3d jaw = jawPoint(g);
  // 0.6 mm off across the jaws and turned 20 deg about tip z: caught, then straightened.
  const Pose off = Eigen::Translation3d(Eigen::Vector3d(0, 0.0006, 0)) * Eigen::Translation3d(jaw) *
                   Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::Translation3d(-jaw) * g.needle_in_tip;
  const std::optional<Pose> caught = capturedGrasp(g, off);
  ASSERT_TRUE(caught.has_value());
  // The jaw point is on the caught wire (to rounding), and the wire there runs along the jaws
  // as the aimed grasp's does.
  const Eigen::Vector3d in_needle = caught->inverse() * jaw;
  EXPECT_NEAR(in_needle.head<2>().norm(), kNeedleRadius, 1e-12);
  EXPECT_NEAR(in_needle.z(), 0, 1e-12);
  const double t = std::atan2(in_needle.y(), in_needle.x()), t0 = g.params.arc;
  const Eigen::Vector3d along = caught->linear() * Eigen::Vector3d(-std::sin(t), std::cos(t), 0);
  const Eigen::Vector3d aimed =
      g.needle_in_tip.linear() * Eigen::Vector3d(-std::sin(t0), std::cos(t0), 0);
  EXPECT_NEAR(along.dot(aimed), 1.0, 1e-12);
  // So it is the aimed grasp slid along the wire (the wire crossed the jaw point about
  // 0.6 mm / tan 20 deg away) with the needle plane turned by a fraction of a degree (the
  // jaws turn the tangent of another point of the arc onto theirs).
  const GraspDifference d = graspDifference(g.needle_in_tip, *caught);
  EXPECT_LT(d.slide_m, 0.003);
  EXPECT_LT(d.roll_rad, 0.5 * kDeg);
  EXPECT_EQ(d.sector, g.sector);
}

TEST(GraspError, ASlideAndARollAreMeasuredBackAsThemselves) {
  const Pose g = GraspSet::paper()[30].needle_in_tip;
  const GraspDifference d = graspDifference(g, offsetGrasp(g, 0.0005, 2 * kDeg));
  EXPECT_NEAR(d.slide_m, 0.0005, 1e-12);
  EXPECT_NEAR(d.roll_rad, 2 * kDeg, 1e-9);
}

TEST(NoiseDraws, AreTheSameForOneSeedAndDifferForAnother) {
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = 0.5;
  s.grasp_deg = 2.5;
  ClosureDraws a(s, 7), b(s, 7), c(s, 8);
  ObservationDraws oa(s, 7), ob(s, 7);
  for (int i = 0; i < 5; ++i) {
    const auto da = a.closure(i, false), db = b.closure(i, false), dc = c.closure(i, false);
    EXPECT_EQ(da, db);
    EXPECT_NE(da, dc);
    EXPECT_EQ(oa.observation(), ob.observation());
  }
  // The two streams of one seed share no draws: with the same spread for both, one stream's
  // draws would repeat the other's.
  s.observe_mm = s.grasp_mm;
  s.observe_deg = s.grasp_deg;
  ClosureDraws d(s, 7);
  ObservationDraws e(s, 7);
  for (int i = 0; i < 3; ++i) EXPECT_NE(d.closure(i, false), e.observation());
}

TEST(NoiseSettings, RefuseWhatTheFlagsCannotMean) {
  NoiseFlags f;
  f.grasp_noise = "0.5";
  EXPECT_THROW(noiseSettings(f), InputError);
  f.grasp_noise = "-1,2";
  EXPECT_THROW(noiseSettings(f), InputError);
  f.grasp_noise = "nan,2";
  EXPECT_THROW(noiseSettings(f), InputError);
  NoiseFlags open;
  open.open_loop = true;
  EXPECT_THROW(noiseSettings(open), InputError);  // nothing to run open-loop
  NoiseFlags ok;
  ok.grasp_noise = "0.5,2.5";
  const NoiseSettings s = noiseSettings(ok);
  EXPECT_TRUE(s.on);
  EXPECT_TRUE(s.closed_loop);
  EXPECT_DOUBLE_EQ(s.observe_mm, 0.3);
  EXPECT_FALSE(noiseSettings(NoiseFlags{}).on);
}

class UnderNoise : public SceneFixture {
 protected:
  PipelineRun runPaperExample(const NoiseSettings& noise, const PipelineHooks& hooks = {}) {
    Pipeline pipeline(ctx(), PlannerConfig::defaults());
    pipeline.setNoise(noise);
    return pipeline.run(readProblem(defaultProblemPath()), "s", hooks);
  }
  static NoiseSettings perturbation(bool closed_loop) {
    NoiseSettings s;
    s.on = true;
    s.perturbation_rad = 0.5;
    s.closed_loop = closed_loop;
    return s;
  }
};

// The reference's test: every closure but the first and last rolls the needle by 0.5 rad.
TEST_F(UnderNoise, APerturbedRunPassesClosedLoopAndFailsWithoutReplanning) {
  const PipelineRun closed = runPaperExample(perturbation(true));
  ASSERT_TRUE(closed.uncertainty.has_value());
  EXPECT_TRUE(closed.verified()) << closed.firstFailure();
  EXPECT_GE(closed.uncertainty->replans, 1);
  EXPECT_FALSE(closed.uncertainty->dropped);
  PipelineHooks no_replanning;
  no_replanning.may_replan = [] { return false; };
  const PipelineRun held = runPaperExample(perturbation(true), no_replanning);
  EXPECT_FALSE(held.verified());
  EXPECT_EQ(held.uncertainty->replans, 0);
}

TEST_F(UnderNoise, OpenLoopAMissDropsTheNeedleAndTheVerifierSaysSo) {
  const PipelineRun open = runPaperExample(perturbation(false));
  ASSERT_TRUE(open.uncertainty.has_value());
  EXPECT_GE(open.uncertainty->misses, 1);
  EXPECT_TRUE(open.uncertainty->dropped);
  ASSERT_TRUE(open.verdict.has_value());
  EXPECT_FALSE(open.verdict->verified);
  bool said = false;
  for (const std::string& f : open.verdict->failures)
    said = said || f.rfind("no gripper held the needle", 0) == 0;
  EXPECT_TRUE(said);
}

// Rolls of 6 deg (s.d.) at every closure: with seed 1 the last one lands 7 deg off the goal
// grasp. Open loop that fails the final check along the wire; closed loop regrasps once and
// ends within it.
TEST_F(UnderNoise, ALastClosureOutsideToleranceFailsOpenLoopAndIsCorrectedClosedLoop) {
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = 0.2;
  s.grasp_deg = 6;
  s.seed = 1;
  s.closed_loop = false;
  const PipelineRun open = runPaperExample(s);
  ASSERT_TRUE(open.verdict.has_value());
  bool said = false;
  for (const std::string& f : open.verdict->failures)
    said = said || (f.rfind("final grasp is off the goal grasp", 0) == 0 &&
                    f.find("deg of roll") != std::string::npos);
  EXPECT_TRUE(said);
  EXPECT_GT(open.uncertainty->final_grasp_error_deg, 5);
  s.closed_loop = true;
  const PipelineRun closed = runPaperExample(s);
  EXPECT_TRUE(closed.verified()) << closed.firstFailure();
  EXPECT_GE(closed.uncertainty->corrections, 1);
  EXPECT_LE(closed.uncertainty->final_grasp_error_deg, 5);
}

// A belief 1.2 mm / 8 deg off (observation noise far past a tracker's) sends receivers to close
// beside the wire: each miss is backed off and the handoff replanned, and the run still ends
// in the goal grasp. Seed 2 gives three misses in this run (fixed draws, one planner thread).
TEST_F(UnderNoise, AMissIsBackedOffAndRetriedNotAFailure) {
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = s.grasp_deg = 0.1;
  s.observe_mm = 1.2;
  s.observe_deg = 8;
  s.seed = 2;
  const PipelineRun r = runPaperExample(s);
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_GE(r.uncertainty->misses, 1);
  EXPECT_FALSE(r.uncertainty->dropped);
  EXPECT_TRUE(r.verified()) << r.firstFailure();
}

TEST_F(UnderNoise, GraspNoiseClosedLoopEndsInTheGoalGraspAndReportsWhatItDid) {
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = 0.5;
  s.grasp_deg = 2.5;
  const PipelineRun r = runPaperExample(s);
  EXPECT_TRUE(r.verified()) << r.firstFailure();
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_GE(r.uncertainty->closures, 4);  // the start and three handoffs at least
  EXPECT_LE(r.uncertainty->final_grasp_error_mm, 1.0);
  EXPECT_GT(r.uncertainty->max_belief_error_mm, 0);
  const Report rep = r.report();
  ASSERT_TRUE(rep.section("uncertainty"));
  // Noise off: no section, and the report is the one without the model.
  const PipelineRun off = runPaperExample(NoiseSettings{});
  EXPECT_FALSE(off.uncertainty.has_value());
  EXPECT_FALSE(off.report().section("uncertainty"));
}

// Whatever hides the needle where it starts (smoke, a fold of tissue; the tracker's instrument
// masks know nothing of it): the start's look is refused, and the loop takes the holder to where
// the camera expects to see the needle and back, sees the grasp there, and ends in the goal grasp.
// Without the detour the start's grasp would stay the one meant, unseen.
TEST_F(UnderNoise, ANeedleHiddenWhereItStartsIsLookedAtFromElsewhere) {
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = 0.5;
  s.grasp_deg = 2.5;
  s.observer = ObserverKind::kCamera;
  OffscreenRenderer r(scene_, s.camera_width, s.camera_height);
  std::optional<Eigen::Vector3d> hidden_at;
  PipelineHooks hooks;
  hooks.pictures = [&](StereoPair& p, const mjData* d) {
    const Eigen::Vector3d at = bodyPose(d, scene_->needleBody()).translation();
    if (!hidden_at) hidden_at = at;
    if ((at - *hidden_at).norm() <= 0.003) test::hideNeedle(r, *scene_, d, p);
  };
  const PipelineRun run = runPaperExample(s, hooks);
  ASSERT_TRUE(run.uncertainty.has_value());
  const UncertaintyReport& u = *run.uncertainty;
  EXPECT_GE(u.detours, 1);
  // The looks at the start holder are refused until a detour's far end shows its grasp: without
  // one, it is never seen (the next looks are at the other arm, after the first handoff).
  ASSERT_FALSE(u.observations.empty());
  EXPECT_FALSE(u.observations[0].seen);
  size_t seen = 0;
  while (seen < u.observations.size() && !u.observations[seen].seen) ++seen;
  ASSERT_LT(seen, u.observations.size());
  EXPECT_EQ(u.observations[seen].arm, u.observations[0].arm);
  EXPECT_GT(u.observations[seen].t, 0);
  EXPECT_LT(u.observations[seen].tip_error_mm, 0.5);
  EXPECT_TRUE(run.verified()) << run.firstFailure();
}

// regrasp-bench --stitch's trial 15 (seed 1): the last handoff ends at the pre-drive pose, so
// the drive made for the believed grasp replaces one due to begin at that very step. The
// stitch checks must judge the drive that ran, once.
TEST(UnderNoiseStitch, ADriveMadeForTheBelievedGraspReplacesThePlannedOne) {
  const World world(SceneModel::load(sutureScenePath()), GraspSet::paper());
  Problem problem = drawStitch(world, ProblemGenerator::trialSeed(1, 0, 15));
  problem.file = "stitch trial 15";
  NoiseSettings s;
  s.on = true;
  s.grasp_mm = 0.5;
  s.grasp_deg = 2.5;
  Pipeline pipeline(world, PlannerConfig::defaults());
  pipeline.setNoise(s);
  const PipelineRun r = pipeline.run(problem, "s");
  ASSERT_TRUE(r.verdict.has_value());
  ASSERT_TRUE(r.uncertainty.has_value());
  EXPECT_GE(r.uncertainty->replans, 1);
  const std::vector<DriveMeasure> drives = dynamic_cast<const StitchRun&>(*r.task).measured();
  EXPECT_EQ(drives.size(), 1u);
  EXPECT_TRUE(r.verified()) << r.firstFailure();
  EXPECT_LE(drives.front().entry_error_mm, 1.0);
  EXPECT_LE(drives.front().exit_error_mm, 1.0);
}

// Looks at one grasp, weighed by the precision each states: two equally precise looks either side
// of the truth meet on it, the mean's error shrinks by sqrt(2), and an exact look decides alone.
TEST(Belief, LooksAtOneGraspAreFusedByTheirPrecision) {
  const Grasp& g = GraspSet::paper()[10];
  const auto look = [&](double slide_mm, double roll_deg, double sigma_mm, double sigma_deg) {
    Observation o;
    o.arm = 1;
    o.grasp = offsetGrasp(g.needle_in_tip, slide_mm / 1000, roll_deg * kDeg);
    o.slide_sigma_m = sigma_mm / 1000;
    o.roll_sigma_rad = sigma_deg * kDeg;
    return o;
  };
  const FusedGrasp one = fuseLooks({look(0.4, 3, 0.3, 2)});
  // A slide alone, or a roll alone, either way: turns about one axis, whose mean is the truth to
  // rounding (1e-12 m; 1e-7 rad, as near as an angle from its cosine is known).
  for (const auto& [slide, roll] : {std::make_pair(0.4, 0.0), std::make_pair(0.0, 3.0)}) {
    const FusedGrasp two = fuseLooks({look(slide, roll, 0.3, 2), look(-slide, -roll, 0.3, 2)});
    const GraspDifference d = graspDifference(g.needle_in_tip, two.grasp);
    EXPECT_LT(d.slide_m, 1e-12);
    EXPECT_LT(d.roll_rad, 1e-7);
    EXPECT_NEAR(two.point_sigma_m, one.point_sigma_m / std::sqrt(2.0), 1e-15);
  }
  // Both: the slide turns the roll's axis by 0.4 / 12 rad, so the mean is off by their product,
  // 0.1 deg at most (a twentieth of the observation error).
  const FusedGrasp both = fuseLooks({look(0.4, 3, 0.3, 2), look(-0.4, -3, 0.3, 2)});
  const GraspDifference d = graspDifference(g.needle_in_tip, both.grasp);
  EXPECT_LT(d.slide_m, 1e-5);
  EXPECT_LT(d.roll_rad, 0.1 * kDeg);
  // 0.3 mm along the wire and 2 deg about it, worst at the needle's diameter from the wire.
  EXPECT_NEAR(one.point_sigma_m, std::hypot(0.0003, 2 * kNeedleRadius * 2 * kDeg), 1e-15);
  const FusedGrasp exact = fuseLooks({look(0.4, 3, 0.3, 2), look(0.1, 1, 0, 0)});
  EXPECT_EQ(exact.point_sigma_m, 0);
  EXPECT_TRUE(exact.grasp.isApprox(look(0.1, 1, 0, 0).grasp));
  // The belief: a closure's look forgets the looks before it.
  Belief b(GraspSet::paper());
  b.observed(look(0.4, 3, 0.3, 2));
  b.lookedAgain(look(-0.4, -3, 0.3, 2));
  EXPECT_EQ(b.looks(1), 2);
  b.observed(look(0.4, 3, 0.3, 2));
  EXPECT_EQ(b.looks(1), 1);
  EXPECT_DOUBLE_EQ(b.pointSigma(1), one.point_sigma_m);
}

// A look that did not see the grasp: after a closure it leaves the grasp meant with the closure's
// spread; looked again it adds nothing; the first look that sees replaces it.
TEST(Belief, ALookThatSeesNothingLeavesTheGraspMeant) {
  const Grasp& g = GraspSet::paper()[10];
  Observation unseen;
  unseen.arm = 2;
  unseen.seen = false;
  unseen.grasp = g.needle_in_tip;
  unseen.slide_sigma_m = 0.0005;
  unseen.roll_sigma_rad = 2.5 * kDeg;
  Belief b(GraspSet::paper());
  b.observed(unseen);
  EXPECT_FALSE(b.seen(2));
  EXPECT_TRUE(b.of(2)->isApprox(g.needle_in_tip));
  const double prior = b.pointSigma(2);
  b.lookedAgain(unseen);
  EXPECT_EQ(b.looks(2), 1);
  EXPECT_EQ(b.pointSigma(2), prior);
  Observation seen = unseen;
  seen.seen = true;
  seen.grasp = offsetGrasp(g.needle_in_tip, 0.0004, 2 * kDeg);
  seen.slide_sigma_m = 0.00025;
  seen.roll_sigma_rad = 1.3 * kDeg;
  b.lookedAgain(seen);
  EXPECT_TRUE(b.seen(2));
  EXPECT_EQ(b.looks(2), 1);
  EXPECT_TRUE(b.of(2)->isApprox(seen.grasp));
  EXPECT_LT(b.pointSigma(2), prior);
}

// The running-suture example's first two throws under grasp noise.
class UnderNoiseSuture : public SceneFixtureOf<sutureScenePath> {
 protected:
  static Problem twoThrows() {
    Problem p = readProblem(sourceDir() + "/scenes/problems/running_suture_example.json");
    auto g = std::make_shared<SutureGoal>(p.goalAs<SutureGoal>());
    g->throws.resize(2);
    g->wound.reset();
    p.goal = g;
    return p;
  }
  PipelineRun run(bool closed_loop, const PipelineHooks& hooks = {}) const {
    NoiseSettings s;
    s.on = true;
    s.grasp_mm = 0.5;
    s.grasp_deg = 2.5;
    s.seed = 1;
    s.closed_loop = closed_loop;
    Pipeline pipeline(ctx(), PlannerConfig::defaults());
    pipeline.setNoise(s);
    return pipeline.run(twoThrows(), "scenes/suture_pad.xml", hooks);
  }
  static bool says(const PipelineRun& r, const std::string& what) {
    for (const std::string& f : r.verdict->failures)
      if (f.find(what) != std::string::npos) return true;
    return false;
  }
};

// With the default observation error (0.3 mm, 2 deg) and seed 1, the plan run unchanged drives
// the first throw's tip 1.1 mm beside its entry. Closed loop, each drive made for its driver's
// belief, looked at again until precise, every throw lands within 1 mm.
TEST_F(UnderNoiseSuture, TwoThrowsVerifyClosedLoopAndMissTheEntryOpenLoop) {
  const PipelineRun closed = run(true);
  ASSERT_TRUE(closed.uncertainty.has_value());
  EXPECT_TRUE(closed.verified()) << closed.firstFailure();
  EXPECT_GE(closed.uncertainty->replans, 1);
  EXPECT_GT(closed.uncertainty->looks, closed.uncertainty->closures);
  const std::vector<DriveMeasure> drives = dynamic_cast<const SutureRun&>(*closed.task).measured();
  ASSERT_EQ(drives.size(), 2u);
  for (const DriveMeasure& d : drives) {
    EXPECT_LE(d.entry_error_mm, 1.0);
    EXPECT_LE(d.exit_error_mm, 1.0);
  }
  const PipelineRun open = run(false);
  ASSERT_TRUE(open.verdict.has_value());
  EXPECT_FALSE(open.verified());
  EXPECT_TRUE(says(open, "misses the entry point")) << open.firstFailure();
}

// Refuses the first weld while the plan has the needle in the tissue: the puller's closure on the
// tip of the first throw.
class MissTheFirstTip : public FaultHook {
 public:
  void command(const mjData*, const SceneModel&, const TrajectorySample& planned,
               ArmCommand*) override {
    in_tissue_ = planned.needle_in_tissue;
  }
  bool weldEngages(int, double) override {
    if (!in_tissue_ || missed) return true;
    missed = true;
    return false;
  }
  bool missed = false;

 private:
  bool in_tissue_ = false;
};

// The puller misses the tip: it backs off while the driver holds the needle in the tissue, and
// takes the tip again where a fresh look at the driver puts it. Open loop the driver lets go of a
// needle nobody holds.
TEST_F(UnderNoiseSuture, AMissedTipIsBackedOffInTheTissueAndTakenAgain) {
  MissTheFirstTip closed_miss;
  PipelineHooks hooks;
  hooks.faults = &closed_miss;
  const PipelineRun closed = run(true, hooks);
  EXPECT_TRUE(closed_miss.missed);
  ASSERT_TRUE(closed.uncertainty.has_value());
  EXPECT_EQ(closed.uncertainty->misses, 1);
  EXPECT_FALSE(closed.uncertainty->dropped);
  EXPECT_TRUE(closed.verified()) << closed.firstFailure();
  MissTheFirstTip open_miss;
  hooks.faults = &open_miss;
  const PipelineRun open = run(false, hooks);
  EXPECT_TRUE(open_miss.missed);
  ASSERT_TRUE(open.verdict.has_value());
  EXPECT_FALSE(open.verified());
}

}  // namespace
}  // namespace nr
