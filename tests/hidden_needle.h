// Owns hiding the needle from the endoscope in the tests, as smoke, blood or a fold of tissue
// would: every pixel of the needle in both stereo pictures painted the colour of the tissue
// beside it. The tracker's instrument masks know nothing of it.
#pragma once

#include <utility>
#include <vector>

#include "rendering/offscreen_renderer.h"
#include "rendering/stereo_camera.h"
#include "scene/scene_model.h"

namespace nr::test {

// `r` draws geometry ids at the pictures' size; `d` is the world the pictures were taken of.
inline void hideNeedle(OffscreenRenderer& r, const SceneModel& scene, const mjData* d,
                       StereoPair& p) {
  for (auto [img, cam] : {std::pair{&p.left, kLeftCamera}, std::pair{&p.right, kRightCamera}}) {
    const std::vector<int> ids = r.renderGeomIds(d, cam);
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] < 0 || scene.model()->geom_bodyid[ids[i]] != scene.needleBody()) continue;
      img->rgb[3 * i] = 190, img->rgb[3 * i + 1] = 110, img->rgb[3 * i + 2] = 100;
    }
  }
}

}  // namespace nr::test
