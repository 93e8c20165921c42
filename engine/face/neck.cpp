#include "engine/face/neck.h"

#include "engine/core/rounding.h"

namespace hpe::face {

Status NeckParams::Validate() const {
  if (min_head_mm < 50 || min_head_mm > 400 || max_head_mm < min_head_mm || max_head_mm > 600 ||
      face_rows_mm < 50 || face_rows_mm > 400 || step_window_mm < 5 || step_window_mm > 100 || min_step_mm < 1 ||
      min_step_mm > 500 || max_step_mm < min_step_mm || max_step_mm > 1000 || max_neck_width_q8 < 1 || max_neck_width_q8 > 256 || neck_width_q8 < 1 || neck_width_q8 > max_neck_width_q8 ||
      chin_below_narrowing_mm < 0 || chin_below_narrowing_mm > 200 || max_ratio_q8 < 256 ||
      max_ratio_q8 > 1024 || cut_ratio_q8 < 128 || cut_ratio_q8 > max_ratio_q8 || crown_search_mm < 0 ||
      crown_search_mm > 400 || crown_front_mm < 0 || crown_front_mm > 500 || crown_back_mm < 0 ||
      crown_back_mm > 500 || crown_min_share_q8 < 1 || crown_min_share_q8 > 256 || chin_search_mm < 0 ||
      chin_search_mm > 300 || chin_back_mm < 0 || chin_back_mm > 500 || chin_min_share_q8 < 1 ||
      chin_min_share_q8 > 256) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

const char* NeckCutName(NeckCut c) {
  switch (c) {
    case NeckCut::kNone: return "none";
    case NeckCut::kChin: return "chin line";
    case NeckCut::kRatio: return "head proportion";
    case NeckCut::kNarrowing: return "narrowing into the neck";
  }
  return "unknown";
}

namespace {

// Mean disparity (1/16 px, rounded) of the middle thirds of rows [a, b), or
// 0 when fewer than b - a of their pixels have one.
int32_t MeanDisparity(std::span<const BlobRow> rows, int32_t a, int32_t b) {
  int64_t sum = 0;
  int32_t n = 0;
  for (int32_t i = a; i < b; ++i) {
    sum += rows[static_cast<size_t>(i)].disparity_sum_q4;
    n += rows[static_cast<size_t>(i)].valid;
  }
  return n >= b - a && n > 0 ? static_cast<int32_t>(RoundedDiv(sum, n)) : 0;
}

}  // namespace

NeckDecision FindNeckCut(std::span<const BlobRow> rows, int32_t z_mm, const CameraGeometry& g, const NeckParams& p) {
  const int32_t h = static_cast<int32_t>(rows.size());
  NeckDecision d;
  d.keep_rows = h;
  if (!p.enabled || h == 0 || z_mm <= 0) return d;
  const int32_t face_rows = Clamp(PixelsOfMm(g, p.face_rows_mm, z_mm), 1, h);
  for (int32_t i = 0; i < face_rows; ++i) d.face_width_px = Max(d.face_width_px, rows[static_cast<size_t>(i)].extent());
  if (d.face_width_px == 0) return d;

  const int32_t s = Max(2, PixelsOfMm(g, p.step_window_mm, z_mm));
  const int32_t lo = Max(PixelsOfMm(g, p.min_head_mm, z_mm), s);
  const int32_t hi = Min(PixelsOfMm(g, p.max_head_mm, z_mm), h - s);
  // The first step from the top that reaches min_step_mm, at its peak (the
  // chin comes before the collar and the chest).
  int32_t best_row = -1;
  for (int32_t r = lo; r <= hi; ++r) {
    int32_t step = 0;
    if (rows[static_cast<size_t>(r)].extent() * 256 <= p.max_neck_width_q8 * d.face_width_px) {
      const int32_t above = MeanDisparity(rows, r - s, r), below = MeanDisparity(rows, r, r + s);
      if (above > 0 && below > 0) step = DepthMm(g, below) - DepthMm(g, above);
      if (step > p.max_step_mm) step = 0;
    }
    if (step > d.step_mm) {
      d.step_mm = step;
      best_row = r;
    } else if (d.step_mm >= p.min_step_mm) {
      break;  // past the first peak
    }
  }
  const int32_t chin_by_depth = best_row > 0 && d.step_mm >= p.min_step_mm ? best_row : -1;
  // The first row from the top that starts a neck: it and the s rows below
  // it narrower than neck_width_q8 * W.
  int32_t chin_by_width = -1;
  const auto narrow = [&](int32_t r) {
    const int32_t e = rows[static_cast<size_t>(r)].extent();
    return e > 0 && e * 256 <= p.neck_width_q8 * d.face_width_px;
  };
  for (int32_t r = lo; r <= hi && chin_by_width < 0; ++r) {
    int32_t k = 0;
    while (k <= s && narrow(r + k)) ++k;
    if (k > s) chin_by_width = r;
  }
  if (chin_by_depth > 0 || chin_by_width > 0) {
    d.cut = chin_by_width > 0 && (chin_by_depth < 0 || chin_by_width < chin_by_depth) ? NeckCut::kNarrowing
                                                                                          : NeckCut::kChin;
    d.keep_rows = d.cut == NeckCut::kChin
                      ? chin_by_depth
                      : Min(h, chin_by_width + PixelsOfMm(g, p.chin_below_narrowing_mm, z_mm));
    return d;
  }
  if (static_cast<int64_t>(h) * 256 > static_cast<int64_t>(p.max_ratio_q8) * d.face_width_px) {
    d.cut = NeckCut::kRatio;
    d.keep_rows = Clamp(static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(p.cut_ratio_q8) * d.face_width_px, 8)),
                        1, h);
  }
  return d;
}

namespace {

// Rows from `from` in direction `dir` (-1 up, +1 down), at most `limit` of
// them, that continue the head: at least `need` pixels of columns [c0, c1)
// within disparities [lo, hi], gaps of up to 2 rows bridged. Marks the
// in-band pixels of columns [x0, x1) of those rows in `mask` (if valid) and
// adds their count to *added. Returns the rows taken.
int32_t GrowRows(DisparityView disparity, int32_t from, int32_t dir, int32_t limit, int32_t c0, int32_t c1,
                 int32_t x0, int32_t x1, int32_t need, int32_t lo, int32_t hi, GrayView mask, int32_t* added) {
  const auto in_band = [&](int16_t v) { return v != disparity.invalid && v >= lo && v <= hi; };
  int32_t taken = 0, gap = 0;
  for (int32_t k = 1; k <= limit; ++k) {
    const int32_t y = from + dir * k;
    if (y < 0 || y >= disparity.map.height()) break;
    const int16_t* d = disparity.map.Row(y);
    int32_t n = 0;
    for (int32_t x = c0; x < c1; ++x) n += in_band(d[x]);
    if (n >= need) {
      taken = k;
      gap = 0;
    } else if (++gap > 2) {
      break;
    }
  }
  for (int32_t k = 1; k <= taken; ++k) {
    const int32_t y = from + dir * k;
    const int16_t* d = disparity.map.Row(y);
    uint8_t* m = mask.IsValid() ? mask.Row(y) : nullptr;
    for (int32_t x = x0; x < x1; ++x) {
      if (!in_band(d[x])) continue;
      if (m != nullptr) m[x] = 255;
      ++*added;
    }
  }
  return taken;
}

int32_t NeedOf(int32_t columns, int32_t share_q8) {
  return Max(1, static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(columns) * share_q8, 8)));
}

}  // namespace

int32_t ExtendToCrown(DisparityView disparity, int32_t z_mm, const CameraGeometry& g, const NeckParams& p,
                      GrayView mask, Blob* blob) {
  if (p.crown_search_mm == 0 || z_mm <= 0 || blob->w <= 0) return 0;
  const int32_t lo = DisparityQ4(g, z_mm + p.crown_back_mm);
  const int32_t hi = z_mm - p.crown_front_mm > 100 ? DisparityQ4(g, z_mm - p.crown_front_mm) : INT16_MAX;
  const int32_t x0 = blob->x, x1 = blob->x + blob->w;
  const int32_t rows = GrowRows(disparity, blob->y, -1, PixelsOfMm(g, p.crown_search_mm, z_mm), x0, x1, x0, x1,
                                NeedOf(blob->w, p.crown_min_share_q8), lo, hi, mask, &blob->area);
  blob->y -= rows;
  blob->h += rows;
  return rows;
}

int32_t ExtendToChin(DisparityView disparity, int32_t z_mm, const CameraGeometry& g, const NeckParams& p,
                     GrayView mask, Blob* blob) {
  if (p.chin_search_mm == 0 || z_mm <= 0 || blob->w < 3) return 0;
  const int32_t lo = DisparityQ4(g, z_mm + p.chin_back_mm);
  const int32_t hi = z_mm - p.crown_front_mm > 100 ? DisparityQ4(g, z_mm - p.crown_front_mm) : INT16_MAX;
  const int32_t x0 = blob->x, x1 = blob->x + blob->w, third = blob->w / 3;
  const int32_t rows = GrowRows(disparity, blob->y + blob->h - 1, 1, PixelsOfMm(g, p.chin_search_mm, z_mm),
                                x0 + third, x1 - third, x0, x1, NeedOf(x1 - x0 - 2 * third, p.chin_min_share_q8), lo,
                                hi, mask, &blob->area);
  blob->h += rows;
  return rows;
}

}  // namespace hpe::face
