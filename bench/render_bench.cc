// Speed of off-screen rendering (videos and plots of a run), on scenarios/paper_square.yaml
// shortened to 20 s (laps of 9.5 s, no holds). Targets on the 2-core CI machine, --quality fast,
// 640×480: ≥ 60 rendered frames/s, and a 20 s video at 30 fps end to end (render + encode)
// in ≤ 15 s wall. --quality high (4× MSAA, shadows, reflection) is reported, not targeted.
// Run: build/bin/armsim_render_bench   (figures in docs/rendering.md, "Performance")
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "render/renderer.h"
#include "render/run_folder.h"
#include "sim/run/run.h"
#include "sim/scenario/scenario.h"

namespace {

using namespace armsim;
namespace fs = std::filesystem;

const fs::path& Scratch() {
  static const fs::path dir = [] {
    fs::path p = fs::temp_directory_path() / ("armsim_render_bench_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return dir;
}

/// The 20 s square run, simulated once and read back as `armsim render` reads it.
const render::RunData& Square20s() {
  static const render::RunData run = [] {
    const sim::Scenario sc = sim::LoadScenario(
        std::string(ARMSIM_SOURCE_DIR) + "/scenarios/paper_square.yaml",
        {"motion.lap_time_s=9.5", "motion.hold_start_s=0", "motion.hold_end_s=0"});
    const std::string dir = (Scratch() / "square20").string();
    sim::WriteRunOutputs(sim::RunScenario(sc), dir);
    return render::ReadRunFolder(dir);
  }();
  return run;
}

render::RenderOptions Options(render::Quality q, int width, int height) {
  render::RenderOptions o;
  o.width = width;
  o.height = height;
  o.quality = q;
  return o;
}

// One frame: scene, draw, HUD and chart, readback with row flip (no encoding).
void BM_RenderFrame(benchmark::State& state) {
  const auto q = state.range(0) ? render::Quality::kHigh : render::Quality::kFast;
  render::RunRenderer r(
      Square20s(), Options(q, static_cast<int>(state.range(1)), static_cast<int>(state.range(2))));
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.RenderFrame(r.FrameTime(k)).data());
    k = (k + 1) % r.FrameCount();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(q == render::Quality::kHigh ? "high" : "fast");
}
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"high", "w", "h"})
    ->Args({0, 640, 480})
    ->Args({1, 640, 480})
    ->Args({0, 1280, 720})
    ->Args({1, 1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

// The whole 20 s video at 30 fps (600 frames): render + pipe + H.264 encode + rename.
void BM_Video20s(benchmark::State& state) {
  const auto q = state.range(0) ? render::Quality::kHigh : render::Quality::kFast;
  const std::string out = (Scratch() / "bench.mp4").string();
  render::VideoReport rep;
  for (auto _ : state)
    rep = render::RenderVideo(
        Square20s(), Options(q, static_cast<int>(state.range(1)), static_cast<int>(state.range(2))),
        out);
  state.counters["frames"] = rep.frames;
  state.counters["render_s"] = rep.render_s;
  state.counters["wall_s"] = rep.wall_s;
  state.SetLabel(q == render::Quality::kHigh ? "high" : "fast");
}
BENCHMARK(BM_Video20s)
    ->ArgNames({"high", "w", "h"})
    ->Args({0, 640, 480})
    ->Args({1, 640, 480})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(Scratch(), ec);
  return 0;
}
