// Owns the checks on a scene's files before MuJoCo compiles them, so that a hostile or mistaken
// scene is refused with a reason instead of hanging the compiler: the MJCF file and every file
// it includes or names (meshes, height fields, textures, skins) must be regular files of at most
// kMaxInputBytes, and its meshes may have at most kMaxSceneMeshFaces faces and
// kMaxSceneMeshVertices vertices in all (MuJoCo computes each mesh's convex hull at load, in
// time that grows faster than the mesh: 20 000 faces of a sphere take 0.2 s, 200 000 take 10 s
// and more). After compiling, the model's own settings are checked (kMaxTimestep).
#pragma once

#include <mujoco/mujoco.h>

#include <string>

namespace nr {

inline constexpr long kMaxSceneMeshFaces = 50000;
inline constexpr long kMaxSceneMeshVertices = 150000;
// The physics step: past 10 ms the position servos and grasp welds of these instruments are no
// longer stable; below 10 us (100 times finer than the shipped 1 ms) a run takes millions of
// steps and hours, and at 0 MuJoCo's time never advances.
inline constexpr double kMinTimestep = 1e-5, kMaxTimestep = 0.01;

// Throws InputError naming the scene file (or the included file) and the element at fault.
void checkSceneFiles(const std::string& path);
// Throws InputError naming the scene file and the option at fault.
void checkCompiledScene(const mjModel* m, const std::string& path);

}  // namespace nr
