// Per-frame cost of the colour-and-depth head finder (skin LUT map, closing,
// blobs, median disparities, body model) at 640x480 and 320x240 on a
// synthetic scene with a person, a hand and a wooden panel; and of the
// depth silhouette alone (depth_head.h), as when colour finds no head.
//   build/host/tests/face_bench [--benchmark_filter=...]
// Run under callgrind for instruction counts:
//   valgrind --tool=callgrind build/host/tests/face_bench --benchmark_filter=640 --benchmark_min_time=0.01
#include <benchmark/benchmark.h>

#include <vector>

#include "engine/face/depth_head.h"
#include "engine/face/face_tracker.h"
#include "tests/face/scene.h"

namespace {

hpe::face::FaceTracker g_tracker;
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
  const hpe::face::FaceBox det = s.head;
  if (g_tracker.Process(s.rgb_view(), s.disp_view(), -1, std::span<const hpe::face::FaceBox>(&det, 1), &r) !=
          hpe::Status::kOk ||
      !r.head_found) {
    state.SkipWithError("no head in the benchmark scene");
    return;
  }
  for (auto _ : state) {
    if (g_tracker.Process(s.rgb_view(), s.disp_view(), -1, {}, &r) != hpe::Status::kOk || !r.head_found) {
      state.SkipWithError("lost the head");
      return;
    }
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(std::to_string(s.kW) + "x" + std::to_string(s.kH));
  state.counters["Mpix/s"] = benchmark::Counter(static_cast<double>(s.kW) * s.kH, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FaceTrackerFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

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
  for (auto _ : state) {
    if (g_depth.Find(s.disp_view(), -1, s.geometry(), hpe::face::DepthHeadParams{}, hpe::face::HeadParams{}, nullptr,
                     m, &blob, &head) != hpe::Status::kOk) {
      state.SkipWithError("no head in the benchmark scene");
      return;
    }
    benchmark::DoNotOptimize(head);
  }
  state.SetLabel(std::to_string(s.kW) + "x" + std::to_string(s.kH));
}
BENCHMARK(BM_DepthSilhouette)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
