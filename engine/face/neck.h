// The head without the neck: where a skin blob that runs from the face down
// the neck (and into an open collar) is cut, so that the head's box, centre,
// mask and 3D points (and so the pose pattern) are the head's only.
//
// From the blob's row profile (BlobRow: extent and the disparities of each
// row's middle third) at the blob's depth Z, with `top` its first row and W
// the face's width (the widest row among the first face_rows_mm):
//
//   1. chin line by depth: going down from top + min_head_mm (at most to
//      top + max_head_mm), the first peak of at least min_step_mm (and at
//      most max_step_mm: more is hair behind, or background) of the step
//      from the rows above a row to the rows below it (step_window_mm each,
//      middle thirds): the chin is in front of the throat, so below the chin
//      the middle of the row is deeper. Rows wider than max_neck_width_q8 * W
//      (the face's widest rows) are never the chin line.
//   2. chin line by width: the first row from top + min_head_mm that starts
//      step_window_mm of rows narrower than neck_width_q8 * W (the neck;
//      at a distance the chin-to-throat step is below the disparity noise,
//      but the neck is narrower than the face), plus chin_below_narrowing_mm
//      (seen from the front the jaw's outline meets the neck's above the
//      chin, which is in front of the neck). Of 1 and 2 the upper one.
//   3. the body model's proportion: failing both, a blob taller than
//      max_ratio_q8 * W is cut at cut_ratio_q8 * W below its top (a neck seen
//      from afar, where the depth step is below the disparity noise).
//
// The head above the face: a skin blob starts at the hairline. CrownRow()
// follows the head up from the blob's top over its columns while a row has
// at least crown_min_share_q8 of them at the head's depth (the hair, from
// crown_front_mm in front of the face's depth to crown_back_mm behind it;
// gaps of up to 2 rows bridged), at most crown_search_mm: the head's box
// then runs from the crown to the chin. Below a blob that was not cut, or
// cut at a depth step (a beard: the face's skin ends above the chin), ExtendToChin()
// follows the head down while at least chin_min_share_q8 of the middle third
// of its columns is within chin_back_mm behind the face's depth (the chin
// is; the throat behind it is not), at most chin_search_mm.
//
// Integers only; no state.
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/geometry.h"
#include "engine/core/status.h"
#include "engine/face/blobs.h"

namespace hpe::face {

struct NeckParams {
  bool enabled = true;
  int32_t min_head_mm = 120;      // the chin is at least this far below the blob's top. 50..400
  int32_t max_head_mm = 300;      // and at most this far. min_head_mm..600
  int32_t face_rows_mm = 150;     // rows searched for the face's width W. 50..400
  int32_t step_window_mm = 20;    // rows averaged on each side of a candidate chin line. 5..100
  int32_t min_step_mm = 25;       // chin-to-throat depth step. 1..500
  int32_t max_step_mm = 100;      // larger steps are not a throat (hair behind, background). min_step_mm..1000
  int32_t max_neck_width_q8 = 230;  // the chin line's row is narrower than 90 % of W. 1..256
  int32_t neck_width_q8 = 192;    // a neck: rows narrower than 75 % of W. 1..max_neck_width_q8
  int32_t chin_below_narrowing_mm = 60;  // 0..200
  int32_t max_ratio_q8 = 451;     // 1.76 (the body model's 1.41 + 0.35): taller blobs are cut. 256..1024
  int32_t cut_ratio_q8 = 384;     // 1.5: there. 128..max_ratio_q8
  int32_t crown_search_mm = 140;  // 0 (off) ..400
  int32_t crown_front_mm = 60;    // 0..500
  int32_t crown_back_mm = 150;    // 0..500
  int32_t crown_min_share_q8 = 64;  // 25 % of the blob's columns. 1..256
  int32_t chin_search_mm = 100;   // 0 (off) ..300
  int32_t chin_back_mm = 35;      // 0..500
  int32_t chin_min_share_q8 = 128;  // 50 % of the middle third. 1..256
  Status Validate() const;
};

enum class NeckCut : uint8_t {
  kNone = 0,   // the blob is the head as it is
  kChin = 1,   // cut at the chin line found by the depth step
  kRatio = 2,  // cut at the body model's proportion
  kNarrowing = 3,  // cut where the blob narrows into the neck
};
const char* NeckCutName(NeckCut c);

struct NeckDecision {
  NeckCut cut = NeckCut::kNone;
  int32_t keep_rows = 0;     // rows of the blob that are the head (its height when kNone)
  int32_t face_width_px = 0;  // W
  int32_t step_mm = 0;       // the largest chin-to-throat step found (0: none measurable)
};

// rows: the profile of a blob of rows.size() rows (BlobExtractor::RowProfile)
// at depth z_mm > 0. Parameters and camera validated by the caller.
NeckDecision FindNeckCut(std::span<const BlobRow> rows, int32_t z_mm, const CameraGeometry& g, const NeckParams& p);

// Grows the head blob `blob` (box inside `disparity`, at the face's depth
// z_mm > 0) up to the crown (down to the chin): the blob's box and area grown
// by the pixels of the added rows at the head's depth (its centroid and
// median stay the face's), and 255 on them in `mask` (the disparity's size;
// an invalid view: no mask). Returns the rows added.
int32_t ExtendToCrown(DisparityView disparity, int32_t z_mm, const CameraGeometry& g, const NeckParams& p,
                      GrayView mask, Blob* blob);
int32_t ExtendToChin(DisparityView disparity, int32_t z_mm, const CameraGeometry& g, const NeckParams& p,
                     GrayView mask, Blob* blob);

}  // namespace hpe::face
