// The network's input pattern (thesis 2.4): the head's sampled 3D points ->
// a 24 x 32 grid of cells over the head's bounding box -> one depth and one
// gray value per cell.
//
// Steps, for the samples of one head (HeadSample, engine/core/geometry.h):
//  1. Valid samples: z_mm in [1, kMaxSampleDepthMm]; with PatternGrid::kPixels
//     also u, v >= 0. Others are ignored (not counted in stats.samples).
//  2. Bounding box (thesis 2.4.1) in the grid's coordinates (camera-frame x, y
//     in mm, or pixel u, v): [x_lo, x_hi] x [y_lo, y_hi], the smallest box that
//     encloses all valid samples, or with box_trim_per_mille = t > 0 the
//     k-th and (n-1-k)-th smallest x (and y) with k = floor(n t / 1000), so
//     t per mille of the samples at each end may fall outside; samples outside
//     the box are dropped. Translating to the origin and scaling the box to
//     24 x 32 cm (independent x and y scales, as the thesis' s_x, s_y) and
//     cutting 1 cm cells is, in integers:
//        column c = floor(24 (x - x_lo) / W),  W = x_hi - x_lo + 1
//        row    r = floor(32 (y - y_lo) / H),  H = y_hi - y_lo + 1
//     Row 0 is the top of the head (smallest y, the camera's y points down),
//     column 0 the image-left side.
//  3. One representative per cell (thesis 2.4.2), CellRule:
//       kMean           the mean z and the mean gray of the cell's samples
//                       (each rounded to nearest, ties away from zero);
//       kNearestCentre  the sample nearest to the cell's centre in grid units
//                       (squared distance in 1/1024 cell; ties: the earlier
//                       sample in the span) - a fixed rule in place of the
//                       thesis' random pixel.
//     A cell with no sample is empty.
//  3b. Holes (fill_holes): in one pass over the occupancy as it was after
//     step 3, an empty cell whose left and right neighbours are both filled,
//     or whose upper and lower neighbours are both filled, takes the rounded
//     mean depth and gray of its filled 4-neighbours (2 to 4 of them) and
//     counts as filled from then on. It closes the one-cell holes and stripes
//     left by missing disparities and by a sampling step as wide as a cell.
//  3c. Spans (fill_spans): in each row, then in each column (on the rows'
//     result), every run of empty cells between two filled cells a and b,
//     g cells apart, takes v_j = v_a + round((v_b - v_a) j / g), j = 1..g-1,
//     for depth and gray, and counts as filled: the holes a mask or missing
//     disparities leave inside the head, which would otherwise read as the
//     darkest gray and the farthest depth.
//  4. Depth (thesis 2.4.3), near = bright: over the filled cells' depths z,
//     z_near = the k-th smallest, k = floor(filled * depth_trim_per_mille /
//     1000), z_far = the k-th largest (depth_span_mm > 0: z_far = z_near +
//     depth_span_mm instead); z_far >= z_near + 1 always. A filled cell gets
//        depth = clamp(round(255 (z_far - z) / (z_far - z_near)), 0, 255),
//     an empty cell empty_depth.
//  5. Gray (thesis 2.4.4), histogram equalisation over the filled cells: with
//     cdf(g) = number of filled cells of gray <= g, cdf_min = cdf of the
//     darkest filled gray and N = filled cells,
//        gray = round(255 (cdf(g) - cdf_min) / (N - cdf_min)),  (128 if N == cdf_min)
//     so the darkest filled cell is 0 and the brightest 255; an empty cell
//     gets empty_gray.
//
// Output layout (uint8, activation = value / 255): each half is row-major 32
// rows x 24 columns (index r * 24 + c). kGrayDepth: [768 depth][768 gray]
// (the thesis' pattern: depth above, gray below); kGray: the gray half only;
// kDepth: the depth half only.
//
// Memory: no heap, no static state; Build uses about 18 KiB of stack. Build is
// const and may run on several threads with one builder.
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/geometry.h"
#include "engine/core/status.h"

namespace hpe::pose {

enum class PatternVariant : uint8_t { kGrayDepth = 0, kGray = 1, kDepth = 2 };

// A point in the camera frame (mm; x toward image right, y down, z forward).
struct PointMm {
  int32_t x_mm = 0, y_mm = 0, z_mm = 0;
};

inline constexpr int32_t kPatternCols = 24, kPatternRows = 32, kPatternCells = 768, kMaxPatternInputs = 1536;
static_assert(kPatternCols * kPatternRows == kPatternCells && 2 * kPatternCells == kMaxPatternInputs);

// Input count of a variant: 1536, 768, 768 (0 for a value outside the enum).
constexpr int32_t PatternInputs(PatternVariant v) {
  switch (v) {
    case PatternVariant::kGrayDepth: return kMaxPatternInputs;
    case PatternVariant::kGray: return kPatternCells;
    case PatternVariant::kDepth: return kPatternCells;
  }
  return 0;
}

constexpr bool ValidPatternVariant(PatternVariant v) { return PatternInputs(v) != 0; }

// Name of a variant as `hpe train --variant` spells it: "gray+depth", "gray",
// "depth" ("?" otherwise). Never null.
const char* PatternVariantName(PatternVariant v);

// Largest span Build accepts (the pipeline collects at most 2048 samples).
inline constexpr int32_t kMaxPatternSamples = 8192;
// Deepest valid sample (mm).
inline constexpr int32_t kMaxSampleDepthMm = 65535;

enum class PatternGrid : uint8_t {
  kMillimetres = 0,  // the bounding box and cells in camera-frame x_mm, y_mm (thesis 2.4.1)
  kPixels = 1,       // in rectified-image u, v (less stereo noise in the cell assignment)
};

enum class CellRule : uint8_t {
  kMean = 0,           // mean depth and mean gray of the cell's samples
  kNearestCentre = 1,  // the one sample nearest to the cell's centre
};

struct PatternParams {
  PatternGrid grid = PatternGrid::kMillimetres;
  CellRule cell_rule = CellRule::kMean;
  int32_t box_trim_per_mille = 0;     // [0, 100]: samples left outside the box at each end of x and y
  int32_t depth_trim_per_mille = 20;  // [0, 200]: filled cells left outside [z_near, z_far] at each end
  int32_t depth_span_mm = 0;          // [0, 2000]: 0 = the head's own range; > 0 = z_far - z_near
  int32_t min_samples = 32;           // [1, kMaxPatternSamples]: fewer valid samples -> kNoData
  uint8_t empty_depth = 0;            // value of an empty cell's depth (0 = farther than the head)
  uint8_t empty_gray = 0;             // value of an empty cell's gray
  bool fill_holes = true;             // step 3b
  bool fill_spans = false;            // step 3c
  // Step 2 instead: the box is the fixed 240 x 320 mm window centred on the
  // head's centre (given to Build): x in [cx - 120, cx + 119], y in
  // [cy - 160, cy + 159], so every cell is 1 cm whatever the mask's extent
  // (needs grid kMillimetres; box_trim is not used). Fewer than min_samples
  // samples inside the window: kNoData.
  bool centred_window = false;
};

// Checks every field's range: kOk or kInvalidArgument.
Status ValidatePatternParams(const PatternParams& p);

struct PatternStats {
  int32_t samples = 0;       // valid samples inside the box (used for the cells)
  int32_t filled_cells = 0;  // cells with a value (a sample, or a filled hole): 1..768
  int32_t filled_holes = 0;  // of these, holes filled by steps 3b and 3c
  int32_t z_min_mm = 0;      // z_near: depth mapped to 255
  int32_t z_max_mm = 0;      // z_far: depth mapped to 0
  int32_t box_x_lo = 0, box_x_hi = 0;  // the bounding box, inclusive, in the grid's units (mm or px)
  int32_t box_y_lo = 0, box_y_hi = 0;
};

class PatternBuilder {
 public:
  // Validates p once (kInvalidArgument); until a successful Init, Build
  // returns kNotInitialised.
  Status Init(const PatternParams& p);

  // Builds the pattern of variant v from the head's samples into
  // out[0 .. PatternInputs(v)). The caller owns both spans; out beyond
  // PatternInputs(v) is not touched. stats (optional) receives the figures
  // above. Statuses, in this order: kNotInitialised; kInvalidArgument (v not
  // a variant); kCapacityExceeded (out.size() < PatternInputs(v), or more than
  // kMaxPatternSamples samples); kNoData (an empty span, or fewer than
  // min_samples valid samples). On failure out and *stats are unchanged. No heap.
  // `centre` (the head's centre) is needed with centred_window
  // (kInvalidArgument without it) and not used otherwise.
  Status Build(std::span<const HeadSample> head, PatternVariant v, std::span<uint8_t> out,
               PatternStats* stats = nullptr, const PointMm* centre = nullptr) const;

  const PatternParams& params() const { return params_; }

 private:
  PatternParams params_;
  bool initialised_ = false;
};

}  // namespace hpe::pose
