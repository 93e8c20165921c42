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
// from Isqrt64), then either two Newton steps and an exact final correction
// (IsqrtFast64Newton: two 64-bit divisions) or a binary search of the
// estimate's error bracket (IsqrtFast64Search: multiplies only). IsqrtFast64
// is the search on 32-bit ARM without a divide instruction, where a 64-bit
// division is a libgcc call of about a hundred instructions, and Newton
// elsewhere; both give the same values everywhere.
uint32_t IsqrtFast64(uint64_t x);
uint32_t IsqrtFast64Newton(uint64_t x);
uint32_t IsqrtFast64Search(uint64_t x);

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

// A depth gate for Detect: a window is scanned only where the frame's
// disparity allows a face of its size. The scanned image is cut into cells of
// kGateCellPx x kGateCellPx pixels; a cell's value is the median (the lower
// one of an even count) of the valid disparities (> 0) of every other pixel
// of every other row (the cell's rows and columns 0, 2, 4, ...) when at least
// a quarter of those samples are valid, else none. A window W x H pixels at
// (X, Y) in the scanned image is looked at on the grid of cells 8 x 2^l
// pixels wide, l < kGateLevels the largest with 8 x 2^l <= W / 4 (each such
// cell covering 2^l x 2^l cells): over the cells that its inner half
// [X + W/4, X + W/4 + W/2) x [Y + H/4, Y + H/4 + H/2) touches (the part of a
// face box whose median VerifyFaceByDepth measures; that median lies between
// the lowest and the highest of its parts' medians). It is scanned when the
// range [lowest, highest] of the values of the 8-pixel cells they cover meets
// the window's band [floor(16 W B / max_face_mm), ceil(16 W B / min_face_mm)]
// (1/16 px, B the baseline in mm: the disparities at which a face min..max
// mm wide is W pixels wide), a highest value >= saturated_q4 counting as
// reaching every larger disparity (the face may be nearer than the matcher
// sees). When none of those cells has a value, the window is skipped too (the
// depth check needs a quarter of the inner half valid), unless it is wider
// than unknown_width_px: a face nearer than the matcher's range has no
// measured disparity at all. Skipped windows are neither evaluated nor
// counted in windows_scanned; a scale none of whose windows is allowed is not
// resized.
inline constexpr int32_t kGateCellPx = 8;
inline constexpr int32_t kGateLevels = 4;
inline constexpr int32_t kMaxGateCols = (kMaxImageWidth + kGateCellPx - 1) / kGateCellPx;
inline constexpr int32_t kMaxGateRows = (kMaxImageHeight + kGateCellPx - 1) / kGateCellPx;
// Level l of the gate's cells: at most GateCols(l) x GateRows(l) of them,
// stored row by row from GateCellsBefore(l).
constexpr int32_t GateCols(int32_t l) { return (kMaxGateCols + (1 << l) - 1) >> l; }
constexpr int32_t GateRows(int32_t l) { return (kMaxGateRows + (1 << l) - 1) >> l; }
constexpr int32_t GateCellsBefore(int32_t l) {
  return l == 0 ? 0 : GateCellsBefore(l - 1) + GateCols(l - 1) * GateRows(l - 1);
}
struct DepthGate {
  // Disparity (1/16 px) whose pixel (x0 + x, y0 + y) lies under the scanned
  // image's pixel (x, y); it must cover the whole scanned image. Values <= 0
  // (e.g. stereo::kInvalidDisparity) are invalid.
  ImageView<const int16_t> disparity;
  int32_t x0 = 0, y0 = 0;
  int32_t baseline_um = 0;                   // 10'000 .. 1'000'000
  int32_t min_face_mm = 75, max_face_mm = 312;  // 10 .. 2000, min < max
  int32_t saturated_q4 = 32767;              // 1 .. 32767
  int32_t unknown_width_px = 0;              // 0 .. kMaxImageWidth (0: every window scans such cells)
};

// The detector's per-frame working memory at this build's capacity.
struct DetectScratch {
  uint8_t pyramid[static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight];
  IntegralImage integral;
  Rect candidates[kMaxFaceCandidates];
  GroupScratch group;
  // The depth gate: per level and cell the lowest and highest median (lo >
  // hi: none); per column the lowest and highest of the cell rows under a
  // window row; per scale each window column's code (2 x the first cell of
  // its inner half, + 1 if it reaches one cell further), each window row's
  // band of cell rows, and per band the verdict (1 scan, 0 skip) of each
  // code. (First and last cell rows only step up: at most 2 x rows - 1 bands.)
  int16_t gate_lo[GateCellsBefore(kGateLevels)];
  int16_t gate_hi[GateCellsBefore(kGateLevels)];
  int16_t gate_col_min[kMaxGateCols], gate_col_max[kMaxGateCols];
  int16_t gate_code[kMaxImageWidth / 2 + 1];
  int16_t gate_row_band[kMaxImageHeight / 2 + 1];
  uint8_t gate_band_ok[2 * kMaxGateRows][2 * kMaxGateCols];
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
  // gate: nullptr or a depth gate (DepthGate) of the image; kInvalidArgument
  // when its values are out of range or its map does not cover the image.
  Status Detect(ConstGrayView image, FaceDetections* out, ScaleSpan scales = ScaleSpan{},
                const DepthGate* gate = nullptr);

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
  void BuildGateCells(const DepthGate& gate, int32_t w, int32_t h);
  // The gate's codes, bands and verdicts of one scale; false when it
  // allows none of the scale's windows.
  bool GateScale(const DepthGate& gate, int32_t img_w, int32_t img_h, uint64_t f, int32_t win_w, int32_t win_h,
                 int32_t nx, int32_t ny, int32_t step);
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
