#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/paths.h"
#include "rendering/offscreen_renderer.h"
#include "scene/scene_query.h"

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

// The default scene at home, the needle at the workspace centre, and a 320x240 renderer.
struct Stage {
  std::shared_ptr<const SceneModel> scene = SceneModel::load(defaultScenePath());
  SceneQuery query{scene};
  OffscreenRenderer renderer{scene, 320, 240};
  Stage() {
    WorldSample c;
    c.needle.translation() << 0, 0, 0.02;
    query.set(c);
  }
};

TEST(OffscreenRenderer, WritesBothCamerasAsDecodablePngsOfTheAskedSize) {
  Stage stage;
  SceneQuery& query = stage.query;
  OffscreenRenderer& renderer = stage.renderer;
  for (const char* camera : kFrameCameras) {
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

// Needle pixels in a camera's segmentation, and their centroid in pixels.
struct NeedleSeen {
  int pixels = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};
NeedleSeen needleSeen(OffscreenRenderer& renderer, const SceneModel& scene, const mjData* d,
                      const char* camera) {
  NeedleSeen seen;
  const std::vector<int> ids = renderer.renderGeomIds(d, camera);
  for (int i = 0; i < static_cast<int>(ids.size()); ++i) {
    if (ids[i] < 0 || !scene.isNeedleGeom(ids[i])) continue;
    ++seen.pixels;
    seen.centroid += Eigen::Vector2d(i % renderer.width(), i / renderer.width());
  }
  if (seen.pixels > 0) seen.centroid /= seen.pixels;
  return seen;
}

// The close-up is the endoscope's lens zoomed in on the needle, wherever the needle is: fovy 28
// against 60 draws it (tan 30 / tan 14)^2 = 5.4 times the area; 4 leaves room for the wire's
// ends, which the close-up may cut at the workspace's edge. It looks at the needle's centre of
// mass, which the arc's pixels surround: their centroid is near the middle of the picture.
TEST(OffscreenRenderer, TheCloseUpFollowsTheNeedleAndDrawsItLarger) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  OffscreenRenderer renderer(scene, 320, 240);
  for (const Eigen::Vector3d& where :
       {Eigen::Vector3d(0, 0, 0.02), Eigen::Vector3d(0.015, 0.01, 0.0),
        Eigen::Vector3d(-0.02, -0.01, 0.01)}) {
    WorldSample c;
    c.needle.translation() = where;
    c.needle.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
    query.set(c);
    const NeedleSeen wide = needleSeen(renderer, *scene, query.data(), "endoscope");
    const NeedleSeen close = needleSeen(renderer, *scene, query.data(), "closeup");
    ASSERT_GT(wide.pixels, 0) << where.transpose();
    EXPECT_GT(close.pixels, 4 * wide.pixels) << where.transpose();
    EXPECT_LT((close.centroid - Eigen::Vector2d(160, 120)).norm(), 40.0) << where.transpose();
  }
}

// Key frames are smoothed (MSAA): edges blend, the rest is as the exact picture draws it.
// Smoothing that never happened changes no pixel; smoothing that blurred the picture would
// change pixels away from the geoms' edges.
TEST(OffscreenRenderer, SmoothedFramesDifferFromExactOnesOnlyAtEdges) {
  Stage stage;
  OffscreenRenderer smoothed(stage.scene, 320, 240, Edges::kSmoothed);
  stage.renderer.setShadows(false);  // MSAA leaves shadow-map edges as they are
  smoothed.setShadows(false);
  const Image exact = stage.renderer.render(stage.query.data(), "endoscope");
  const Image smooth = smoothed.render(stage.query.data(), "endoscope");
  const std::vector<int> ids = stage.renderer.renderGeomIds(stage.query.data(), "endoscope");
  auto onEdge = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = std::clamp(x + dx, 0, 319), v = std::clamp(y + dy, 0, 239);
        if (ids[v * 320 + u] != ids[y * 320 + x]) return true;
      }
    return false;
  };
  int blended = 0, inside = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      int diff = 0;
      for (int k = 0; k < 3; ++k)
        diff = std::max(diff, std::abs(exact.pixel(x, y)[k] - smooth.pixel(x, y)[k]));
      if (diff <= 8) continue;  // 8 of 255: below it, rounding and texture filtering
      ++(onEdge(x, y) ? blended : inside);
    }
  EXPECT_GT(blended, 100) << inside;  // the outlines: about 150 pixels at this size
  EXPECT_LT(inside, blended / 10) << blended;
  EXPECT_THROW(smoothed.renderGeomIds(stage.query.data(), "endoscope"), std::logic_error);
}

}  // namespace
}  // namespace nr

// Video, captions, the contact sheet and the endoscope view (docs/INTERFACES.md, "Video and
// pictures").
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "read_file.h"
#include "rendering/contact_sheet.h"
#include "rendering/execution_video.h"
#include "rendering/video_encoder.h"

namespace nr {
namespace {

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(OffscreenRenderer, ACaptionChangesOnlyTheBandAtTheBottom) {
  Stage stage;
  SceneQuery& query = stage.query;
  OffscreenRenderer& renderer = stage.renderer;
  const Image plain = renderer.render(query.data(), "endoscope");
  const Image captioned =
      renderer.render(query.data(), "endoscope", "t 1.00 s   motion 1/3 transfer   PSM2 holds");
  long above = 0, band = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      for (int k = 0; k < 3; ++k) {
        const bool differs = plain.pixel(x, y)[k] != captioned.pixel(x, y)[k];
        (y < 240 - 40 ? above : band) += differs;
      }
  EXPECT_EQ(above, 0);    // the picture itself is untouched
  EXPECT_GT(band, 2000);  // a darkened band with text on it
}

// A stitch's entry and exit are blue dots on the pad in the RGB frames, and nothing in the
// segmentation, which says what the world holds.
TEST(OffscreenRenderer, MarksAreDotsInTheFramesAndNotInTheSegmentation) {
  auto scene = SceneModel::load(sutureScenePath());
  SceneQuery query(scene);
  OffscreenRenderer renderer(scene, 320, 240);
  WorldSample c;
  c.needle.translation() << 0, 0, 0.02;
  query.set(c);
  auto bluePixels = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const uint8_t* p = img.pixel(x, y);
        n += p[2] > 150 && p[2] > p[0] + 80 && p[2] > p[1] + 40;
      }
    return n;
  };
  const std::vector<int> ids_before = renderer.renderGeomIds(query.data(), "endoscope");
  EXPECT_EQ(bluePixels(renderer.render(query.data(), "endoscope")), 0);
  // Two points on the pad's top face (z = -0.03), 10 mm apart, in the endoscope's view.
  renderer.setMarks({Eigen::Vector3d(-0.005, 0.0, -0.03), Eigen::Vector3d(0.005, 0.0, -0.03)});
  const int marked = bluePixels(renderer.render(query.data(), "endoscope"));
  EXPECT_GE(marked, 4);    // each dot 1.2 mm across: a few pixels at this size
  EXPECT_LE(marked, 100);  // dots, not patches
  EXPECT_EQ(renderer.renderGeomIds(query.data(), "endoscope"), ids_before);
}

TEST(OffscreenRenderer, SizesTheBufferCannotHoldAreRefused) {
  auto scene = SceneModel::load(defaultScenePath());
  EXPECT_THROW(OffscreenRenderer(scene, 0, 480), std::invalid_argument);
  EXPECT_THROW(OffscreenRenderer(scene, OffscreenRenderer::kMaxSide + 2, 480),
               std::invalid_argument);
}

TEST(ContactSheet, CellsGoRowByRowWithGaps) {
  std::vector<Image> cells;
  for (int i = 0; i < 5; ++i) {
    Image c;
    c.width = 10;
    c.height = 8;
    c.rgb.assign(10 * 8 * 3, static_cast<uint8_t>(100 + i));
    cells.push_back(c);
  }
  const Image s = contactSheet(cells, 2, 3);
  EXPECT_EQ(s.width, 2 * 10 + 3 * 3);
  EXPECT_EQ(s.height, 3 * 8 + 4 * 3);
  EXPECT_EQ(s.pixel(3, 3)[0], 100);                // cell 0, top left
  EXPECT_EQ(s.pixel(3 + 10 + 3, 3)[0], 101);       // cell 1, right of it
  EXPECT_EQ(s.pixel(3, 3 + 2 * (8 + 3))[0], 104);  // cell 4, third row
  EXPECT_EQ(s.pixel(1, 1)[0], 24);                 // the ground
  cells[2].width = 9;
  EXPECT_THROW(contactSheet(cells, 2), std::invalid_argument);
  EXPECT_THROW(contactSheet({}, 2), std::invalid_argument);
}

TEST(ExecutionVideo, CaptionsSayTimeMotionAndWhoHolds) {
  Plan plan;
  Motion a, b;
  a.type = Motion::Type::kTransfer;
  b.type = Motion::Type::kHandoff;
  TrajectorySample s;
  s.t = 0;
  a.trajectory = {s};
  s.t = 2;
  a.trajectory.push_back(s);
  b.trajectory = {s};
  s.t = 5;
  b.trajectory.push_back(s);
  plan.motions = {a, b};
  TrajectorySample both;
  both.grasp[0] = 3;
  both.grasp[1] = 40;
  EXPECT_EQ(ExecutionVideo::caption(plan, 3.0, both),
            "t 3.00 s   motion 2/2 handoff   PSM1 and PSM2 hold");
  TrajectorySample one;
  one.grasp[1] = 40;
  EXPECT_EQ(ExecutionVideo::caption(plan, 1.0, one), "t 1.00 s   motion 1/2 transfer   PSM2 holds");
  EXPECT_NE(ExecutionVideo::caption(plan, 5.2, one).find("settling"), std::string::npos);
}

TEST(VideoEncoder, WritesADecodableH264FileWholeOrNotAtAll) {
  if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
  namespace fs = std::filesystem;
  fs::remove("enc_test.mp4");
  {
    VideoEncoder enc("enc_test.mp4", 64, 48, 30);
    Image f;
    f.width = 64;
    f.height = 48;
    for (int i = 0; i < 15; ++i) {
      f.rgb.assign(64 * 48 * 3, static_cast<uint8_t>(10 * i));
      enc.add(f);
    }
    EXPECT_FALSE(fs::exists("enc_test.mp4"));  // only a temporary file until it is finished
    enc.finish();
    EXPECT_EQ(enc.frames(), 15);
    Image wrong;
    wrong.width = 32;
    wrong.height = 48;
    wrong.rgb.assign(32 * 48 * 3, 0);
    EXPECT_THROW(enc.add(wrong), std::logic_error);  // finished: a mistake of the caller
  }
  ASSERT_TRUE(fs::exists("enc_test.mp4"));
  EXPECT_EQ(sh("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
               "stream=codec_name,width,height,nb_read_frames -of csv=p=0 enc_test.mp4 > "
               "enc_test.txt"),
            0);
  std::ifstream in("enc_test.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "h264,64,48,15");
  fs::remove("enc_test.mp4");
  // Abandoned before finishing: nothing is left behind.
  {
    VideoEncoder enc("enc_abandoned.mp4", 64, 48, 30);
    Image f;
    f.width = 64;
    f.height = 48;
    f.rgb.assign(64 * 48 * 3, 128);
    enc.add(f);
  }
  int left = 0;
  for (const auto& e : fs::directory_iterator("."))
    left += e.path().filename().string().rfind("enc_abandoned", 0) == 0;
  EXPECT_EQ(left, 0);
}

// ffmpeg can exit 0 on a full disk and leave an MP4 without its index: the encoder checks the
// file's boxes, and refuses one cut short or one that is not an MP4 at all.
TEST(VideoEncoder, AnMp4WithoutItsIndexIsNotWhole) {
  if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
  namespace fs = std::filesystem;
  {
    VideoEncoder enc("index_test.mp4", 64, 48, 30);
    Image f;
    f.width = 64;
    f.height = 48;
    f.rgb.assign(64 * 48 * 3, 90);
    for (int i = 0; i < 10; ++i) enc.add(f);
    enc.finish();
  }
  EXPECT_EQ(mp4IndexProblem("index_test.mp4"), "");
  const std::string whole = test::readFile("index_test.mp4");
  // +faststart puts the index first: without the file's tail, the frames' box runs past its end.
  std::ofstream("cut.mp4", std::ios::binary) << whole.substr(0, whole.size() - 100);
  EXPECT_NE(mp4IndexProblem("cut.mp4"), "");
  std::ofstream("noindex.mp4", std::ios::binary) << whole.substr(whole.find("mdat") - 4);
  EXPECT_EQ(mp4IndexProblem("noindex.mp4"), "no moov box (the index)");
  std::ofstream("text.mp4") << "not a video at all";
  EXPECT_NE(mp4IndexProblem("text.mp4"), "");
  EXPECT_NE(mp4IndexProblem("no_such.mp4"), "");
}

TEST(VideoEncoder, AnOddSizeIsRefusedAndAFailingFfmpegIsAnErrorThatLeavesNothing) {
  EXPECT_THROW(VideoEncoder("odd.mp4", 63, 48, 30), std::invalid_argument);
  if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
  namespace fs = std::filesystem;
  // ffmpeg cannot open this output: it ends, and the encoder says so with ffmpeg's message.
  const std::string path = "/nonexistent_folder_for_the_encoder_test/v.mp4";
  std::string what;
  try {
    VideoEncoder enc(path, 64, 48, 30);
    Image f;
    f.width = 64;
    f.height = 48;
    f.rgb.assign(64 * 48 * 3, 50);
    for (int i = 0; i < 200; ++i) enc.add(f);  // fills the pipe past any buffer once it is gone
    enc.finish();
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("ffmpeg"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace nr
