// Per-frame cost of the colour-and-depth head finder (skin LUT map, closing,
// blobs, median disparities, body model) at 640x480 and 320x240 on a
// synthetic scene with a person, a hand and a wooden panel (whole frame, and
// the stereo region around the head as while tracking); and of the
// depth silhouette alone (depth_head.h), as when colour finds no head.
//   build/host/bin/hpe-bench-face [--benchmark_filter=...]
// Run under callgrind for instruction counts:
//   valgrind --tool=callgrind build/host/bin/hpe-bench-face --benchmark_filter=640 --benchmark_min_time=0.01
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/face/depth_head.h"
#include "engine/face/face_tracker.h"
#include "tests/face/scene.h"

namespace {

hpe::WithScratch<hpe::face::FaceTracker> g_tracker;
hpe::face::DepthHeadFinder g_depth;

void BM_FaceTrackerFrame(benchmark::State& state) {
  hpe::test::SceneOptions o;
  o.hand = true;
  o.panel = true;
  o.scale = static_cast<int>(state.range(0));
  hpe::test::Scene s = hpe::test::MakeScene(o);
  if (g_tracker.Init(hpe::face::FaceTrackerParams{}, s.geometry()) != hpe::Status::kOk) {
    state.SkipWithError("init");
    return;
  }
  hpe::face::FaceResult r;
  const hpe::Rect det = s.head;
  if (g_tracker.Process(s.rgb_view(), s.disparity(), std::span<const hpe::Rect>(&det, 1), &r) !=
          hpe::Status::kOk ||
      !r.head_found) {
    state.SkipWithError("no head in the benchmark scene");
    return;
  }
  // Arg 1: colour on the pipeline's stereo region while tracking (the head's
  // box grown by one head on each side) instead of the whole frame.
  const hpe::face::Blob h = r.blob;
  const int32_t x0 = std::max(0, h.x - h.w), y0 = std::max(0, h.y - h.h);
  const hpe::Rect region{x0, y0, std::min(s.kW, h.x + 2 * h.w) - x0, std::min(s.kH, h.y + 2 * h.h) - y0};
  const hpe::Rect* in = state.range(1) != 0 ? &region : nullptr;
  for (auto _ : state) {
    if (g_tracker.Process(s.rgb_view(), s.disparity(), {}, &r, in) != hpe::Status::kOk || !r.head_found) {
      state.SkipWithError("lost the head");
      return;
    }
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(std::to_string(s.kW) + "x" + std::to_string(s.kH) + (in != nullptr ? " region" : ""));
  state.counters["Mpix/s"] = benchmark::Counter(static_cast<double>(s.kW) * s.kH, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FaceTrackerFrame)->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMillisecond);

void BM_DepthSilhouette(benchmark::State& state) {
  hpe::test::SceneOptions o;
  o.hand = true;
  o.panel = true;
  o.scale = static_cast<int>(state.range(0));
  const hpe::test::Scene s = hpe::test::MakeScene(o);
  std::vector<uint8_t> mask(static_cast<size_t>(s.kW) * s.kH);
  const hpe::GrayView m(mask.data(), s.kW, s.kH);
  hpe::face::Blob blob;
  hpe::face::HeadCandidate head;
  if (g_depth.Init(hpe::face::DepthHeadParams{}, hpe::face::HeadParams{}, s.geometry()) != hpe::Status::kOk) {
    state.SkipWithError("bad parameters");
    return;
  }
  for (auto _ : state) {
    if (g_depth.Find(s.disparity(), nullptr, m, &blob, &head) != hpe::Status::kOk) {
      state.SkipWithError("no head in the benchmark scene");
      return;
    }
    benchmark::DoNotOptimize(head);
  }
  state.SetLabel(std::to_string(s.kW) + "x" + std::to_string(s.kH));
}
BENCHMARK(BM_DepthSilhouette)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

// Google Benchmark's main, plus the -h / --help every `hpe bench` program answers.
int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  static char help[] = "--help";
  for (char*& a : args) {
    if (std::string(a) == "-h" || std::string(a) == "--help") {
      std::printf("usage: hpe-bench-face [Google Benchmark options]    (hpe bench face)\n\n"
                  "Per-frame cost of the face stage's colour-and-depth head finder and of the depth\n"
                  "silhouette on a synthetic 640x480 / 320x240 scene.\n\n");
      a = help;
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
