// Milliseconds per rendered frame, as the video renders them: the endoscope camera, captioned,
// read back to memory; and the video frame pushed through the ffmpeg pipe (H.264 encoding).
#include <benchmark/benchmark.h>

#include "io/paths.h"
#include "rendering/offscreen_renderer.h"
#include "rendering/video_encoder.h"
#include "scene/scene_query.h"
#include "world/world.h"

namespace nr {
namespace {

// PSM1 holding the needle in the workspace, as the video mostly shows it.
WorldSample holding(const std::shared_ptr<const SceneModel>& scene) {
  const World world(scene, GraspSet::paper());
  Joints q;
  q << 0.1, -0.05, 0.16, 0.3, 0.0, 0.2;
  return world.holding(HeldBy{1, 147}, q, world.needleFromJoints(1, q, 147));
}

void BM_RenderFrame(benchmark::State& state) {
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  query.set(holding(scene));
  const Edges edges = state.range(2) ? Edges::kSmoothed : Edges::kExact;
  OffscreenRenderer renderer(scene, static_cast<int>(state.range(0)),
                             static_cast<int>(state.range(1)), edges);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        renderer.render(query.data(), "endoscope", "t 4.52 s   motion 2/5 handoff   PSM1 holds"));
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(1)) +
                 (state.range(2) ? " smoothed" : " exact"));
}
// Exact is what the tracker's pictures cost; smoothed (MSAA) what key frames and videos cost.
BENCHMARK(BM_RenderFrame)
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({1280, 720, 0})
    ->Args({1280, 720, 1})
    ->Unit(benchmark::kMillisecond);

void BM_RenderAndEncodeFrame(benchmark::State& state) {
  if (!VideoEncoder::unavailable().empty()) {
    state.SkipWithError("no ffmpeg with libx264");
    return;
  }
  auto scene = SceneModel::load(defaultScenePath());
  SceneQuery query(scene);
  query.set(holding(scene));
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  OffscreenRenderer renderer(scene, w, h, Edges::kSmoothed);
  VideoEncoder encoder("/tmp/bench_render_" + std::to_string(w) + ".mp4", w, h, 30);
  for (auto _ : state) encoder.add(renderer.render(query.data(), "endoscope", "caption"));
  encoder.finish();
  std::remove(("/tmp/bench_render_" + std::to_string(w) + ".mp4").c_str());
}
BENCHMARK(BM_RenderAndEncodeFrame)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nr

BENCHMARK_MAIN();
