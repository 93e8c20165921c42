// Head from depth alone: the head-and-shoulders silhouette of a person in the
// disparity map (thesis 2.3.2 uses the same evidence to check a face; here it
// finds the head when no frontal face has been seen, or when colour fails:
// a head turned to profile, a skin model learnt under another light).
//
// The disparity map (1/16 px) is reduced to cells of kDepthCellPx x
// kDepthCellPx pixels, sampled at their even rows and columns; a cell's
// disparity is the mean of the valid samples within 1 px of their median,
// and the cell counts only if at least min_cell_share_q8 of its samples are
// such values (the random matches of
// textureless walls and ceilings do not agree with each other and drop out).
// Every cell is then tried as the centre of a head at that cell's depth Z,
// with the template below in millimetres (x right, y down, from the head's
// centre), turned into cells with the focal length at Z. "In band": a cell
// whose depth is within band_mm of Z.
//
//            above:  |x| <= 70, -230 <= y <= -130   at most max_above_share in band
//   side |   head:   |x| <= 70,  -90 <= y <=   90   at least min_head_share of its   | side
//                    valid cells and min_head_cover_share of all its cells in band
//   150 <= |x| <= 260, -110 <= y <= 20: each side at most max_side_share in band
//                    and, of at least min_side_valid_share valid cells, at least
//                    min_side_far_share behind the band (a silhouette needs
//                    seen background: no match is no evidence)
//            body:   |x| <= 220, 200 <= y <= 450    at least min_body_share of its valid
//                    cells and min_body_cover_share of all its cells in band
//
// The best-scoring centre (head share - above share - mean side share + half
// the body share, Q8) is refined at pixel level: the head's mask is the
// pixels within band_mm of the head's depth from the silhouette's top row
// down 275 mm (the body model's head height, neck included), in the columns
// (within 130 mm of the centre) where the skull's top 165 mm is in band; the
// mask then is a Blob scored by the body model (head_model.h) like a skin
// blob.
//
// Memory: the cell table lives in the object (kStaticBytes); no heap.
#pragma once

#include <cstdint>

#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/status.h"
#include "engine/face/blobs.h"
#include "engine/face/head_model.h"

namespace hpe::face {

inline constexpr int32_t kDepthCellPx = 8;
inline constexpr int32_t kMaxDepthCellsX = (kMaxImageWidth + kDepthCellPx - 1) / kDepthCellPx;
inline constexpr int32_t kMaxDepthCellsY = (kMaxImageHeight + kDepthCellPx - 1) / kDepthCellPx;

struct DepthHeadParams {
  int32_t min_cell_share_q8 = 96;     // of a cell's samples agreeing with their median (Q8). 1..256
  int32_t band_mm = 250;              // depth band of the person around the head. 50..1000
  int32_t min_head_share_q8 = 160;    // 62.5 % of the head's valid cells. 0..256
  int32_t min_head_cover_share_q8 = 90;  // 35 % of all its cells. 0..256
  int32_t max_above_share_q8 = 51;    // 20 %. 0..256
  int32_t max_side_share_q8 = 64;     // 25 %. 0..256
  int32_t min_side_far_share_q8 = 128;  // 50 % of a side's valid cells. 0..256
  int32_t min_side_valid_share_q8 = 26;  // 10 % of its cells. 0..256
  int32_t min_body_share_q8 = 128;    // 50 % of the body's valid cells. 0..256
  int32_t min_body_cover_share_q8 = 64;  // 25 % of all the body's cells. 0..256
  // Heads considered: beyond 4 m a head is ~7 cells of 8 px at f = 515 px
  // and the depth is too coarse for its shape. 100..20000.
  int32_t min_z_mm = 400, max_z_mm = 4000;
  // Columns left of this have no disparity by construction (the matcher's
  // left border: block radius + the largest disparity); cells there are
  // neither evidence for nor against a silhouette, and a side that lies
  // wholly there is judged by the other side. Set by the pipeline. 0..max width.
  int32_t unseen_left_px = 0;
  // With a prior, only the cells a head inside its gate can look at are
  // reduced (the gate grown by the template's widest windows, at the gate's
  // nearest depth); the rest are left empty. The same heads as the whole
  // map's cells (tested): false reduces the whole map (the reference).
  bool cells_near_prior_only = true;
  Status Validate() const;
};

// Why the last Find() found nothing (for --explain and tests).
enum class DepthHeadCheck : uint8_t {
  kFound = 0,
  kNoSilhouette,  // no cell passes the template
  kBodyModel,     // the best silhouette's head does not fit the body model
  kOutsideGate,   // the head is not where the tracking gate expects it
};
const char* DepthHeadCheckName(DepthHeadCheck c);

class DepthHeadFinder {
 public:
  // Finds the best head-and-shoulders silhouette in `disparity` (int16,
  // 1/16 px; `invalid` or values <= 0 are no match). With `prior`, only heads
  // inside its ellipsoid (InsideGate) count. On success writes 255 on the
  // head's pixels of `mask` (the disparity's size; every other pixel 0), the
  // head's blob (box, area, centroid, median disparity) and its body-model
  // candidate (blob_index -1). kNoData when no head is found.
  // Validates the silhouette's and the body model's parameters and the
  // camera once.
  Status Init(const DepthHeadParams& p, const HeadParams& head, const CameraGeometry& g);
  Status Find(DisparityView disparity, const HeadPrior* prior, GrayView mask, Blob* blob, HeadCandidate* out);

  DepthHeadCheck last_check() const { return check_; }
  // A new disparity range's unmatched left columns (clamped to 0..kMaxImageWidth).
  void set_unseen_left_px(int32_t px) { p_.unseen_left_px = px < 0 ? 0 : px > kMaxImageWidth ? kMaxImageWidth : px; }
  // Template score of the best silhouette of the last Find() (Q8, may be < 0).
  int32_t last_score_q8() const { return score_; }

  static constexpr size_t kStaticBytes = sizeof(int16_t) * kMaxDepthCellsX * kMaxDepthCellsY;

 private:
  // The cells cx0..cx1 x cy0..cy1 (inclusive) from the map; the others 0.
  void ReduceToCells(DisparityView disparity, const DepthHeadParams& p, int32_t cx0, int32_t cx1, int32_t cy0,
                     int32_t cy1);

  DepthHeadParams p_;
  HeadParams head_;
  CameraGeometry g_;
  bool initialised_ = false;
  int16_t cells_[kMaxDepthCellsX * kMaxDepthCellsY] = {};  // 1/16 px, 0 = no depth
  int32_t cw_ = 0, ch_ = 0;
  DepthHeadCheck check_ = DepthHeadCheck::kNoSilhouette;
  int32_t score_ = 0;
};

}  // namespace hpe::face
