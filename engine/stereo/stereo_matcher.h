// Stereo block matching on rectified 8-bit gray pairs (thesis 2.2, SVS-style):
// prefilter (x-Sobel or LoG for SAD, 3x3 binomial smoothing for census) ->
// SAD or census/Hamming cost over a square window -> winner-take-
// all over num_disparities candidates starting at min_disparity (the horopter
// offset) -> texture test, uniqueness test, left-right check -> 1/16 px
// subpixel -> optional speckle filter -> disparity + confidence.
//
// Units and formats
//   input        8-bit gray, left and right the same size, at most
//                kMaxImageWidth x kMaxImageHeight; any row stride.
//   disparity    int16 in 1/16 px (kDisparityFracBits = 4): d16 = 16 * d where
//                x_right = x_left - d. Invalid pixels hold kInvalidDisparity
//                (INT16_MIN); every valid value lies in
//                [16 * min_disparity - 8, 16 * (min_disparity + num_disparities - 1) + 8].
//   confidence   uint8: 0 for an invalid pixel; otherwise the uniqueness margin
//                255 * (c2 - c1) / c2 rounded (c1 best window cost, c2 best cost
//                more than one disparity away), at least 1. So texture, left-right
//                and uniqueness results are all folded in.
//
// Algorithm (O(1) per pixel and disparity): the per-pixel cost of every
// candidate is summed down each column over block_size rows (updated by one row
// added and one removed per output row), then along the row over block_size
// columns (one column added and one removed per pixel). Pixels whose window or
// whose candidate windows leave the image are invalid: rows y < r or
// y >= H - r, columns x < r + max(0, min_disparity + num_disparities - 1) or
// x >= W - r + min(0, min_disparity) (r = block_size / 2). Ties pick the
// smallest disparity.
//
// Left-right check: the right view's winner for right pixel q is the
// disparity of least window cost over the left pixels q + d (ties: smallest d)
// with LrMode::kFull (every column from r on competes, also those left of the
// output: their candidates read right pixels beyond the image's left edge as
// its first column); with LrMode::kWinners only the left pixels whose own
// winner is q and that passed the texture and uniqueness tests compete (ties:
// leftmost). A left pixel is kept when its disparity
// and that winner differ by at most lr_max_diff pixels.
//
// ROI mode: Compute(..., &roi) writes only the pixels inside roi, and the
// disparity and confidence there are bit-identical to a full-frame run when the
// speckle filter is off (the speckle filter then works inside the ROI only)
// and lr_claimants_inside_roi is false.
// The cost is that of the ROI plus a margin of r rows, and of r columns (or
// num_disparities - 1 columns with the left-right check) on each side.
//
// Memory: every buffer is inside the StereoMatcher object (kWorkspaceBytes at
// the build's capacity); put it in static storage. Compute() never allocates.
// Not thread-safe: one Compute() at a time per object.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/stereo/block_match_kernels.h"

namespace hpe::stereo {

inline constexpr int32_t kMaxDisparities = 128;
inline constexpr int32_t kMinDisparityLowest = -128;
inline constexpr int32_t kMinDisparityHighest = 256;
inline constexpr int kDisparityFracBits = 4;
inline constexpr int16_t kDisparityOne = 1 << kDisparityFracBits;
inline constexpr int16_t kInvalidDisparity = INT16_MIN;
inline constexpr int32_t kMaxBlockSize = 21;
inline constexpr int32_t kMaxPrefilterCap = 31;
// Largest window cost: 441 pixels * 62.
inline constexpr int32_t kMaxWindowCost = kMaxBlockSize * kMaxBlockSize * 2 * kMaxPrefilterCap;

enum class CostKind : uint8_t {
  kSad = 0,     // SAD of prefiltered intensities
  kCensus = 1,  // Hamming distance of sparse 9x7 census codes (32 bits: the checkerboard of the
                // window without its centre) of the images smoothed by a 3x3 binomial
                // ([1 2 1]^T [1 2 1] / 16, rounded; census_smooth) or of the raw images
};

enum class PrefilterKind : uint8_t {
  kSobelX = 0,  // horizontal Sobel [-1 0 1; -2 0 2; -1 0 1], clamped to +-cap
  kLoG = 1,     // Laplacian of a 5x5 binomial Gaussian (SVS-like), /16, clamped to +-cap
};

enum class LrMode : uint8_t {
  kFull = 0,     // right view by its own winner-take-all over every candidate (SVS-style)
  kWinners = 1,  // right view from the left winners only: the least-cost left pixel whose
                 // winner lands on a right pixel claims it (cheaper; OpenCV StereoBM's kind)
};

struct MatcherParams {
  int32_t num_disparities = 64;  // [16, 128], multiple of 16
  int32_t min_disparity = 0;     // [-128, 256] pixels: the horopter offset
  int32_t block_size = 9;        // odd, [5, 21]: SAD / Hamming aggregation window side
  CostKind cost = CostKind::kSad;
  PrefilterKind prefilter = PrefilterKind::kSobelX;
  int32_t prefilter_cap = 31;      // [1, 31]: prefiltered values are clamped to +-cap
  int32_t texture_threshold = 0;   // [0, kMaxWindowCost]: window sum of |prefiltered| below it -> invalid
  // Defaults (uniqueness 5, LrMode::kWinners, census_smooth) from the measured sweep
  // `hpe-bench-stereo --sweep` on the Middlebury pairs (tools/stereo/README.md).
  int32_t uniqueness_ratio = 5;    // [0, 100] percent; 0 = off. Invalid when some cost c more
                                   // than one disparity from the best c1 has c <= c1 + floor(c1 * ratio / 100)
  bool lr_check = true;            // left-right consistency check
  int32_t lr_max_diff = 1;         // [0, 16] pixels
  LrMode lr_mode = LrMode::kWinners;
  // ROI mode with LrMode::kWinners: true lets only the pixels inside the ROI
  // claim right pixels, which saves num_disparities - 1 columns on each side
  // of it; a pixel near the ROI's left or right edge then keeps a disparity
  // that a claimant outside would have taken from it, so near those edges the
  // result is no longer the full frame's. false: bit-identical to a full-frame
  // run. Ignored without an ROI or with LrMode::kFull.
  bool lr_claimants_inside_roi = false;
  bool census_smooth = true;       // census of 3x3-binomial-smoothed images (false: of the raw images)
  bool subpixel = true;            // fit to 1/16 px (subpixel.h); off: whole pixels
  bool subpixel_equiangular = false;  // true: equiangular (V) fit; false: parabola
  int32_t speckle_window = 0;      // [0, 65536] pixels; 0 = off. Connected regions (4-neighbours
                                   // within speckle_range) smaller than this become invalid
  int32_t speckle_range = 16;      // [0, 2048] 1/16 px
  bool reference_kernels = false;  // true: scalar reference kernels instead of the SIMD path
  // Census: keep the window's pixel costs in MatcherScratch::cost_ring when
  // they fit (each computed once); false: the path taken when they do not
  // fit (each computed entering and leaving the window). Same results.
  bool census_cost_ring = true;
};

// Checks every field against its documented range.
Status ValidateParams(const MatcherParams& p);

// The search range that sees depths near_mm .. far_mm (100 <= near < far) of
// camera g: num_disparities the smallest multiple of 16 spanning
// [floor(d(far)), ceil(d(near))] (d(z) = f B / z in pixels), min_disparity
// as low as that allows (0 when it fits, so the background beyond far_mm
// still matches). kOutOfRange when the span needs more than kMaxDisparities
// (p unchanged). Only the two range fields of p are written.
Status RangeForDepths(const CameraGeometry& g, int32_t near_mm, int32_t far_mm, MatcherParams* p);
// The nearest depth a search range sees (mm, rounded): d = min + num - 1.
int32_t NearestDepthMm(const CameraGeometry& g, const MatcherParams& p);

// The matcher's per-frame working memory (prefiltered pair, census rings,
// column sums, row buffers, speckle queue) at this build's capacity. Nothing
// in it survives a Compute() call: the pipeline lends it from its scratch
// arena, where the next stage reuses the same bytes.
struct MatcherScratch {
  static constexpr int32_t kMaxW = kMaxImageWidth;
  static constexpr int32_t kMaxH = kMaxImageHeight;
  static constexpr int32_t kCensusRing = 32;  // >= kMaxBlockSize + 1 rows, power of two
  static constexpr int32_t kSmoothRing = 8;   // >= 7 smoothed rows (the census height), power of two
  static constexpr int32_t kRevLen = kMaxW + kMaxDisparities;
  // Census pixel costs of the block_size rows in the window, used when
  // block_size x (columns summed) x num_disparities fits (block 9 at up to
  // 64 disparities over the full width, more in a region); otherwise every
  // cost is computed twice, once entering and once leaving the window (same
  // results). Sized so that the pipeline's arena does not grow.
  static constexpr size_t kCostRingBytes = size_t{9} * kMaxW * 64;
  uint8_t pre_l[static_cast<size_t>(kMaxW) * kMaxH];
  uint8_t pre_r[static_cast<size_t>(kMaxW) * kMaxH];
  uint32_t census_l[kCensusRing][kMaxW];
  uint32_t census_r[kCensusRing][kMaxW];
  uint8_t smooth_l[kSmoothRing][kMaxW];
  uint8_t smooth_r[kSmoothRing][kMaxW];
  uint8_t rev_add[kRevLen];
  uint8_t rev_sub[kRevLen];
  uint32_t rev32_add[kRevLen];
  uint32_t rev32_sub[kRevLen];
  int16_t colsum[static_cast<size_t>(kMaxW) * kMaxDisparities];
  uint8_t cost_ring[kCostRingBytes];
  int16_t sums[kMaxDisparities];
  int16_t wta_best[kMaxW];
  int16_t wta_c1[kMaxW];
  int16_t wta_c2[kMaxW];
  int16_t wta_cm[kMaxW];
  int16_t wta_cp[kMaxW];
  int32_t tex_col[kMaxW];
  int16_t tex_win[kMaxW];
  int16_t rb_cost[kRevLen];
  int16_t rb_k[kRevLen];
  int16_t row_disp[kMaxW];
  uint8_t row_conf[kMaxW];
  uint32_t speckle_queue[static_cast<size_t>(kMaxW) * kMaxH];
  uint32_t speckle_seen[(static_cast<size_t>(kMaxW) * kMaxH + 31) / 32];
};

class StereoMatcher {
 public:
  using Scratch = MatcherScratch;
  static constexpr int32_t kMaxW = Scratch::kMaxW;
  static constexpr int32_t kMaxH = Scratch::kMaxH;
  static constexpr int32_t kCensusRing = Scratch::kCensusRing;
  static constexpr int32_t kSmoothRing = Scratch::kSmoothRing;
  static constexpr int32_t kRevLen = Scratch::kRevLen;
  // Memory plan (pipeline.h): bytes the matcher object keeps, and the scratch
  // it borrows for each Compute().
  static constexpr size_t PersistentBytes();
  static constexpr size_t ScratchBytes() { return sizeof(Scratch); }

  // Validates params once. scratch: caller-owned, must outlive the matcher
  // and may be reused by others between Compute() calls.
  Status Init(const MatcherParams& params, Scratch* scratch);
  const MatcherParams& params() const { return params_; }
  const char* kernel_name() const { return kernels_ ? kernels_->name : "none"; }

  // left, right: rectified gray images of equal size (any stride; borrowed for
  // the call). disparity: caller-owned int16 view of the same size (stride a
  // multiple of 2 bytes). confidence:
  // caller-owned view of the same size, or an empty view to skip it. roi: null
  // for the full frame, otherwise a rectangle inside the image; only its pixels
  // are written.
  Status Compute(ConstGrayView left, ConstGrayView right, ImageView<int16_t> disparity,
                 GrayView confidence, const Rect* roi = nullptr);

 private:
  // Rows [y0, y1), columns [x0, x1] (inclusive) of src into dst (stride = width).
  void PrefilterRows(ConstGrayView src, int32_t y0, int32_t y1, int32_t x0, int32_t x1, uint8_t* dst) const;
  // rows[i]: row y + i - 3 (clamped to the image) of the image the codes are made of.
  void CensusRow(const uint8_t* const* rows, int32_t w, int32_t x0, int32_t x1, uint32_t* dst) const;
  // Row y of src through the 3x3 binomial (replicated borders): columns
  // x0..x1 (inclusive, inside the image) of dst.
  void SmoothRow(ConstGrayView src, int32_t y, int32_t x0, int32_t x1, uint8_t* dst) const;
  void SpeckleFilter(ImageView<int16_t> disp, GrayView conf, const Rect& r);

  MatcherParams params_{};
  bool initialised_ = false;
  const kernels::KernelSet* kernels_ = nullptr;
  MatcherScratch* ws_ = nullptr;  // borrowed from Init's caller
};

constexpr size_t StereoMatcher::PersistentBytes() { return sizeof(StereoMatcher); }

}  // namespace hpe::stereo
