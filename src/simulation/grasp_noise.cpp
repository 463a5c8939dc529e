#include "simulation/grasp_noise.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/input_error.h"
#include "kinematics/se3.h"

namespace nr {
namespace {

// The observer's stream is the world's seed moved by a large odd constant, so that the two
// streams of one seed share no draws.
constexpr unsigned long long kObserverStream = 0x9E3779B97F4A7C15ull;

}  // namespace

std::pair<double, double> parseNoisePair(const std::string& text) {
  std::istringstream in(text);
  double s = 0, r = 0;
  char comma = 0;
  if (!(in >> s >> comma >> r) || comma != ',' || !(in >> std::ws).eof())
    throw std::invalid_argument("'" + text + "' is not two numbers 'mm,deg'");
  if (!std::isfinite(s) || !std::isfinite(r) || s < 0 || r < 0)
    throw std::invalid_argument("'" + text + "' must be two finite numbers >= 0");
  if (s > 12 || r > 180)
    throw std::invalid_argument("'" + text + "' is beyond the needle (at most 12 mm, 180 deg)");
  return {s, r};
}

namespace {

// "WxH", each side a whole number in [16, 4096].
std::pair<int, int> parseCameraSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 16 ||
      h < 16 || w > 4096 || h > 4096)
    throw InputError(
        "--camera-size", "",
        "must be WxH, each a whole number of pixels in [16, 4096], not \"" + text + "\"");
  return {w, h};
}

// The observer the flags choose under noise, and the camera's settings.
void cameraSettings(const NoiseFlags& f, NoiseSettings& s) {
  if (f.observer && *f.observer != "oracle" && *f.observer != "camera")
    throw InputError("--observer", "", "must be oracle or camera, not \"" + *f.observer + "\"");
  const bool camera = f.observer ? *f.observer == "camera" : !f.observe_noise;
  s.observer = camera ? ObserverKind::kCamera : ObserverKind::kOracle;
  if (camera && f.observe_noise)
    throw InputError("--observe-noise", "", "applies only with --observer oracle");
  if (!camera && (f.camera_size || f.camera_noise))
    throw InputError(f.camera_size ? "--camera-size" : "--camera-noise", "",
                     "applies only with --observer camera");
  if (f.camera_size) std::tie(s.camera_width, s.camera_height) = parseCameraSize(*f.camera_size);
  if (f.camera_noise) {
    if (!std::isfinite(*f.camera_noise) || *f.camera_noise < 0 || *f.camera_noise > 64)
      throw InputError("--camera-noise", "", "must be a sigma in [0, 64] on the 0-255 scale");
    s.camera_noise = *f.camera_noise;
  }
}

}  // namespace

NoiseSettings noiseSettings(const NoiseFlags& f) {
  NoiseSettings s;
  s.on = f.grasp_noise || f.perturbation_rad;
  if (f.grasp_noise && f.perturbation_rad)
    throw InputError("--grasp-perturbation", "", "does not apply with --grasp-noise");
  auto pair = [](const std::string& flag, const std::string& text) {
    try {
      return parseNoisePair(text);
    } catch (const std::invalid_argument& e) {
      throw InputError(flag, "", e.what());
    }
  };
  if (f.grasp_noise) std::tie(s.grasp_mm, s.grasp_deg) = pair("--grasp-noise", *f.grasp_noise);
  if (f.perturbation_rad) {
    const double x = *f.perturbation_rad;
    if (!std::isfinite(x) || x < 0 || x > 3.14159265358979323846)
      throw InputError("--grasp-perturbation", "", "must be a roll in [0, pi] rad");
    s.perturbation_rad = x;
  }
  for (const auto& [flag, given] : {std::make_pair("--observe-noise", f.observe_noise.has_value()),
                                    std::make_pair("--noise-seed", f.seed.has_value()),
                                    std::make_pair("--open-loop", f.open_loop),
                                    std::make_pair("--observer", f.observer.has_value()),
                                    std::make_pair("--camera-size", f.camera_size.has_value()),
                                    std::make_pair("--camera-noise", f.camera_noise.has_value())})
    if (given && !s.on)
      throw InputError(flag, "", "applies only with --grasp-noise or --grasp-perturbation");
  if (f.observe_noise)
    std::tie(s.observe_mm, s.observe_deg) = pair("--observe-noise", *f.observe_noise);
  s.seed = f.seed;
  s.closed_loop = !f.open_loop;
  if (s.on) cameraSettings(f, s);
  return s;
}

ClosureDraws::ClosureDraws(const NoiseSettings& settings, unsigned seed)
    : settings_(settings), rng_(seed) {}

std::pair<double, double> ClosureDraws::closure(int index, bool last) {
  if (settings_.perturbation_rad) {
    if (index == 0 || last) return {0, 0};
    const bool plus = (rng_() & 1u) != 0;
    return {0, plus ? *settings_.perturbation_rad : -*settings_.perturbation_rad};
  }
  const double slide = unit_(rng_) * settings_.grasp_mm * 1e-3;
  const double roll = unit_(rng_) * settings_.grasp_deg * kDegToRad;
  return {slide, roll};
}

ObservationDraws::ObservationDraws(const NoiseSettings& settings, unsigned seed)
    : settings_(settings), rng_(seed ^ kObserverStream) {}

std::pair<double, double> ObservationDraws::observation() {
  const double slide = unit_(rng_) * settings_.observe_mm * 1e-3;
  const double roll = unit_(rng_) * settings_.observe_deg * kDegToRad;
  return {slide, roll};
}

}  // namespace nr
