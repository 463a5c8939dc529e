#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "io/paths.h"
#include "rendering/offscreen_renderer.h"
#include "world/scene_query.h"

namespace nr {
namespace {

double stddev(const Image& img) {
  double sum = 0, sq = 0;
  for (uint8_t v : img.rgb) {
    sum += v;
    sq += double(v) * v;
  }
  const double n = double(img.rgb.size());
  return std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n)));
}

TEST(OffscreenRenderer, WritesBothCamerasAsDecodablePngsOfTheAskedSize) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  WorldSample c;
  c.needle.translation() << 0, 0, 0.02;
  query.set(c);
  OffscreenRenderer renderer(scene, 320, 240);
  for (const char* camera : {"endoscope", "overview"}) {
    const std::string path = std::string("render_test_") + camera + ".png";
    writePng(path, renderer.render(query.data(), camera));
    const Image back = readPng(path);
    EXPECT_EQ(back.width, 320);
    EXPECT_EQ(back.height, 240);
    // A blank (one-colour) frame has deviation 0; the scene has tissue, tools and background.
    EXPECT_GT(stddev(back), 10.0) << camera;
    std::remove(path.c_str());
  }
  EXPECT_THROW(renderer.render(query.data(), "no_such_camera"), std::invalid_argument);
}

TEST(OffscreenRenderer, NeedleIsVisibleInTheEndoscopeAndGoneWhenMovedAway) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  OffscreenRenderer renderer(scene, 320, 240);
  auto needlePixels = [&](const Eigen::Vector3d& where) {
    WorldSample c;
    c.needle.translation() = where;
    query.set(c);
    int n = 0;
    for (int id : renderer.renderGeomIds(query.data(), "endoscope"))
      if (id >= 0 && scene->isNeedleGeom(id)) ++n;
    return n;
  };
  EXPECT_GT(needlePixels(Eigen::Vector3d(0, 0, 0.02)), 50);
  EXPECT_EQ(needlePixels(Eigen::Vector3d(0, 0.5, 0.5)), 0);  // behind the camera
}

}  // namespace
}  // namespace nr
