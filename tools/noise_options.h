// Owns the grasp-error model's flags as both tools offer them (docs/INTERFACES.md,
// "Uncertainty"); noiseSettings() then checks what they ask for.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "simulation/grasp_noise.h"

namespace nr {

// `needs`: what the flags need in this tool, said before the help of those that do ("" for
// none).
inline void addNoiseOptions(CLI::App& app, NoiseFlags& f, const std::string& needs = "") {
  app.add_option("--grasp-noise", f.grasp_noise,
                 needs +
                     "grasp error at every closure, 'mm,deg' standard deviations of slide "
                     "and roll");
  app.add_option("--observe-noise", f.observe_noise,
                 "the oracle's observation error of a grasp, 'mm,deg' (default 0.3,2; implies "
                 "--observer oracle)");
  app.add_option("--grasp-perturbation", f.perturbation_rad,
                 needs + "every closure but the first and last rolls the needle by exactly +-RAD");
  app.add_option("--noise-seed", f.seed, "seed of the noise draws (default: the problem's)");
  app.add_flag("--open-loop", f.open_loop,
               "under noise, run the plan unchanged (no observation, no replanning)");
  app.add_option("--observer", f.observer,
                 "who looks at a grasp: camera (the endoscope's stereo pictures and the needle "
                 "tracker; default under noise) or oracle (the truth with --observe-noise)");
  app.add_option("--camera-size", f.camera_size, "the camera's pictures, WxH (default 640x480)");
  app.add_option("--camera-noise", f.camera_noise,
                 "the camera's sensor noise, sigma per channel on the 0-255 scale (default 2)");
}

}  // namespace nr
