#include "benchmark/tracking_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/stats.h"
#include "grasps/grasp_capture.h"
#include "grasps/handoff_rules.h"
#include "io/json_fields.h"
#include "scene/scene_query.h"
#include "world/problem_generator.h"

namespace nr {

namespace {

// The case number in a tracking state's generator seed (ProblemGenerator::trialSeed): the
// regrasp cases are 1-3, the stitch's 0, the suture's 4.
constexpr int kTrackingCase = 5;
// The other instrument's jaws at the needle: open, as when it comes to take it.
constexpr double kOtherJawOpen = 0.6;

struct DrawnState {
  WorldSample sample;
  int arm = 1;
  Pose expected = Pose::Identity(), truth = Pose::Identity();
  bool occluded = false;
};

// The other arm where it would hold the needle with a grasp of another sector (as at a handoff),
// jaws open; false when none of the draws reaches.
bool placeOther(const World& w, WorldSample& s, int other, int sector, std::mt19937& rng) {
  std::uniform_int_distribution<int> grasp(0, w.grasps.plannable() - 1);
  for (int k = 0; k < 64; ++k) {
    const int g = grasp(rng);
    if (w.grasps[g].sector == sector) continue;
    const IkResult ik = w.holdingJoints(other, s.needle, g);
    if (!ik.ok()) continue;
    s.joints(other) = ik.q;
    s.jawOf(other) = kOtherJawOpen;
    return true;
  }
  return false;
}

DrawnState drawTracked(const World& w, const TrackingSettings& s, int i) {
  const unsigned seed = ProblemGenerator::trialSeed(s.seed, kTrackingCase, i);
  ProblemGenerator gen(w, seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  DrawnState d;
  d.arm = gen.drawArm();
  const StateSpec spec = gen.drawState(d.arm, [](int) { return true; });
  d.expected = w.grasps[spec.grasp].needle_in_tip;
  const double slide = unit(rng) * s.grasp_mm / 1000, roll = unit(rng) * s.grasp_deg * kDegToRad;
  d.truth = offsetGrasp(d.expected, slide, roll);
  d.sample = w.holding(HeldBy{d.arm, spec.grasp}, *spec.joints,
                       heldNeedle(w.base(d.arm), *spec.joints, d.truth));
  if (i % 3 == 2)
    d.occluded = placeOther(w, d.sample, otherArm(d.arm), w.grasps[spec.grasp].sector, rng);
  return d;
}

TrackedState judged(const DrawnState& d, const GraspEstimate& e) {
  TrackedState t;
  t.arm = d.arm;
  t.occluded = d.occluded;
  t.seen = e.seen;
  t.decided = e.seen && e.slide_decided && e.roll_decided;
  t.why_not = e.why_not;
  if (!e.seen) {
    t.tip_error_mm = t.middle_error_mm = t.base_error_mm = std::nan("");
    t.slide_error_mm = t.roll_error_deg = std::nan("");
    return t;
  }
  const NeedlePointErrors p = needlePointErrors(d.truth, e.grasp);
  t.tip_error_mm = p.tip_m * 1000;
  t.middle_error_mm = p.middle_m * 1000;
  t.base_error_mm = p.base_m * 1000;
  const GraspDifference g = graspDifference(d.truth, e.grasp);
  t.slide_error_mm = g.slide_m * 1000;
  t.roll_error_deg = g.roll_rad * kRadToDeg;
  return t;
}

}  // namespace

std::vector<TrackedState> runTracking(const World& world, const TrackingSettings& s,
                                      const std::function<void(int done)>& progress) {
  StereoCamera camera(world.scene, s.camera.width, s.camera.height, s.camera.noise_sigma, s.seed);
  NoiseSettings noise;
  noise.grasp_mm = s.grasp_mm;
  noise.grasp_deg = s.grasp_deg;
  NeedleTracker tracker(world.scene, s.camera.width, s.camera.height, trackerLimitsFor(noise));
  OwnedData d = makeData(world.scene->model());
  std::vector<TrackedState> out;
  for (int i = 0; i < s.states; ++i) {
    const DrawnState st = drawTracked(world, s, i);
    writeSample(*world.scene, st.sample, d->qpos);
    const auto t0 = std::chrono::steady_clock::now();
    const GraspEstimate e = tracker.estimate(camera.take(d.get()), st.sample, st.arm, st.expected);
    TrackedState t = judged(st, e);
    t.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.index = i;
    out.push_back(t);
    if (progress) progress(i + 1);
  }
  return out;
}

namespace {

// Which states a row or a block of the results covers.
using Subset = bool (*)(const TrackedState&);
bool all(const TrackedState&) { return true; }
bool occluded(const TrackedState& t) { return t.occluded; }
bool decided(const TrackedState& t) { return t.decided; }

std::vector<double> column(const std::vector<TrackedState>& states, double TrackedState::*field,
                           Subset in) {
  std::vector<double> v;
  for (const TrackedState& t : states)
    if (t.seen && in(t)) v.push_back(t.*field);
  return v;
}

nlohmann::json spread(const std::vector<double>& v, bool with_max) {
  nlohmann::json j{{"median", finiteOrNull(quantile(v, 0.5))},
                   {"p95", finiteOrNull(quantile(v, 0.95))}};
  if (with_max) j["max"] = finiteOrNull(spreadOf(v).max);
  return j;
}

nlohmann::json errorFields(const std::vector<TrackedState>& states, Subset in) {
  int n = 0, seen = 0;
  for (const TrackedState& t : states) {
    if (!in(t)) continue;
    ++n;
    seen += t.seen ? 1 : 0;
  }
  auto col = [&](double TrackedState::*f) { return column(states, f, in); };
  return {{"states", n},
          {"seen_fraction", finiteOrNull(n ? double(seen) / n : std::nan(""))},
          {"tip_error_mm", spread(col(&TrackedState::tip_error_mm), true)},
          {"middle_error_mm", spread(col(&TrackedState::middle_error_mm), true)},
          {"base_error_mm", spread(col(&TrackedState::base_error_mm), true)},
          {"slide_error_mm", spread(col(&TrackedState::slide_error_mm), false)},
          {"roll_error_deg", spread(col(&TrackedState::roll_error_deg), false)}};
}

}  // namespace

std::string trackingResultsJson(const std::vector<TrackedState>& states) {
  nlohmann::json j{{"format", "needle-regrasp-tracking/1"}};
  j.update(errorFields(states, all));
  std::vector<double> times;
  int seen = 0, both = 0;
  for (const TrackedState& t : states) {
    times.push_back(t.time_s);
    seen += t.seen;
    both += t.decided;
  }
  j["time_s"] = spread(times, false);
  j["occluded"] = errorFields(states, occluded);
  j["decided_fraction"] = finiteOrNull(seen ? double(both) / seen : std::nan(""));
  j["decided"] = errorFields(states, decided);
  return j.dump(2) + "\n";
}

void printTracking(std::ostream& out, const std::vector<TrackedState>& states) {
  auto row = [&](const char* name, Subset in) {
    int n = 0, seen = 0;
    for (const TrackedState& t : states)
      if (in(t)) ++n, seen += t.seen ? 1 : 0;
    out << std::left << std::setw(22) << name << std::right << std::setw(6) << n << std::setw(8)
        << std::fixed << std::setprecision(1) << (n ? 100.0 * seen / n : 0) << "%";
    for (double TrackedState::*f : {&TrackedState::tip_error_mm, &TrackedState::middle_error_mm,
                                    &TrackedState::base_error_mm}) {
      const std::vector<double> v = column(states, f, in);
      out << std::setw(8) << std::setprecision(3) << quantile(v, 0.5) << std::setw(7)
          << quantile(v, 0.95);
    }
    const std::vector<double> roll = column(states, &TrackedState::roll_error_deg, in);
    out << std::setw(8) << std::setprecision(2) << quantile(roll, 0.5) << std::setw(7)
        << quantile(roll, 0.95) << "\n";
  };
  out << "needle tracking from the stereo pictures (errors of the states seen: median, p95)\n"
      << std::left << std::setw(22) << "states" << std::right << std::setw(6) << "n" << std::setw(9)
      << "seen" << std::setw(15) << "tip mm" << std::setw(15) << "middle mm" << std::setw(15)
      << "base mm" << std::setw(15) << "roll deg"
      << "\n";
  row("all", all);
  row("other arm at needle", occluded);
  row("slide and roll decided", decided);
  std::vector<double> times;
  for (const TrackedState& t : states) times.push_back(t.time_s * 1000);
  std::map<std::string, int> refused;
  for (const TrackedState& t : states)
    if (!t.seen) ++refused[t.why_not.substr(0, t.why_not.find(" ("))];
  for (const auto& [why, n] : refused) out << "not seen, " << n << "x: " << why << "\n";
  out << "time per observation (both renders and the estimate): median " << std::setprecision(1)
      << quantile(times, 0.5) << " ms, p95 " << quantile(times, 0.95) << " ms\n";
  out.unsetf(std::ios::floatfield);
}

std::string trackingSvg(const std::vector<TrackedState>& states) {
  // The cumulative distribution of each point's error over the states seen, 0 to 2 mm.
  const int left = 70, width = 560, top = 40, height = 300;
  const double max_mm = 2.0;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + width + 150 << "\" height=\""
    << top + height + 60 << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">Needle tracking error, states seen "
    << "(cumulative)</text>\n";
  for (int k = 0; k <= 4; ++k) {
    const double x = left + width * k / 4.0, y = top + height * (4 - k) / 4.0;
    o << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + height
      << "\" stroke=\"#ddd\"/><text x=\"" << x << "\" y=\"" << top + height + 18
      << "\" text-anchor=\"middle\">" << max_mm * k / 4 << " mm</text>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << 25 * k
      << "%</text>\n";
  }
  const std::pair<double TrackedState::*, const char*> series[] = {
      {&TrackedState::tip_error_mm, "#c0392b"},
      {&TrackedState::middle_error_mm, "#27ae60"},
      {&TrackedState::base_error_mm, "#2471a3"}};
  const char* names[] = {"tip", "middle", "base"};
  for (int s = 0; s < 3; ++s) {
    std::vector<double> v = column(states, series[s].first, all);
    std::sort(v.begin(), v.end());
    o << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << series[s].second
      << "\" points=\"";
    for (size_t i = 0; i < v.size(); ++i)
      o << left + width * std::min(v[i], max_mm) / max_mm << ","
        << top + height * (1 - (i + 1.0) / v.size()) << " ";
    o << "\"/>\n<text x=\"" << left + width + 12 << "\" y=\"" << top + 20 + 20 * s << "\" fill=\""
      << series[s].second << "\">" << names[s] << "</text>\n";
  }
  o << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 45
    << "\" text-anchor=\"middle\">error of the estimated needle point</text>\n</svg>\n";
  return o.str();
}

}  // namespace nr
