// Multi-scale Viola-Jones face detection in integers, mirroring OpenCV 4's
// CascadeClassifier::detectMultiScale (HAAR, BOOST) step by step:
//  1. scales: factor f_k = scale_factor^k (k = 0, 1, ...); window size
//     round(W * f) x round(H * f); stop when the window is larger than the
//     image or than max size; skip windows smaller than min size;
//  2. per scale the image is resized to round(img_w / f) x round(img_h / f)
//     (detect_resize.h), integral images are built (integral_image.h) and the
//     classifier window (fixed W x H) is scanned with step 2 pixels
//     (f < 2) or 1 pixel (f >= 2) in x and y; after a window rejected by the
//     first stage the next x step is skipped, as OpenCV does;
//  3. each accepted window gives the candidate (round(x * f), round(y * f),
//     round(W * f), round(H * f)) in input-image pixels;
//  4. grouping (OpenCV groupRectangles, eps 0.2): candidates are joined into
//     classes by "similar" (every edge within (min w + min h) / 10), each class
//     becomes the rounded average rectangle with its member count; classes
//     with count <= min_neighbors are dropped, as are classes inside a larger
//     one (by 20 % of its size) that has more members. min_neighbors 0 returns
//     the raw candidates.
//
// The scan evaluates several windows at once where the CPU has a lane
// kernel for the cascade (cascade_lanes.h: AVX2, NEON; stump cascades); the
// windows scanned, their verdicts and so the detections are the scalar
// path's (DetectParams::reference_kernels).
//
// Fixed point: scale_factor is Q8.24, factors are kept in Q32 (uint64).
// Storage: the detector owns its pyramid image, integral images, compiled
// cascade and candidate table (about 5 MB at 640x480): keep it in static
// storage. The Cascade passed to Init must outlive the detector. Detect makes
// no heap allocation and is deterministic on every architecture.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/face/cascade.h"
#include "engine/face/cascade_lanes.h"
#include "engine/face/integral_image.h"

namespace hpe::face {

inline constexpr int32_t kMaxFaceCandidates = 8192;
inline constexpr int32_t kMaxFaces = 1024;
// 1.1 in Q8.24 (OpenCV's default scale factor), rounded.
inline constexpr uint32_t kDefaultScaleFactorQ24 = 18454938u;
// >= 1.01: the scans of all scales cost about 1 / (1 - f^-2) full-resolution
// scans (about 50 at 1.01, 5.8 at 1.1); a factor nearer 1 makes the work per
// image unbounded in practice (1.0001: about 5000 scans, minutes per image).
inline constexpr uint32_t kMinScaleFactorQ24 = 16944988u;  // 1.01 in Q8.24, rounded to nearest
inline constexpr uint32_t kMaxScaleFactorQ24 = 4u << 24;         // <= 4.0

struct DetectParams {
  uint32_t scale_factor_q24 = kDefaultScaleFactorQ24;  // [1.01, 4.0] in Q8.24
  int32_t min_neighbors = 3;                            // 0..1000; 0 = no grouping
  int32_t min_width = 0, min_height = 0;                // pixels, 0..kMaxImageWidth/Height; 0 = none
  int32_t max_width = 0, max_height = 0;                // pixels; 0 = the image size
  // true: the scalar window evaluation only (the SIMD lane kernels'
  // reference, cascade_lanes.h); the detections are the same either way.
  bool reference_kernels = false;
};

// A span of consecutive scales k (factor scale_factor^k, k = 0 the
// cascade's own window size) that one Detect call scans: first <= k < end.
// The default is every scale. A scan spread over several frames gives each
// frame one span (FaceDetector::SplitScales).
inline constexpr int32_t kAllScales = 1 << 20;
struct ScaleSpan {
  int32_t first = 0;
  int32_t end = kAllScales;
};
inline constexpr int32_t kMaxScanParts = 16;

struct FaceDetections {
  int32_t count = 0;
  Rect faces[kMaxFaces];
  int32_t neighbors[kMaxFaces] = {};  // members of each face's class (1 without grouping)
  int32_t candidates = 0;             // accepted windows before grouping
  bool truncated = false;             // more than kMaxFaceCandidates / kMaxFaces: extra dropped
  int32_t windows_scanned = 0;        // windows the classifier ran on, all scales
};

// floor(sqrt(x)) for every x < 2^62, exactly as Isqrt64 (core/int_math.h)
// but in a few dozen cycles: an 11-bit table estimate (built at compile time
// from Isqrt64), two Newton steps and an exact final correction.
uint32_t IsqrtFast64(uint64_t x);

// Range checks of DetectParams (kInvalidArgument when out of range).
Status ValidateDetectParams(const DetectParams& p);

// Working memory of GroupFaceRects (about 230 KB: static storage).
struct GroupScratch {
  int32_t parent[kMaxFaceCandidates];
  int32_t label[kMaxFaceCandidates];
  int32_t sum[kMaxFaceCandidates][4];
  int32_t count[kMaxFaceCandidates];
};

// Groups raw candidates into *out (OpenCV groupRectangles rules, see the
// header comment); 0 <= n <= kMaxFaceCandidates, min_neighbors >= 0. Faces
// come in the order of their classes' first member.
Status GroupFaceRects(const Rect* rects, int32_t n, int32_t min_neighbors, GroupScratch* scratch,
                      FaceDetections* out);

// The detector's per-frame working memory at this build's capacity.
struct DetectScratch {
  uint8_t pyramid[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight];
  IntegralImage integral;
  Rect candidates[kMaxFaceCandidates];
  GroupScratch group;
};

class FaceDetector {
 public:
  using Scratch = DetectScratch;
  // Compiles the cascade's rects into integral-image offsets once; validates
  // params. The cascade must stay alive and unchanged while the detector runs.
  // Validates params and compiles the cascade once. scratch: caller-owned,
  // must outlive the detector; others may reuse it between calls.
  Status Init(const Cascade* cascade, const DetectParams& params, Scratch* scratch);

  // Detects faces in an 8-bit gray image of at most kMaxImageWidth x
  // kMaxImageHeight. kNotInitialised before a successful Init.
  // scales: only the scales in the span are scanned (grouping sees only
  // their candidates); first < end, first >= 0.
  Status Detect(ConstGrayView image, FaceDetections* out, ScaleSpan scales = ScaleSpan{});

  // Splits the scan of a width x height image into `parts` (1..kMaxScanParts)
  // spans of consecutive scales with about equal work (windows scanned,
  // counted before the first stage's skips), in scale order: the spans follow
  // each other and cover every scale the image has. (Spans that shared the
  // scale at each cut cost 20-40 % more windows and are not needed: a face
  // leaves windows at several positions of each scale.) The result is a
  // function of the arguments and params alone. Fewer spans than asked
  // (*count) when the image has fewer scales than that.
  Status SplitScales(int32_t width, int32_t height, int32_t parts, ScaleSpan* spans, int32_t* count) const;

  // The scales whose window width (pixels) lies in [min_width, max_width]; a
  // span past every scale (nothing scanned) when none does.
  ScaleSpan SpanForWidths(int32_t min_width, int32_t max_width) const;

  // Evaluates the classifier on the window whose top-left corner is (x, y) in
  // the integral images last built by Detect or by BuildIntegral: > 0
  // accepted, 0 rejected by stage 0, -s rejected by stage s, -1 also for a
  // window refused by the variance gate or lying outside.
  int32_t EvaluateWindow(int32_t x, int32_t y) const;
  // The lane kernel Detect uses (nullptr: the scalar path), and its verdicts
  // (cascade_lanes.h: 1, 0, -1) for the windows (x + i * step, y), i <
  // lanes, in the same integral images; the windows up to x + lanes * step
  // - 1 must lie inside them (else kOutOfRange). For the twin tests.
  const lanes::Kernel* lane_kernel() const { return lanes_; }
  Status EvaluateLanes(int32_t x, int32_t y, int32_t step, int32_t* r) const;
  Status BuildIntegral(ConstGrayView image);

  const DetectParams& params() const { return params_; }

  // Memory plan (pipeline.h): the compiled cascade stays in the object; the
  // pyramid level, integral images, candidates and grouping table are
  // borrowed for each Detect() / BuildIntegral() and mean nothing after
  // EvaluateWindow's last use.
  static constexpr size_t PersistentBytes();
  static constexpr size_t ScratchBytes() { return sizeof(Scratch); }

 private:
  using CompiledNode = lanes::Node;
  // The windows of scale k (0 if it is not scanned) for a w x h image; false
  // past the last scale.
  bool ScaleWindows(int32_t w, int32_t h, uint64_t f, int64_t* windows) const;
  int32_t EvalAt(const uint32_t* ps, const uint64_t* pq) const;
  int32_t NodeGoesLeft(const CompiledNode& n, const uint32_t* ps, int64_t nfq) const;
  const Cascade* cascade_ = nullptr;
  DetectParams params_;
  bool ready_ = false;
  int32_t norm_ofs_[4] = {};
  uint64_t norm_area_ = 0;
  int32_t shift_ = 0;
  CompiledNode nodes_[kMaxCascadeNodes];
  lanes::View view_;
  const lanes::Kernel* lanes_ = nullptr;
  Scratch* ws_ = nullptr;    // borrowed from Init's caller
  bool integral_built_ = false;  // the scratch holds integral images (until someone else uses it)
};

constexpr size_t FaceDetector::PersistentBytes() { return sizeof(FaceDetector); }

}  // namespace hpe::face
