#include "rendering/offscreen_renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <stdexcept>

namespace nr {

OffscreenRenderer::OffscreenRenderer(std::shared_ptr<const SceneModel> scene, int width, int height,
                                     Edges edges)
    : scene_(std::move(scene)), width_(width), height_(height), edges_(edges) {
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("the off-screen buffer holds 1x1 to " + std::to_string(kMaxSide) +
                                "x" + std::to_string(kMaxSide) + " pixels, not " +
                                std::to_string(width) + "x" + std::to_string(height));
  model_ = mj_copyModel(nullptr, scene_->model());
  model_->vis.global.offwidth = width;
  model_->vis.global.offheight = height;
  if (edges == Edges::kExact) model_->vis.quality.offsamples = 0;

  gl_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!gl_) {
    mj_deleteModel(model_);
    throw std::runtime_error("OSMesa context creation failed");
  }
  // OSMesa needs a default framebuffer to make the context current; MuJoCo then draws into its
  // own off-screen framebuffer of the asked size.
  gl_buffer_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  if (!OSMesaMakeCurrent(gl_, gl_buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(gl_);
    mj_deleteModel(model_);
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  // MuJoCo's off-screen buffer is a renderbuffer: asking for more than GL allows would end
  // the process inside mjr_makeContext, so refuse it here.
  GLint max_rb = 0, max_vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_vp);
  if (max_vp[0] > 0 && max_vp[1] > 0)
    max_rb = std::min<GLint>(max_rb, std::min(max_vp[0], max_vp[1]));
  if (max_rb > 0 && (width > max_rb || height > max_rb)) {
    OSMesaDestroyContext(gl_);
    mj_deleteModel(model_);
    throw std::invalid_argument("the off-screen buffer cannot hold " + std::to_string(width) + "x" +
                                std::to_string(height) + " pixels here (at most " +
                                std::to_string(max_rb) + " a side)");
  }
  mjv_defaultScene(&scn_);
  mjv_defaultOption(&opt_);
  mjv_defaultCamera(&cam_);
  mjr_defaultContext(&con_);
  mjv_makeScene(model_, &scn_, 2000);
  // Captions stay readable at larger sizes: the font grows with the picture.
  mjr_makeContext(model_, &con_,
                  height >= 1000  ? mjFONTSCALE_200
                  : height >= 700 ? mjFONTSCALE_150
                                  : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  // The GL implementation may cap the off-screen buffer below the size asked for.
  if (con_.currentBuffer != mjFB_OFFSCREEN || con_.offWidth != width || con_.offHeight != height) {
    const bool too_big = con_.currentBuffer == mjFB_OFFSCREEN;
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(gl_);
    mj_deleteModel(model_);
    if (too_big)
      throw std::invalid_argument("the off-screen buffer cannot hold " + std::to_string(width) +
                                  "x" + std::to_string(height) + " pixels here");
    throw std::runtime_error("off-screen framebuffer not supported");
  }
  pixels_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
  frame_ = mj_makeData(model_);
}

OffscreenRenderer::~OffscreenRenderer() {
  OSMesaMakeCurrent(gl_, gl_buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  OSMesaDestroyContext(gl_);
  mj_deleteData(frame_);
  mj_deleteModel(model_);
}

void OffscreenRenderer::addMarks() {
  // Saturated blue: no colour of the scene's, and not the grey the needle tracker looks for.
  const float rgba[4] = {0.1f, 0.35f, 0.95f, 1.f};
  const mjtNum size[3] = {kMarkRadius, kMarkRadius, kMarkRadius};
  for (const Eigen::Vector3d& p : marks_) {
    if (scn_.ngeom >= scn_.maxgeom) return;
    const mjtNum pos[3] = {p.x(), p.y(), p.z()};
    mjvGeom* g = scn_.geoms + scn_.ngeom++;
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
  }
}

void OffscreenRenderer::addThread() {
  const float rgba[4] = {0.55f, 0.15f, 0.85f, 1.f};  // violet, as sutures are dyed
  const mjtNum size[3] = {kThreadDrawRadius, kThreadDrawRadius, kThreadDrawRadius};
  for (size_t k = 0; k + 1 < thread_.size(); ++k) {
    if (scn_.ngeom >= scn_.maxgeom) return;
    const Eigen::Vector3d &a = thread_[k], &b = thread_[k + 1];
    mjvGeom* g = scn_.geoms + scn_.ngeom++;
    mjv_initGeom(g, mjGEOM_CAPSULE, size, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_CAPSULE, kThreadDrawRadius, a.x(), a.y(), a.z(), b.x(), b.y(),
                      b.z());
    g->category = mjCAT_DECOR;
  }
}

void OffscreenRenderer::draw(const mjData* d, const std::string& camera, bool segment,
                             const std::string& caption) {
  const int cam = mj_name2id(model_, mjOBJ_CAMERA, camera.c_str());
  if (cam < 0) throw std::invalid_argument("no camera named " + camera + " in the scene");
  OSMesaMakeCurrent(gl_, gl_buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  cam_.type = mjCAMERA_FIXED;
  cam_.fixedcamid = cam;
  scn_.flags[mjRND_SEGMENT] = segment ? 1 : 0;
  scn_.flags[mjRND_IDCOLOR] = segment ? 1 : 0;
  scn_.flags[mjRND_SHADOW] = !segment && shadows_ ? 1 : 0;
  // Camera and light frames come from mj_camlight, which a kinematics-only query never runs:
  // pose a private copy of the configuration fully instead of trusting the caller's mjData.
  mju_copy(frame_->qpos, d->qpos, model_->nq);
  mj_kinematics(model_, frame_);
  mj_comPos(model_, frame_);
  mj_camlight(model_, frame_);
  mjv_updateScene(model_, frame_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  if (!segment) {
    addMarks();
    addThread();
  }
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scn_, &con_);
  if (!caption.empty() && !segment) {
    // A dark band the width of the picture, so the text reads on any background.
    const int band = 2 * con_.charHeight;
    mjr_rectangle(mjrRect{0, 0, width_, band}, 0.f, 0.f, 0.f, 0.6f);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, caption.c_str(), nullptr, &con_);
  }
  mjr_readPixels(pixels_.data(), nullptr, viewport, &con_);
}

Image OffscreenRenderer::render(const mjData* d, const std::string& camera,
                                const std::string& caption) {
  draw(d, camera, false, caption);
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgb.resize(pixels_.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  // GL rows come bottom-up.
  for (int y = 0; y < height_; ++y)
    std::copy_n(pixels_.data() + static_cast<size_t>(height_ - 1 - y) * row, row,
                img.rgb.data() + static_cast<size_t>(y) * row);
  return img;
}

std::vector<int> OffscreenRenderer::renderGeomIds(const mjData* d, const std::string& camera) {
  if (edges_ == Edges::kSmoothed)
    throw std::logic_error("segmentation needs an exact renderer: smoothed edges blend geom ids");
  draw(d, camera, true);
  std::vector<int> ids(static_cast<size_t>(width_) * static_cast<size_t>(height_), -1);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const unsigned char* p =
          pixels_.data() +
          3 * (static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x));
      // IDCOLOR paints scene geom i as i + 1 in little-endian RGB.
      const int seg = (p[0] | (p[1] << 8) | (p[2] << 16)) - 1;
      int id = -1;
      if (seg >= 0 && seg < scn_.ngeom && scn_.geoms[seg].objtype == mjOBJ_GEOM)
        id = scn_.geoms[seg].objid;
      ids[static_cast<size_t>(height_ - 1 - y) * static_cast<size_t>(width_) +
          static_cast<size_t>(x)] = id;
    }
  }
  return ids;
}

}  // namespace nr
