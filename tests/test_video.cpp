// Watchable results as a user gets them (docs/INTERFACES.md, "Video and pictures"): the MP4 of
// an execution (decoded with ffprobe: codec, size, rate, duration, a frame from the middle),
// the captioned contact sheet, the both-hold key frames and a needle visible in every endoscope
// key frame, and the flags refused before any planning.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/paths.h"
#include "pipeline/pipeline.h"
#include "read_file.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/video_encoder.h"
#include "tasks/goals.h"

namespace nr {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using test::readFile;

std::string tool() { return std::string(NR_TOOL_DIR) + "/simulate-and-verify"; }

// Every endoscope key frame of the paper example shows the needle (at least kNeedlePixels of
// the needle's own geoms by segmentation at 640x480: a 12 mm needle seen from 80-150 mm, edge-on
// at worst, covers 120 and more in the runs measured), and each handoff has its both-hold frame.
TEST(KeyFrames, EveryEndoscopeKeyFrameShowsTheNeedleAndEachHandoffHasABothHoldFrame) {
  constexpr int kNeedlePixels = 100;
  auto scene = SceneModel::load(defaultScenePath());
  World world(scene, GraspSet::paper());
  OffscreenRenderer renderer(scene, 640, 480);
  Pipeline pipeline(world, PlannerConfig::defaults());
  PipelineHooks hooks;
  std::vector<std::pair<std::string, int>> seen;
  hooks.frames = [&](const std::string& label, const mjData* d) {
    int n = 0;
    for (int id : renderer.renderGeomIds(d, "endoscope"))
      if (id >= 0 && scene->isNeedleGeom(id)) ++n;
    seen.emplace_back(label, n);
  };
  const PipelineRun run = pipeline.run(readProblem(defaultProblemPath()), "s", hooks);
  ASSERT_TRUE(run.verified()) << run.firstFailure();
  int both_hold = 0;
  for (const auto& [label, n] : seen) {
    EXPECT_GE(n, kNeedlePixels) << label;
    both_hold += label.find("_both_hold") != std::string::npos;
  }
  EXPECT_EQ(both_hold, run.plan->handoffs);
  EXPECT_EQ(run.plan->handoffs, 3);
}

double meanAbsDiff(const Image& a, const Image& b, int x0, int y0, int w, int h) {
  double sum = 0;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x)
      for (int k = 0; k < 3; ++k) sum += std::abs(a.pixel(x, y)[k] - b.pixel(x, y)[k]);
  return sum / (3.0 * w * h);
}

// The mean of each 2x2 block: a full-size key frame brought to a contact sheet cell's size.
Image half(const Image& im) {
  Image o;
  o.width = im.width / 2;
  o.height = im.height / 2;
  o.rgb.resize(static_cast<size_t>(o.width * o.height * 3));
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      for (int k = 0; k < 3; ++k)
        o.rgb[static_cast<size_t>(3 * (y * o.width + x) + k)] = static_cast<uint8_t>(
            (im.pixel(2 * x, 2 * y)[k] + im.pixel(2 * x + 1, 2 * y)[k] +
             im.pixel(2 * x, 2 * y + 1)[k] + im.pixel(2 * x + 1, 2 * y + 1)[k] + 2) /
            4);
  return o;
}

class VideoRun : public ::testing::Test {
 protected:
  // One run of the paper example with a video at twice real time, at 320x240.
  static void SetUpTestSuite() {
    if (!VideoEncoder::unavailable().empty()) return;
    out_ = "video_test_" + std::to_string(::getpid());
    fs::remove_all(out_);
    fs::create_directories(out_);
    // The video inside the run's folder: one of the run's files, committed with it.
    code_ = sh(tool() + " --out " + out_.string() + " --size 320x240 --video " +
               (out_ / "run.mp4").string() + " --video-speed 2 > /dev/null 2> video_stderr.txt");
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }
  void SetUp() override {
    if (!VideoEncoder::unavailable().empty()) GTEST_SKIP() << VideoEncoder::unavailable();
    ASSERT_EQ(code_, 0) << readFile("video_stderr.txt");
  }
  static fs::path out_;
  static int code_;
};
fs::path VideoRun::out_;
int VideoRun::code_ = -1;

TEST_F(VideoRun, TheMp4IsH264OfTheAskedSizeAt30FpsLastingSimulatedTimeOverSpeed) {
  const fs::path probe = out_ / "probe.json";
  ASSERT_EQ(sh("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
               "stream=codec_name,width,height,r_frame_rate,nb_read_frames:format=duration -of "
               "json " +
               (out_ / "run.mp4").string() + " > " + probe.string()),
            0);
  const json p = json::parse(readFile(probe));
  const json& s = p["streams"][0];
  EXPECT_EQ(s["codec_name"], "h264");
  EXPECT_EQ(s["width"], 320);
  EXPECT_EQ(s["height"], 240);
  EXPECT_EQ(s["r_frame_rate"], "30/1");
  const json report = json::parse(readFile(out_ / "report.json"));
  const double sim = report["execution"]["sim_time_s"].get<double>();
  const int frames = std::stoi(s["nb_read_frames"].get<std::string>());
  // Within one frame of simulated time / speed (2).
  EXPECT_NEAR(frames / 30.0, sim / 2, 1.0 / 30);
  EXPECT_NEAR(std::stod(p["format"]["duration"].get<std::string>()), sim / 2, 1.0 / 30 + 1e-3);
  // A frame from the middle is a picture, not a blank.
  const fs::path mid = out_ / "middle.png";
  ASSERT_EQ(sh("ffmpeg -v error -y -ss " + std::to_string(sim / 4) + " -i " +
               (out_ / "run.mp4").string() + " -frames:v 1 " + mid.string()),
            0);
  const Image m = readPng(mid.string());
  EXPECT_EQ(m.width, 320);
  double sum = 0, sq = 0;
  for (uint8_t v : m.rgb) sum += v, sq += double(v) * v;
  const double n = double(m.rgb.size());
  EXPECT_GT(std::sqrt(sq / n - (sum / n) * (sum / n)), 10.0);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(out_))
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

TEST_F(VideoRun, TheContactSheetHasACaptionedCellPerEndoscopeKeyFrame) {
  // The key frames in the order they were taken (the report lists them so), endoscope only.
  const json report = json::parse(readFile(out_ / "report.json"));
  std::vector<fs::path> keys;
  for (const auto& f : report["frames"])
    if (f.get<std::string>().find("_endoscope.png") != std::string::npos)
      keys.push_back(out_ / f.get<std::string>());
  ASSERT_GE(keys.size(), 5u);
  const Image sheet = readPng((out_ / "frames/contact_sheet.png").string());
  const int n = static_cast<int>(keys.size()), cols = std::min(4, n), rows = (n + cols - 1) / cols;
  const int cw = 160, ch = 120, gap = 6;
  EXPECT_EQ(sheet.width, cols * cw + (cols + 1) * gap);
  EXPECT_EQ(sheet.height, rows * ch + (rows + 1) * gap);
  // Cell i is key frame i with its caption: against the key frame
  // brought to the cell's size, the caption band differs far more than the picture above it.
  for (int i = 0; i < n; ++i) {
    const Image key = half(readPng(keys[static_cast<size_t>(i)].string()));
    Image cell;
    cell.width = cw;
    cell.height = ch;
    const int x0 = gap + (i % cols) * (cw + gap), y0 = gap + (i / cols) * (ch + gap);
    for (int y = 0; y < ch; ++y)
      cell.rgb.insert(cell.rgb.end(), sheet.pixel(x0, y0 + y), sheet.pixel(x0, y0 + y) + 3 * cw);
    const double picture = meanAbsDiff(cell, key, 0, 0, cw, ch - 40);
    const double band = meanAbsDiff(cell, key, 0, ch - 20, cw, 20);
    EXPECT_LT(picture, 12) << keys[static_cast<size_t>(i)];
    EXPECT_GT(band, 3 * picture + 10) << keys[static_cast<size_t>(i)];
  }
  bool listed = false;
  for (const auto& f : report["frames"]) listed |= f == "frames/contact_sheet.png";
  EXPECT_TRUE(listed);
}

TEST(VideoFlags, BadSizesAndAMissingEncoderAreRefusedBeforePlanning) {
  const std::string out = "video_flags_" + std::to_string(::getpid());
  auto refused = [&](const std::string& args, const std::string& says) {
    fs::remove_all(out);
    const int code = sh(tool() + " " + args + " --out " + out + " > /dev/null 2> " + out + ".err");
    const std::string err = readFile(out + ".err");
    EXPECT_EQ(code, 2) << args << ": " << err;
    EXPECT_NE(err.find(says), std::string::npos) << args << ": " << err;
    EXPECT_EQ(err.find("planning"), std::string::npos) << args << " planned: " << err;
    EXPECT_FALSE(fs::exists(fs::path(out) / "plan.json")) << args;
  };
  refused("--size 641x480", "--size");
  refused("--size 640x0", "--size");
  refused("--size 0x0", "--size");
  refused("--size 9000x480", "off-screen buffer");
  refused("--size 4294967936x480", "--size");  // would wrap to 640 in a 32-bit parse
  refused("--size 640*480", "--size");
  refused("--size 640x480x3", "--size");
  refused("--video-camera overview", "only applies with --video");
  refused("--video-speed 2", "only applies with --video");
  // No encoder on PATH: the tool is run by its full path, ffmpeg cannot be found.
  fs::remove_all(out);
  const int code = sh("env PATH=/nonexistent " + tool() + " --video " + out + ".mp4 --out " + out +
                      " > /dev/null 2> " + out + ".err");
  const std::string err = readFile(out + ".err");
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("ffmpeg"), std::string::npos) << err;
  EXPECT_EQ(err.find("planning"), std::string::npos) << err;
  fs::remove_all(out);
  if (!VideoEncoder::unavailable().empty()) {
    GTEST_SKIP() << "the --video rows need ffmpeg: " << VideoEncoder::unavailable();
  }
  refused("--video v.avi", "--video");
  refused("--video v.mp4 --video-speed nan", "--video-speed");
  fs::create_directories(out + "_dir.mp4");
  refused("--video " + out + "_dir.mp4", "not a file");
  fs::remove_all(out + "_dir.mp4");
  // A folder that cannot be made: under a regular file.
  std::ofstream(out + ".file") << "x";
  refused("--video " + out + ".file/sub/v.mp4", "cannot be made");
  fs::remove(out + ".file");
  refused("--video v.mp4 --video-camera nowhere", "--video-camera");
  refused("--video v.mp4 --video-speed 0", "--video-speed");
  fs::remove(out + ".err");
}

}  // namespace
}  // namespace nr
