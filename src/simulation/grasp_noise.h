// Owns the grasp-error model's settings, as the flags give them, and its draws: a grasp error
// at each closure (a slide along the wire and a roll about it, or the reference's fixed
// perturbation), and an observation error, from two streams of one seed so that the world's
// draws do not depend on how often anyone looks.
#pragma once

#include <optional>
#include <random>
#include <string>

namespace nr {

// Who looks at a grasp after a closure (--observer): the oracle (the truth with a drawn error) or
// the endoscope (its stereo pictures and the needle tracker).
enum class ObserverKind { kOracle, kCamera };

struct NoiseSettings {
  bool on = false;                           // any noise flag given: nothing of this runs otherwise
  double grasp_mm = 0, grasp_deg = 0;        // --grasp-noise s,r: standard deviations
  double observe_mm = 0.3, observe_deg = 2;  // --observe-noise s,r
  std::optional<double> perturbation_rad;    // --grasp-perturbation RAD
  std::optional<unsigned> seed;              // --noise-seed (none: the problem's seed)
  bool closed_loop = true;                   // --open-loop clears it
  ObserverKind observer = ObserverKind::kOracle;  // the flags' default under noise: the camera
  int camera_width = 640, camera_height = 480;    // --camera-size WxH
  double camera_noise = 2;                        // --camera-noise, 0-255 scale per channel
  // When the belief differs from the grasp the plan assumed by more than this, replan.
  static constexpr double kReplanMm = 0.2, kReplanDeg = 1.0;
  static constexpr int kTriesPerHandoff = 3, kCorrectiveCycles = 2;
  // Before a grasp is used in the tissue, the loop looks again until its belief puts every point
  // of the needle within half the tissue tolerance (1 mm) at one standard deviation, or it has
  // looked this often.
  static constexpr double kTissueSigmaMm = 0.5;
  static constexpr int kMaxLooks = 8;
};

// "s,r" with s >= 0 mm and r >= 0 deg, both finite; throws std::invalid_argument saying why.
std::pair<double, double> parseNoisePair(const std::string& text);

// The noise flags as both tools take them, before they are checked.
struct NoiseFlags {
  std::optional<std::string> grasp_noise, observe_noise, observer, camera_size;
  std::optional<double> camera_noise;
  std::optional<double> perturbation_rad;
  std::optional<unsigned> seed;
  bool open_loop = false;
};
// The settings the flags ask for; InputError naming the flag for a bad value, for
// --grasp-noise with --grasp-perturbation, for --observe-noise, --noise-seed, --open-loop or
// --observer without a noise flag, for --observe-noise with the camera and for --camera-size or
// --camera-noise with the oracle. Under noise the observer is the camera unless --observer or
// --observe-noise (the oracle's own error) says the oracle.
NoiseSettings noiseSettings(const NoiseFlags& flags);

// The world's stream: what really happens at each closure.
class ClosureDraws {
 public:
  ClosureDraws(const NoiseSettings& settings, unsigned seed);
  // The error of closure number `index` (0: the start grasp): slide (m) and roll (rad). Under
  // the perturbation, the first and the last closure are exact and the others roll by +-RAD.
  std::pair<double, double> closure(int index, bool last);

 private:
  NoiseSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

// The observer's stream: the error of each look at a grasp.
class ObservationDraws {
 public:
  ObservationDraws(const NoiseSettings& settings, unsigned seed);
  // An observation's error: slide (m) and roll (rad).
  std::pair<double, double> observation();

 private:
  NoiseSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace nr
