// The fixed-point detector (engine/face/detect.h): variance normalisation and
// node comparisons as literals, grouping rules, parameters, no heap.
#include <gtest/gtest.h>

#include <cmath>

#include <cstdint>
#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/face/cascade.h"
#include "engine/face/detect.h"
#include "tests/face/synthetic_cascade.h"
#include "tests/support/heap_guard.h"
#include "tools/lib/cascade/haar_cascade.h"

namespace hpe::face {
namespace {

constexpr int32_t kGoldenCount = 26;
constexpr uint64_t kGoldenHash = 0x579c911140573851ull;

Cascade g_cascade;
WithScratch<FaceDetector> g_detector;
FaceDetections g_faces;
GroupScratch g_scratch;

void LoadSynthetic(const std::string& stump_threshold) {
  const std::vector<uint8_t> blob = test::SyntheticCascadeBlob(stump_threshold);
  ASSERT_FALSE(blob.empty());
  ASSERT_EQ(LoadCascadeBlob(blob, &g_cascade), Status::kOk);
  ASSERT_EQ(g_detector.Init(&g_cascade, DetectParams{}), Status::kOk);
}

// 6x6: columns 0..2 = lo, 3..5 = hi.
std::vector<uint8_t> HalfImage(uint8_t lo, uint8_t hi) {
  std::vector<uint8_t> px(36);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) px[y * 6 + x] = x < 3 ? lo : hi;
  return px;
}

int32_t Evaluate(const std::vector<uint8_t>& px) {
  EXPECT_EQ(g_detector.BuildIntegral(ConstGrayView(px.data(), 6, 6)), Status::kOk);
  return g_detector.EvaluateWindow(0, 0);
}

TEST(CascadeDetect, VarianceNormalisationLiterals) {
  // Inner 4x4 of HalfImage(0, 100): s = 800, q = 80000, A = 16,
  // nf2 = 16 * 80000 - 800^2 = 640000, nf = 800. Feature 0: F = -1800 + 2 * 1800
  // = 1800, F / nf = 2.25 exactly.
  const std::vector<uint8_t> img = HalfImage(0, 100);
  // t = 2.25: F < t * nf is false -> right leaf (+1) passes stage 0; stage 1 rejects.
  LoadSynthetic("2.25");
  EXPECT_EQ(Evaluate(img), -1);
  // t one float step above 2.25 (2.25 + 2^-22): left leaf (-1) -> stage 0 rejects.
  LoadSynthetic("2.2500003");
  EXPECT_EQ(g_cascade.nodes[0].threshold, (9 << 27) + 128);
  EXPECT_EQ(Evaluate(img), 0);
  LoadSynthetic("2.2499997");
  EXPECT_EQ(Evaluate(img), -1);
}

TEST(CascadeDetect, StageTwoTreeWalk) {
  LoadSynthetic("1.0");
  // Stage 1 node 0: feature 1 (bottom vs whole) = 0 < 0.1 * 800 -> node 1:
  // feature 2 = 1800 < 3 * 800 -> leaf -0.5 < 0.2: rejected at stage 1.
  EXPECT_EQ(Evaluate(HalfImage(0, 100)), -1);
  // Bottom rows bright: feature 1 large -> right leaf 0.5 >= 0.2: accepted.
  std::vector<uint8_t> px(36);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) px[y * 6 + x] = static_cast<uint8_t>((y >= 3 ? 150 : 0) + (x >= 3 ? 100 : 0));
  EXPECT_EQ(Evaluate(px), 1);
  EXPECT_EQ(g_detector.lane_kernel(), nullptr) << "a cascade with trees takes the scalar path";
}

TEST(CascadeDetect, VarianceGateRejectsFlatWindows) {
  LoadSynthetic("1.0");
  EXPECT_EQ(Evaluate(std::vector<uint8_t>(36, 50)), -1);  // nf = 0
  // Checkerboard 40/60: standard deviation exactly 10 -> nf2 = 100 A^2: refused.
  std::vector<uint8_t> px(36);
  for (int i = 0; i < 36; ++i) px[i] = ((i % 6 + i / 6) % 2) ? 60 : 40;
  EXPECT_EQ(Evaluate(px), -1);
  // 39/61: deviation 11, past the gate; rejected or accepted by the stages, not -1 from the gate:
  // feature 0 = F ~ 0 < t nf -> left -> stage 0 rejects (0).
  for (int i = 0; i < 36; ++i) px[i] = ((i % 6 + i / 6) % 2) ? 61 : 39;
  EXPECT_EQ(Evaluate(px), 0);
  EXPECT_EQ(g_detector.EvaluateWindow(1, 0), -1);  // outside
}

TEST(CascadeDetect, GroupingFollowsOpenCvRules) {
  const Rect r[] = {{10, 10, 24, 24}, {11, 10, 24, 24}, {10, 12, 25, 25}, {100, 100, 24, 24}};
  ASSERT_EQ(GroupFaceRects(r, 4, 2, &g_scratch, &g_faces), Status::kOk);
  ASSERT_EQ(g_faces.count, 1);
  EXPECT_EQ(g_faces.faces[0], (Rect{10, 11, 24, 24}));  // rounded means of 31/3, 32/3, 73/3, 73/3
  EXPECT_EQ(g_faces.neighbors[0], 3);
  ASSERT_EQ(GroupFaceRects(r, 4, 0, &g_scratch, &g_faces), Status::kOk);
  EXPECT_EQ(g_faces.count, 4);
  // Ties round to even: x = 10.5 -> 10, 11.5 -> 12.
  const Rect t[] = {{10, 11, 30, 30}, {11, 12, 30, 30}, {200, 200, 30, 30}, {201, 200, 30, 30}};
  ASSERT_EQ(GroupFaceRects(t, 2, 1, &g_scratch, &g_faces), Status::kOk);
  ASSERT_EQ(g_faces.count, 1);
  EXPECT_EQ(g_faces.faces[0], (Rect{10, 12, 30, 30}));
  // A small class inside a big one with more members is dropped.
  std::vector<Rect> v;
  for (int i = 0; i < 5; ++i) v.push_back({50, 50, 60, 60});
  for (int i = 0; i < 2; ++i) v.push_back({60, 60, 24, 24});
  ASSERT_EQ(GroupFaceRects(v.data(), static_cast<int32_t>(v.size()), 1, &g_scratch, &g_faces), Status::kOk);
  ASSERT_EQ(g_faces.count, 1);
  EXPECT_EQ(g_faces.faces[0], (Rect{50, 50, 60, 60}));
  EXPECT_EQ(g_faces.neighbors[0], 5);
  // Transitive classes: a-b similar, b-c similar, a-c not.
  const Rect chain[] = {{0, 0, 50, 50}, {9, 0, 50, 50}, {18, 0, 50, 50}};
  ASSERT_EQ(GroupFaceRects(chain, 3, 2, &g_scratch, &g_faces), Status::kOk);
  ASSERT_EQ(g_faces.count, 1);
  EXPECT_EQ(g_faces.faces[0], (Rect{9, 0, 50, 50}));
  EXPECT_EQ(GroupFaceRects(r, -1, 1, &g_scratch, &g_faces), Status::kInvalidArgument);
  EXPECT_EQ(GroupFaceRects(r, kMaxFaceCandidates + 1, 1, &g_scratch, &g_faces), Status::kInvalidArgument);
}

TEST(CascadeDetect, ParamsValidatedAtInit) {
  LoadSynthetic("1.0");
  DetectParams p;
  p.scale_factor_q24 = 1u << 24;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  p = DetectParams{};
  p.scale_factor_q24 = (4u << 24) + 1;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  // Below 1.01 the work per image has no practical bound (issue 13: 1.0001
  // ran for minutes): refused; 1.01 itself is accepted.
  p.scale_factor_q24 = static_cast<uint32_t>(1.0001 * 16777216.0);
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  p.scale_factor_q24 = kMinScaleFactorQ24 - 1;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  p.scale_factor_q24 = static_cast<uint32_t>(std::llround(1.01 * 16777216.0));
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  p = DetectParams{};
  p.min_neighbors = -1;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  p = DetectParams{};
  p.min_width = kMaxImageWidth + 1;
  EXPECT_EQ(g_detector.Init(&g_cascade, p), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.Init(nullptr, DetectParams{}), Status::kInvalidArgument);
  static WithScratch<FaceDetector> fresh;
  const uint8_t px[64] = {};
  EXPECT_EQ(fresh.Detect(ConstGrayView(px, 8, 8), &g_faces), Status::kNotInitialised);
}

// A synthetic scene: a dark oval "face" with eyes and mouth on a gradient.
std::vector<uint8_t> Scene(int w, int h) {
  std::vector<uint8_t> px(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int v = 60 + (x * 100) / w + ((x * 7 + y * 13) % 17);
      const int dx = x - w / 2, dy = y - h / 2;
      if (dx * dx * 16 + dy * dy * 9 < 30 * 30 * 16) v = 170;
      if ((dy + 10) * (dy + 10) + (dx - 12) * (dx - 12) < 25 || (dy + 10) * (dy + 10) + (dx + 12) * (dx + 12) < 25)
        v = 30;
      if (dy > 12 && dy < 17 && dx > -10 && dx < 10) v = 60;
      px[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(v);
    }
  return px;
}

// OpenCV's frontal-face cascade (Debian's opencv-data) into g_cascade: ""
// when loaded, else why not (the test skips).
std::string LoadFrontalFace() {
  std::vector<uint8_t> blob;
  std::string err;
  if (!tools::LoadCascadeFileAsBlob(tools::DefaultFrontalFaceCascadePath(), &blob, &err)) return err;
  return LoadCascadeBlob(blob, &g_cascade) == Status::kOk ? "" : "the cascade blob is refused";
}

// Scene() with texture, so that many windows pass the variance gate.
std::vector<uint8_t> TexturedScene(int32_t w, int32_t h, uint32_t seed) {
  std::vector<uint8_t> img = Scene(w, h);
  uint32_t state = seed;
  for (auto& v : img) {
    state = state * 1664525u + 1013904223u;
    v = static_cast<uint8_t>((v * 3 + (state >> 26)) / 4 + 8);
  }
  return img;
}

TEST(CascadeDetect, RealCascadeNoHeapAndDeterministic) {
  const std::string missing = LoadFrontalFace();
  if (!missing.empty()) GTEST_SKIP() << missing << ": skipped";
  DetectParams p;
  p.min_neighbors = 0;
  ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  const std::vector<uint8_t> img = Scene(160, 120);
  const ConstGrayView view(img.data(), 160, 120);
  int64_t allocations = 0;
  {
    test::HeapGuard guard;
    ASSERT_EQ(g_detector.Detect(view, &g_faces), Status::kOk);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0) << "the detector allocated on the heap";
  const int32_t n = g_faces.count;
  std::vector<Rect> first(g_faces.faces, g_faces.faces + n);
  ASSERT_EQ(g_detector.Detect(view, &g_faces), Status::kOk);
  ASSERT_EQ(g_faces.count, n);
  for (int32_t i = 0; i < n; ++i) EXPECT_EQ(g_faces.faces[i], first[i]);
  // Every raw window lies inside the image and has a cascade-window multiple size.
  for (int32_t i = 0; i < n; ++i) {
    EXPECT_GE(g_faces.faces[i].x, 0);
    EXPECT_LE(g_faces.faces[i].x + g_faces.faces[i].w, 160 + 1);
    EXPECT_GE(g_faces.faces[i].w, 24);
  }
  // Larger than the capacity: refused.
  static uint8_t big[(kMaxImageWidth + 1) * 4];
  EXPECT_EQ(g_detector.Detect(ConstGrayView(big, kMaxImageWidth + 1, 4), &g_faces), Status::kCapacityExceeded);
  // Smaller than the window: no faces, not an error.
  ASSERT_EQ(g_detector.Detect(ConstGrayView(img.data(), 20, 20, 160), &g_faces), Status::kOk);
  EXPECT_EQ(g_faces.count, 0);
}

// The lane kernels (cascade_lanes.h) against the scalar window evaluation:
// on every target a SIMD kernel is chosen for OpenCV's stump cascade (AVX2
// where the CPU has it on x86-64, NEON on ARM), its verdict for every window
// of a textured scene, at steps 1 and 2, is the scalar one (1 accepted, 0
// stage 0, -1 otherwise) or kSkipped where the scan skips it, and Detect gives the same raw windows and count of
// windows scanned with it and with the scalar path. (Windows accepted by
// every stage: PipelineDemo.DetectorLaneKernelsFindTheSameWindowsOnTheDemo.)
TEST(CascadeDetect, LaneKernelsAgreeWithTheScalarWindows) {
  const std::string missing = LoadFrontalFace();
  if (!missing.empty()) GTEST_SKIP() << missing << ": skipped";
  DetectParams p;
  p.min_neighbors = 0;
  ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  const lanes::Kernel* k = g_detector.lane_kernel();
#if defined(HPE_FACE_HAVE_AVX2_LANES)
  if (!Avx2Usable()) GTEST_SKIP() << "no AVX2 on this CPU: the scalar path is the only one";
  ASSERT_NE(k, nullptr);
  EXPECT_STREQ(k->name, "avx2");
#elif defined(HPE_FACE_HAVE_NEON_LANES)
  ASSERT_NE(k, nullptr);
  EXPECT_STREQ(k->name, "neon");
#else
  GTEST_SKIP() << "no lane kernel on this target";
#endif
  const int32_t w = 200, h = 150;
  // The scene at half size: its face about 30 px wide, near the cascade's 24.
  const auto half = [](const std::vector<uint8_t>& big, int32_t bw, int32_t bh) {
    std::vector<uint8_t> out(static_cast<size_t>(bw / 2) * (bh / 2));
    for (int32_t y = 0; y < bh / 2; ++y)
      for (int32_t x = 0; x < bw / 2; ++x) {
        const uint8_t* a = big.data() + static_cast<size_t>(2 * y) * bw + 2 * x;
        out[static_cast<size_t>(y) * (bw / 2) + x] = static_cast<uint8_t>((a[0] + a[1] + a[bw] + a[bw + 1] + 2) / 4);
      }
    return out;
  };
  int64_t windows = 0, accepted = 0, deep = 0;
  for (uint32_t seed : {1u, 2u}) {
    const std::vector<uint8_t> img = seed == 1 ? half(Scene(2 * w, 2 * h), 2 * w, 2 * h) : TexturedScene(w, h, seed);
    ASSERT_EQ(g_detector.BuildIntegral(ConstGrayView(img.data(), w, h)), Status::kOk);
    for (int32_t step : {1, 2}) {
      for (int32_t y = 0; y + 24 <= h; ++y) {
        for (int32_t x = 0; x + k->lanes * step - 1 + 24 <= w; ++x) {
          int32_t r[16];
          ASSERT_EQ(g_detector.EvaluateLanes(x, y, step, r), Status::kOk);
          bool skip = false;  // the scan's rule: the window after a stage-0 rejection is skipped
          for (int32_t i = 0; i < k->lanes; ++i) {
            const int32_t v = g_detector.EvaluateWindow(x + i * step, y);
            const int32_t want = skip ? lanes::kSkipped : v > 0 ? 1 : (v == 0 ? 0 : -1);
            ASSERT_EQ(r[i], want) << x + i * step << "," << y << " step " << step;
            skip = !skip && v == 0;
            ++windows;
            accepted += v > 0;
            deep += v < -3;
          }
        }
      }
    }
  }
  RecordProperty("windows", static_cast<int>(windows));
  RecordProperty("accepted", static_cast<int>(accepted));  // 0 here: the demo's faces are in pipeline_test
  EXPECT_GT(deep, 1000) << "many windows go past stage 3";
  int32_t r[16];
  EXPECT_EQ(g_detector.EvaluateLanes(w - 24, 0, 1, r), Status::kOutOfRange);
  EXPECT_EQ(g_detector.EvaluateLanes(0, 0, 3, r), Status::kInvalidArgument);
  // Whole detections, raw windows: the same with either path.
  for (uint32_t seed : {1u, 3u}) {
    const std::vector<uint8_t> img = seed == 1 ? Scene(w, h) : TexturedScene(w, h, seed);
    ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
    ASSERT_EQ(g_detector.Detect(ConstGrayView(img.data(), w, h), &g_faces), Status::kOk);
    const std::vector<Rect> simd(g_faces.faces, g_faces.faces + g_faces.count);
    const int32_t scanned = g_faces.windows_scanned;
    DetectParams ps = p;
    ps.reference_kernels = true;
    ASSERT_EQ(g_detector.Init(&g_cascade, ps), Status::kOk);
    EXPECT_EQ(g_detector.lane_kernel(), nullptr);
    ASSERT_EQ(g_detector.Detect(ConstGrayView(img.data(), w, h), &g_faces), Status::kOk);
    EXPECT_EQ(std::vector<Rect>(g_faces.faces, g_faces.faces + g_faces.count), simd);
    EXPECT_EQ(g_faces.windows_scanned, scanned);
  }
}

// Same bytes on x86-64, aarch64 and armhf (the cross builds run this under
// qemu): raw windows of the real cascade on a synthetic 200x150 scene, every
// scale and position folded into one FNV-1a hash.
TEST(CascadeDetect, GoldenRawWindowsAcrossArchitectures) {
  const std::string missing = LoadFrontalFace();
  if (!missing.empty()) GTEST_SKIP() << missing << ": skipped";
  DetectParams p;
  p.min_neighbors = 0;
  p.scale_factor_q24 = 20132659u;  // 1.2
  ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  const std::vector<uint8_t> img = TexturedScene(200, 150, 12345);
  ASSERT_EQ(g_detector.Detect(ConstGrayView(img.data(), 200, 150), &g_faces), Status::kOk);
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](int32_t v) {
    for (int k = 0; k < 4; ++k) {
      h ^= static_cast<uint8_t>(static_cast<uint32_t>(v) >> (8 * k));
      h *= 1099511628211ull;
    }
  };
  mix(g_faces.count);
  for (int32_t i = 0; i < g_faces.count; ++i) {
    mix(g_faces.faces[i].x);
    mix(g_faces.faces[i].y);
    mix(g_faces.faces[i].w);
    mix(g_faces.faces[i].h);
  }
  // Stage reached by every window of the first scale, also hashed.
  ASSERT_EQ(g_detector.BuildIntegral(ConstGrayView(img.data(), 200, 150)), Status::kOk);
  for (int32_t y = 0; y + 24 <= 150; y += 3)
    for (int32_t x = 0; x + 24 <= 200; x += 3) mix(g_detector.EvaluateWindow(x, y));
  std::printf("golden: count %d hash 0x%016llx\n", g_faces.count, static_cast<unsigned long long>(h));
  EXPECT_EQ(g_faces.count, kGoldenCount);
  EXPECT_EQ(h, kGoldenHash);
}



// A whole-frame scan spread over frames (PipelineConfig::scan_frames): the
// spans follow each other, cover every scale, split the work evenly to
// within one scale's windows, and find together exactly the raw windows of
// the whole scan; SpanForWidths picks the scales of a width band.
TEST(CascadeDetect, ScanSpreadOverScaleSpans) {
  const std::string missing = LoadFrontalFace();
  if (!missing.empty()) GTEST_SKIP() << missing << ": skipped";
  DetectParams p;
  p.min_neighbors = 0;
  ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  constexpr int32_t kW = 320, kH = 240;
  const std::vector<uint8_t> img = TexturedScene(kW, kH, 777);
  const ConstGrayView view(img.data(), kW, kH);
  ASSERT_EQ(g_detector.Detect(view, &g_faces), Status::kOk);
  const int64_t all_windows = g_faces.windows_scanned;
  auto key = [](const Rect& r) { return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.w); };
  std::set<std::string> whole;
  for (int32_t i = 0; i < g_faces.count; ++i) whole.insert(key(g_faces.faces[i]));
  ASSERT_GT(whole.size(), 10u);

  // The windows of each scale on its own: 24 * 1.1^k <= 240, k = 0..24.
  std::vector<int64_t> per_scale;
  for (int32_t k = 0; k < 40; ++k) {
    ASSERT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{k, k + 1}), Status::kOk);
    if (g_faces.windows_scanned > 0) per_scale.push_back(g_faces.windows_scanned);
  }
  ASSERT_EQ(per_scale.size(), 25u);
  const int64_t largest_scale = *std::max_element(per_scale.begin(), per_scale.end());
  ScaleSpan spans[kMaxScanParts];
  int32_t n = 0;
  for (int32_t parts : {2, 3, 4, 6}) {
    SCOPED_TRACE(parts);
    ASSERT_EQ(g_detector.SplitScales(kW, kH, parts, spans, &n), Status::kOk);
    ASSERT_EQ(n, parts);
    EXPECT_EQ(spans[0].first, 0);
    EXPECT_EQ(spans[n - 1].end, kAllScales);
    std::set<std::string> together;
    int64_t sum = 0, most = 0;
    for (int32_t i = 0; i < n; ++i) {
      EXPECT_LT(spans[i].first, spans[i].end);
      if (i > 0) {
        EXPECT_EQ(spans[i].first, spans[i - 1].end);
      }
      ASSERT_EQ(g_detector.Detect(view, &g_faces, spans[i]), Status::kOk);
      for (int32_t j = 0; j < g_faces.count; ++j) together.insert(key(g_faces.faces[j]));
      sum += g_faces.windows_scanned;
      most = std::max<int64_t>(most, g_faces.windows_scanned);
    }
    EXPECT_EQ(together, whole);
    // Each window once; no span more than 1 / parts plus one scale's share.
    EXPECT_EQ(sum, all_windows);
    EXPECT_LE(most, all_windows / parts + largest_scale) << most << " of " << all_windows;
    std::printf("[ %d parts: largest %lld, together %lld of %lld windows ]\n", parts, static_cast<long long>(most),
                static_cast<long long>(sum), static_cast<long long>(all_windows));
  }
  // 1 part: the whole scan; more parts than the image has scales: one per
  // scale at most.
  ASSERT_EQ(g_detector.SplitScales(kW, kH, 1, spans, &n), Status::kOk);
  EXPECT_EQ(n, 1);
  EXPECT_EQ(spans[0].first, 0);
  EXPECT_EQ(spans[0].end, kAllScales);
  ASSERT_EQ(g_detector.SplitScales(40, 30, kMaxScanParts, spans, &n), Status::kOk);
  EXPECT_GE(n, 1);
  EXPECT_LE(n, 3);  // 24, 26, 29 px windows fit a 40x30 image
  // Refused: no parts, too many, no image, a span that is empty or starts before 0.
  EXPECT_EQ(g_detector.SplitScales(kW, kH, 0, spans, &n), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.SplitScales(kW, kH, kMaxScanParts + 1, spans, &n), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.SplitScales(0, kH, 2, spans, &n), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.SplitScales(kW, kH, 2, nullptr, &n), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{3, 3}), Status::kInvalidArgument);
  EXPECT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{-1, 4}), Status::kInvalidArgument);
  // Window widths 24, 26, 29, 32, 35, 39 px at scales 0..5 (1.1^k, rounded).
  const ScaleSpan band = g_detector.SpanForWidths(26, 35);
  EXPECT_EQ(band.first, 1);
  EXPECT_EQ(band.end, 5);
  EXPECT_EQ(g_detector.SpanForWidths(0, 24).first, 0);
  EXPECT_EQ(g_detector.SpanForWidths(0, 24).end, 1);
  EXPECT_EQ(g_detector.SpanForWidths(25, 25).first, kAllScales);  // no scale: nothing scanned
  ASSERT_EQ(g_detector.Detect(view, &g_faces, band), Status::kOk);
  for (int32_t j = 0; j < g_faces.count; ++j) {
    EXPECT_GE(g_faces.faces[j].w, 26);
    EXPECT_LE(g_faces.faces[j].w, 35);
  }
  // A span past the last scale scans nothing.
  ASSERT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{100, 200}), Status::kOk);
  EXPECT_EQ(g_faces.count, 0);
  EXPECT_EQ(g_faces.windows_scanned, 0);
}

// The depth gate (DepthGate): a plain reimplementation of its documented rule
// (cell medians by std::sort, each window's inner half, its band) as the
// oracle. On a textured scene under a disparity map with a region where
// faces of 24..34 px fit, a far region where none does, a saturated region
// (nearer than the matcher sees), an invalid one and a column of noise, the
// gated scan's raw windows are all allowed by the oracle, every ungated raw
// window the oracle allows is found gated too (a window the gate skips can
// no longer make the scan skip its neighbour, so the gated scan may find
// more), it scans fewer windows, and the scalar and lane paths agree.
TEST(CascadeDetect, DepthGateScansOnlyWindowsWhereAFaceOfTheirSizeFits) {
  const std::string missing = LoadFrontalFace();
  if (!missing.empty()) GTEST_SKIP() << missing << ": skipped";
  constexpr int32_t kW = 320, kH = 240;
  const std::vector<uint8_t> img = TexturedScene(kW, kH, 4242);
  const ConstGrayView view(img.data(), kW, kH);
  // The map is larger than the image: the scanned image is its part at (16, 8).
  constexpr int32_t kMapW = kW + 32, kMapH = kH + 16, kX0 = 16, kY0 = 8;
  std::vector<int16_t> map(static_cast<size_t>(kMapW) * kMapH, -32768);
  uint32_t rng = 99;
  for (int32_t y = 0; y < kMapH; ++y) {
    for (int32_t x = 0; x < kMapW; ++x) {
      const int32_t ix = x - kX0;
      int16_t v = -32768;
      if (ix < 100) v = 160;              // 10 px: faces 8..35 px wide fit (B 90 mm)
      else if (ix < 180) v = 32;          // 2 px: none
      else if (ix < 240) v = 480;         // 30 px, saturated: open upward
      else if (ix < 280) v = -32768;      // invalid
      else {                              // noise: 1..40 px, a third invalid
        rng = rng * 1664525u + 1013904223u;
        const uint32_t r = rng >> 16;
        v = r % 3 == 0 ? int16_t{-32768} : static_cast<int16_t>(16 + (r % 625));
      }
      map[static_cast<size_t>(y) * kMapW + x] = v;
    }
  }
  DepthGate gate;
  gate.disparity = ImageView<const int16_t>(map.data(), kMapW, kMapH);
  gate.x0 = kX0;
  gate.y0 = kY0;
  gate.baseline_um = 90'000;
  gate.saturated_q4 = 470;
  gate.unknown_width_px = 60;

  // The oracle.
  const int32_t gw = (kW + kGateCellPx - 1) / kGateCellPx, gh = (kH + kGateCellPx - 1) / kGateCellPx;
  std::vector<int32_t> median(static_cast<size_t>(gw) * gh, 0);
  for (int32_t cy = 0; cy < gh; ++cy) {
    for (int32_t cx = 0; cx < gw; ++cx) {
      std::vector<int32_t> v;
      int32_t samples = 0;
      for (int32_t y = cy * kGateCellPx; y < std::min(kH, (cy + 1) * kGateCellPx); y += 2) {
        for (int32_t x = cx * kGateCellPx; x < std::min(kW, (cx + 1) * kGateCellPx); x += 2) {
          ++samples;
          const int32_t d = map[static_cast<size_t>(y + kY0) * kMapW + x + kX0];
          if (d > 0) v.push_back(d);
        }
      }
      std::sort(v.begin(), v.end());
      if (!v.empty() && 4 * static_cast<int32_t>(v.size()) >= samples) median[cy * gw + cx] = v[(v.size() - 1) / 2];
    }
  }
  auto allowed = [&](const Rect& r) {
    int32_t level = 0;
    while (level + 1 < kGateLevels && (kGateCellPx << (level + 1)) <= r.w / 4) ++level;
    const int32_t cell = kGateCellPx << level, k = 1 << level;
    const int32_t lw = (kW + cell - 1) / cell, lh = (kH + cell - 1) / cell;
    const int32_t x0 = r.x + r.w / 4, x1 = x0 + r.w / 2 - 1, y0 = r.y + r.h / 4, y1 = y0 + r.h / 2 - 1;
    const int32_t cx0 = std::min(x0 / cell, lw - 1), cx1 = std::min(x1 / cell, lw - 1);
    const int32_t cy0 = std::min(y0 / cell, lh - 1), cy1 = std::min(y1 / cell, lh - 1);
    int32_t lo = 1 << 30, hi = -1;
    for (int32_t cy = cy0 * k; cy < std::min((cy1 + 1) * k, gh); ++cy) {
      for (int32_t cx = cx0 * k; cx < std::min((cx1 + 1) * k, gw); ++cx) {
        const int32_t m = median[cy * gw + cx];
        if (m == 0) continue;
        lo = std::min(lo, m);
        hi = std::max(hi, m);
      }
    }
    if (hi < 0) return r.w > gate.unknown_width_px;
    const double band_lo = std::floor(16.0 * r.w * 90.0 / gate.max_face_mm);
    const double band_hi = std::ceil(16.0 * r.w * 90.0 / gate.min_face_mm);
    return lo <= band_hi && (hi >= band_lo || hi >= gate.saturated_q4);
  };
  auto key = [](const Rect& r) { return std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.w); };

  DetectParams p;
  p.min_neighbors = 0;
  ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
  ASSERT_EQ(g_detector.Detect(view, &g_faces), Status::kOk);
  std::set<std::string> ungated_allowed;
  int32_t ungated_refused = 0;
  for (int32_t i = 0; i < g_faces.count; ++i) {
    if (allowed(g_faces.faces[i])) {
      ungated_allowed.insert(key(g_faces.faces[i]));
    } else {
      ++ungated_refused;
    }
  }
  const int32_t ungated_scanned = g_faces.windows_scanned;
  std::printf("[ ungated: %zu raw windows allowed, %d refused ]\n", ungated_allowed.size(), ungated_refused);
  ASSERT_GE(ungated_allowed.size(), 10u);
  ASSERT_GE(ungated_refused, 5);
  std::vector<std::string> gated[2];
  int32_t scanned[2] = {0, 0};
  for (int32_t reference = 0; reference < 2; ++reference) {
    p.reference_kernels = reference == 1;
    ASSERT_EQ(g_detector.Init(&g_cascade, p), Status::kOk);
    ASSERT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{}, &gate), Status::kOk);
    std::set<std::string> found;
    for (int32_t i = 0; i < g_faces.count; ++i) {
      EXPECT_TRUE(allowed(g_faces.faces[i])) << key(g_faces.faces[i]);
      found.insert(key(g_faces.faces[i]));
      gated[reference].push_back(key(g_faces.faces[i]));
    }
    for (const std::string& k : ungated_allowed) EXPECT_EQ(found.count(k), 1u) << k;
    scanned[reference] = g_faces.windows_scanned;
  }
  EXPECT_EQ(gated[0], gated[1]);
  EXPECT_EQ(scanned[0], scanned[1]);
  EXPECT_LT(scanned[0], ungated_scanned * 3 / 4);
  std::printf("[ gated: %d of %d windows scanned, %zu raw windows ]\n", scanned[0], ungated_scanned, gated[0].size());

  // Nothing anywhere: nothing scanned (no scale is resized either).
  std::vector<int16_t> far(map.size(), 16);
  DepthGate none = gate;
  none.disparity = ImageView<const int16_t>(far.data(), kMapW, kMapH);
  ASSERT_EQ(g_detector.Detect(view, &g_faces, ScaleSpan{}, &none), Status::kOk);
  EXPECT_EQ(g_faces.windows_scanned, 0);
  EXPECT_EQ(g_faces.count, 0);

  // Refused: a map that does not cover the image, values out of range.
  auto refused = [&](auto change) {
    DepthGate g = gate;
    change(&g);
    return g_detector.Detect(view, &g_faces, ScaleSpan{}, &g) == Status::kInvalidArgument;
  };
  EXPECT_TRUE(refused([](DepthGate* g) { g->x0 = 33; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->y0 = -1; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->disparity = ImageView<const int16_t>(); }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->baseline_um = 9'999; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->min_face_mm = 312; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->max_face_mm = 2001; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->saturated_q4 = 0; }));
  EXPECT_TRUE(refused([](DepthGate* g) { g->unknown_width_px = kMaxImageWidth + 1; }));
}

}  // namespace
}  // namespace hpe::face
