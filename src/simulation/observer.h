// Owns how the simulation hands a look at the needle to whoever decides: an Observer is given the
// instant as it really is (the simulation's data, the holder, the grasp it really holds) and
// returns an Observation, the only thing the closed loop receives. Today's is the oracle: the
// true grasp with a drawn slide and roll (INTERFACES.md, "Observation"); the endoscope's
// pictures are another. The observer keeps every look with the truth beside it, for the report.
#pragma once

#include <string>
#include <vector>

#include "scene/scene_model.h"
#include "simulation/grasp_noise.h"
#include "simulation/observation.h"

namespace nr {

// The truth a look is taken of.
struct LookAt {
  const mjData* d = nullptr;
  const SceneModel* scene = nullptr;
  int arm = 0;
  Pose true_grasp = Pose::Identity();  // the needle in arm's tool tip, as it really is
  Pose expected = Pose::Identity();    // the grasp the closure was meant to make
  // The first look of a belief: after a closure, at the start, or a look that starts over.
  bool afresh = true;
};

// One look as it was: the observation and the truth it estimated.
struct LookRecord {
  LookRecord(const Observation& look, const LookAt& at)
      : o(look), truth(at.true_grasp), expected(at.expected), afresh(at.afresh) {}
  Observation o;
  Pose truth = Pose::Identity();
  Pose expected = Pose::Identity();  // the grasp the closure meant
  bool afresh = true;
  // What the observer itself says of the look: its fit's residual (pixels; 0 for the oracle) and
  // its time (s), and why it was not seen.
  double residual_px = 0, time_s = 0;
  std::string why_not;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual Observation observe(const LookAt& at) = 0;
  // Every look so far, in order.
  const std::vector<LookRecord>& looks() const { return looks_; }

 protected:
  std::vector<LookRecord> looks_;
};

// The truth composed with a slide and roll drawn from the observer's stream (--observe-noise).
class OracleObserver : public Observer {
 public:
  OracleObserver(const NoiseSettings& settings, unsigned seed)
      : draws_(settings, seed),
        sigma_slide_m_(settings.observe_mm / 1000),
        sigma_roll_rad_(settings.observe_deg * kDegToRad) {}
  Observation observe(const LookAt& at) override;

 private:
  ObservationDraws draws_;
  double sigma_slide_m_, sigma_roll_rad_;  // each look's error, drawn independently
};

}  // namespace nr
