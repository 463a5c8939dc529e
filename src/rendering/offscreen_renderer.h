// Owns off-screen pictures of the world: an OSMesa GL context, MuJoCo's renderer on it, and
// frames from a named camera as RGB images (with an optional caption line burnt in by
// mjr_overlay), or as per-pixel geom ids (segmentation) for tests and checks that ask what is
// visible. Pictures for people are smoothed (the scene's multisampling); pictures a tracker
// measures, and segmentation, are not: a smoothed edge pixel is a blend of two geoms' colours.
// One renderer per thread: the GL context is current on its thread.
#pragma once

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "rendering/png_io.h"
#include "scene/scene_model.h"

namespace nr {

// kExact: one sample a pixel, what measurements and segmentation need. kSmoothed: the scene's
// `offsamples` (MSAA), for key frames and videos.
enum class Edges { kExact, kSmoothed };

// The cameras of every key frame (docs/INTERFACES.md): the endoscope, the room, and the
// endoscope's lens zoomed in on the needle.
inline constexpr const char* kFrameCameras[] = {"endoscope", "overview", "closeup"};

class OffscreenRenderer {
 public:
  // Throws std::invalid_argument for a size the off-screen buffer cannot hold (zero, or past
  // kMaxSide or the GL implementation's renderbuffer and viewport limits, checked before
  // MuJoCo, whose own failure would end the process), std::runtime_error when no GL context
  // can be made. kMaxSide keeps the buffers of a frame (GL's, MuJoCo's, the copies) to about
  // 200 MB.
  OffscreenRenderer(std::shared_ptr<const SceneModel> scene, int width = 640, int height = 480,
                    Edges edges = Edges::kExact);
  static constexpr int kMaxSide = 4096;
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Throws std::invalid_argument for an unknown camera. A caption, when given, is one line of
  // text at the bottom left, on a dark band.
  Image render(const mjData* d, const std::string& camera, const std::string& caption = "");
  // Model geom id under every pixel, -1 where nothing is; row-major, top row first. Throws
  // std::logic_error on a smoothed renderer, whose edge pixels would name a blend.
  std::vector<int> renderGeomIds(const mjData* d, const std::string& camera);

  // Whether RGB frames draw shadows (the default: the key frames and videos do). Shadows cost
  // about 2.5x a frame's time.
  void setShadows(bool on) { shadows_ = on; }
  // Points drawn on every RGB frame as small dots (a stitch's entry and exit on the pad), not in
  // segmentation: they are marks for the eye, not part of the world.
  void setMarks(std::vector<Eigen::Vector3d> points) { marks_ = std::move(points); }
  static constexpr double kMarkRadius = 0.0006;  // m
  // The suture thread, drawn violet on every RGB frame through its points (none: no thread). It
  // is our simulation's, not MuJoCo's, so segmentation does not see it.
  void setThread(std::vector<Eigen::Vector3d> points) { thread_ = std::move(points); }
  static constexpr double kThreadDrawRadius = 0.00015;  // m: a 3-0 suture, seen at all
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void draw(const mjData* d, const std::string& camera, bool segment,
            const std::string& caption = "");
  std::shared_ptr<const SceneModel> scene_;
  mjModel* model_ = nullptr;  // a copy whose off-screen buffer fits the asked size
  mjData* frame_ = nullptr;   // the configuration being drawn
  int width_, height_;
  Edges edges_;
  bool shadows_ = true;
  std::vector<Eigen::Vector3d> marks_, thread_;
  void addMarks();
  void addThread();
  OSMesaContext gl_ = nullptr;
  std::vector<unsigned char> gl_buffer_;
  mjvScene scn_;
  mjvOption opt_;
  mjvCamera cam_;
  mjrContext con_;
  std::vector<unsigned char> pixels_;
};

}  // namespace nr
