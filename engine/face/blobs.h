// Connected skin blobs (thesis 2.3.4): 8-connected component labelling of a
// binary mask with a bounded blob table, per-blob box, area, centroid, median
// disparity and mask.
//
// Memory: the label image and union-find tables for the build's capacity
// profile (~2.4 MB at 640x480) are a BlobScratch the caller lends at Init
// (the pipeline lends its arena). Labels after Extract(): blob i of the
// output table has label i + 1; pixels of dropped blobs and background are 0;
// they stay valid until someone else writes the scratch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/static_vector.h"
#include "engine/core/status.h"

namespace hpe::face {

inline constexpr int32_t kMaxBlobs = 64;

struct Blob {
  int32_t x = 0, y = 0, w = 0, h = 0;  // bounding box, pixels
  int32_t area = 0;                    // pixels
  int32_t cx_q4 = 0, cy_q4 = 0;        // centroid, 1/16 px
  // Median of the valid disparities inside the blob, 1/16 px (kNoDisparity if
  // fewer than Params::min_disparity_pixels are valid). Set by MedianDisparity().
  int16_t median_disparity_q4 = 0;
  int32_t valid_disparity_pixels = 0;
};

inline constexpr int16_t kNoDisparity = -1;

// One row of a blob's box (BlobExtractor::RowProfile): the columns of its
// first and last pixel (x0 > x1: no pixel in the row) and the valid
// disparities (1/16 px) of its pixels in the middle third of [x0, x1] (the
// chin and the throat in a frontal view, the cheek and the neck in profile).
struct BlobRow {
  int16_t x0 = 0, x1 = -1;
  int16_t valid = 0;
  int32_t disparity_sum_q4 = 0;
  int32_t extent() const { return x1 >= x0 ? x1 - x0 + 1 : 0; }
};

struct BlobParams {
  int32_t min_area = 64;               // pixels; smaller blobs are dropped. 1..(640*480)
  int32_t min_disparity_pixels = 16;   // for a median. 1..(640*480)
  // With a disparity image, neighbours join only when both disparities are
  // valid and differ by at most this (1/16 px), or both are invalid: a face
  // in front of a skin-coloured poster stays its own blob. 0..4096.
  int32_t max_disparity_step_q4 = 24;
  Status Validate() const;
};

struct BlobScratch {
  static constexpr size_t kPixels = static_cast<size_t>(kMaxImageWidth) * kMaxImageHeight;
  // 8-connectivity: at most one provisional label per 2x2 cell... plus one.
  static constexpr size_t kMaxProvisional = kPixels / 2 + 2;
  static constexpr int32_t kMaxDisparityQ4 = 128 * 16;
  uint32_t labels[kPixels];
  uint32_t parent[kMaxProvisional];
  uint32_t area[kMaxProvisional];  // area per root, then blob index + 1 per root
  uint32_t hist[kMaxDisparityQ4 + 1];
};

class BlobExtractor {
 public:
  using Scratch = BlobScratch;
  static constexpr size_t kPixels = Scratch::kPixels;
  static constexpr size_t kMaxProvisional = Scratch::kMaxProvisional;
  static constexpr int32_t kMaxDisparityQ4 = Scratch::kMaxDisparityQ4;

  // Validates params once; scratch: caller-owned, must outlive the extractor.
  Status Init(const BlobParams& params, Scratch* scratch);
  const BlobParams& params() const { return params_; }

  // Labels `mask` (non-zero = foreground) and fills `out` with the blobs of
  // at least min_area pixels, largest first, at most kMaxBlobs (the rest are
  // dropped and reported by dropped_blobs()).
  Status Extract(ConstGrayView mask, StaticVector<Blob, kMaxBlobs>* out);
  // The same with depth-aware connectivity (see BlobParams::max_disparity_step_q4);
  // `disparity` (int16, 1/16 px, values < 0 or == invalid are invalid) has the mask's size.
  Status Extract(ConstGrayView mask, DisparityView disparity,
                 StaticVector<Blob, kMaxBlobs>* out);

  // Median of `disparity` (int16, 1/16 px; values < 0 or == invalid are
  // invalid) over the pixels of blob `index` (0-based, from the last
  // Extract()). Sets blob->median_disparity_q4 and valid_disparity_pixels.
  Status MedianDisparity(DisparityView disparity, int32_t index, Blob* blob);

  // rows[i] describes row blob.y + i of blob `index` (rows.size() >= its
  // height; the rows beyond it are left alone). `disparity` as in
  // MedianDisparity.
  Status RowProfile(int32_t index, DisparityView disparity, std::span<BlobRow> rows) const;

  // Keeps the top `keep_rows` rows of blob `index` (1 .. its height): the
  // pixels below leave it (label 0), and its box, area and centroid are
  // recomputed into the table and *blob (run MedianDisparity again).
  Status TrimRows(int32_t index, int32_t keep_rows, Blob* blob);

  // 255 on the pixels of blob `index`, 0 elsewhere (out: the mask's size).
  Status BlobMask(int32_t index, GrayView out) const;

  // Label of pixel (x, y) after Extract(): blob index + 1, or 0.
  uint32_t LabelAt(int32_t x, int32_t y) const {
    return ws_->labels[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)];
  }
  int32_t dropped_blobs() const { return dropped_; }


 private:
  uint32_t Find(uint32_t a);
  Status Label(ConstGrayView mask, const ImageView<const int16_t>* disparity, int16_t invalid,
               StaticVector<Blob, kMaxBlobs>* out);

  BlobParams params_;
  Scratch* ws_ = nullptr;  // null until Init
  StaticVector<Blob, kMaxBlobs> last_;
  int32_t width_ = 0, height_ = 0;
  int32_t dropped_ = 0;
};

}  // namespace hpe::face
