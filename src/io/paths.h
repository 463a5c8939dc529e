// Owns where the shipped scene and problem files are: under the source tree this build came
// from (NR_SOURCE_DIR), so the tools work from any working directory.
#pragma once

#include <string>

namespace nr {

inline std::string sourceDir() { return NR_SOURCE_DIR; }
inline std::string defaultScenePath() { return sourceDir() + "/scenes/dual_psm_needle.xml"; }
inline std::string sutureScenePath() { return sourceDir() + "/scenes/suture_pad.xml"; }
inline std::string defaultProblemPath() {
  return sourceDir() + "/scenes/problems/paper_example.json";
}

}  // namespace nr
