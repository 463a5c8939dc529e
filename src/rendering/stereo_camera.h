// Owns the endoscope's stereo pictures as the simulation takes them: both views of the world as
// it really is (cameras endoscope_left and endoscope_right, docs/INTERFACES.md, "Seeing the
// needle") at one size, each pixel with the sensor's Gaussian noise drawn from the camera's own
// stream. What a tracker is handed; it never sees the mjData they were taken of.
#pragma once

#include <memory>
#include <random>

#include "rendering/offscreen_renderer.h"

namespace nr {

inline constexpr const char* kLeftCamera = "endoscope_left";
inline constexpr const char* kRightCamera = "endoscope_right";

struct StereoPair {
  Image left, right;
};

// Sensor noise: every channel of every pixel plus N(0, sigma) on the 0-255 scale, rounded and
// clamped. sigma 0 leaves the picture as it is.
void addSensorNoise(Image& image, double sigma, std::mt19937_64& rng);

class StereoCamera {
 public:
  // Throws as OffscreenRenderer does for a size it cannot hold, and std::invalid_argument when
  // the scene has no stereo pair or `noise_sigma` is negative or not finite.
  StereoCamera(std::shared_ptr<const SceneModel> scene, int width, int height, double noise_sigma,
               unsigned seed);
  StereoPair take(const mjData* d);
  int width() const { return renderer_.width(); }
  int height() const { return renderer_.height(); }

 private:
  OffscreenRenderer renderer_;
  double noise_sigma_;
  std::mt19937_64 rng_;
};

}  // namespace nr
