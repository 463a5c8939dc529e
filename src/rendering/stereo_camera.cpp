#include "rendering/stereo_camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nr {

void addSensorNoise(Image& image, double sigma, std::mt19937_64& rng) {
  if (sigma <= 0) return;
  std::normal_distribution<double> noise(0.0, sigma);
  for (uint8_t& c : image.rgb)
    c = static_cast<uint8_t>(std::clamp(std::lround(c + noise(rng)), 0L, 255L));
}

StereoCamera::StereoCamera(std::shared_ptr<const SceneModel> scene, int width, int height,
                           double noise_sigma, unsigned seed)
    : renderer_(scene, width, height), noise_sigma_(noise_sigma), rng_(seed) {
  // The endoscope's own light is at the lens: the shadows it casts fall behind what casts them.
  // The pictures the tracker sees are drawn without the scene's other lights' shadows, which
  // would cost 2.5x the time of a frame.
  renderer_.setShadows(false);
  if (!std::isfinite(noise_sigma) || noise_sigma < 0)
    throw std::invalid_argument("the sensor noise must be a finite sigma >= 0");
  for (const char* name : {kLeftCamera, kRightCamera})
    if (mj_name2id(scene->model(), mjOBJ_CAMERA, name) < 0)
      throw std::invalid_argument(std::string("the scene has no camera named ") + name +
                                  " (the stereo endoscope)");
}

StereoPair StereoCamera::take(const mjData* d) {
  StereoPair p{renderer_.render(d, kLeftCamera), renderer_.render(d, kRightCamera)};
  addSensorNoise(p.left, noise_sigma_, rng_);
  addSensorNoise(p.right, noise_sigma_, rng_);
  return p;
}

}  // namespace nr
