#include "engine/face/depth_head.h"

#include "engine/core/rounding.h"

namespace hpe::face {

Status DepthHeadParams::Validate() const {
  const int32_t shares[] = {min_cell_share_q8, min_head_share_q8, min_head_cover_share_q8, max_above_share_q8,
                            max_side_share_q8, min_side_far_share_q8, min_side_valid_share_q8, min_body_share_q8,
                            min_body_cover_share_q8};
  for (int32_t s : shares) {
    if (s < 0 || s > 256) return Status::kInvalidArgument;
  }
  if (min_cell_share_q8 < 1 || band_mm < 50 || band_mm > 1000 || min_z_mm < 100 || max_z_mm > 20000 ||
      min_z_mm >= max_z_mm || unseen_left_px < 0 || unseen_left_px > kMaxImageWidth) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

const char* DepthHeadCheckName(DepthHeadCheck c) {
  switch (c) {
    case DepthHeadCheck::kFound: return "found";
    case DepthHeadCheck::kNoSilhouette: return "no head-and-shoulders silhouette";
    case DepthHeadCheck::kBodyModel: return "does not fit the body model";
    case DepthHeadCheck::kOutsideGate: return "outside the tracking gate";
  }
  return "unknown";
}

namespace {

constexpr int32_t kWholeBins = 129;  // whole-pixel disparities 0..127, 128 = larger

// floor(a / b) for b > 0.
constexpr int32_t FloorDiv(int32_t a, int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

struct Band {
  int32_t lo = 0, hi = 0;  // disparities (1/16 px), inclusive
  bool Contains(int32_t d) const { return d >= lo && d <= hi; }
};

Band BandAround(const CameraGeometry& g, int32_t z_mm, int32_t band_mm) {
  const int32_t z_near = z_mm - band_mm > 100 ? z_mm - band_mm : 100;
  return Band{DisparityQ4(g, z_mm + band_mm), DisparityQ4(g, z_near)};
}

struct Counts {
  int32_t total = 0, valid = 0, in_band = 0, far = 0;
  int32_t Share(int32_t part) const { return total > 0 ? (part * 256) / total : 0; }
};

}  // namespace

void DepthHeadFinder::ReduceToCells(DisparityView disparity_view, const DepthHeadParams& p, int32_t cx0,
                                    int32_t cx1, int32_t cy0, int32_t cy1) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  for (int32_t i = 0; i < cw_ * ch_; ++i) cells_[i] = 0;
  uint8_t hist[kWholeBins] = {};  // all zero between cells: each cell takes back what it counted
  int16_t values[(kDepthCellPx / 2) * (kDepthCellPx / 2)];
  for (int32_t cy = cy0; cy <= cy1; ++cy) {
    const int32_t y0 = cy * kDepthCellPx;
    const int32_t y1 = y0 + kDepthCellPx < disparity.height() ? y0 + kDepthCellPx : disparity.height();
    for (int32_t cx = cx0; cx <= cx1; ++cx) {
      const int32_t x0 = cx * kDepthCellPx;
      const int32_t x1 = x0 + kDepthCellPx < disparity.width() ? x0 + kDepthCellPx : disparity.width();
      // Every other pixel of every other row: a quarter of the pixels give
      // the cell's statistics as well, at a quarter of the loads.
      int32_t n = 0, samples = 0;
      for (int32_t y = y0; y < y1; y += 2) {
        const int16_t* row = disparity.Row(y);
        for (int32_t x = x0; x < x1; x += 2) {
          const int16_t v = row[x];
          values[n] = v;
          n += (v != invalid && v > 0) ? 1 : 0;
          ++samples;
        }
      }
      int16_t cell = 0;
      const int32_t need = p.min_cell_share_q8 * samples;  // Q8 samples
      if (n * 256 >= need) {
        int32_t lo_bin = kWholeBins, hi_bin = 0;
        for (int32_t i = 0; i < n; ++i) {
          const int32_t b = values[i] >= (kWholeBins - 1) * 16 ? kWholeBins - 1 : values[i] >> 4;
          ++hist[b];
          lo_bin = b < lo_bin ? b : lo_bin;
          hi_bin = b > hi_bin ? b : hi_bin;
        }
        int32_t m = lo_bin;
        for (int32_t acc = 0; m < hi_bin; ++m) {
          acc += hist[m];
          if (acc * 2 >= n) break;
        }
        for (int32_t b = lo_bin; b <= hi_bin; ++b) hist[b] = 0;
        const int32_t lo = (m - 1) * 16, hi = (m + 2) * 16;  // bins m-1..m+1
        int32_t agree = 0, sum = 0;
        for (int32_t i = 0; i < n; ++i) {
          const int32_t v = values[i];
          const bool in = v >= lo && v < hi;
          agree += in ? 1 : 0;
          sum += in ? v : 0;
        }
        if (agree * 256 >= need) cell = static_cast<int16_t>(RoundedDiv(sum, agree));
      }
      cells_[cy * cw_ + cx] = cell;
    }
  }
}

Status DepthHeadFinder::Init(const DepthHeadParams& p, const HeadParams& head, const CameraGeometry& g) {
  initialised_ = false;
  HPE_RETURN_IF_ERROR(g.Validate());
  HPE_RETURN_IF_ERROR(p.Validate());
  HPE_RETURN_IF_ERROR(head.Validate());
  p_ = p;
  head_ = head;
  g_ = g;
  initialised_ = true;
  return Status::kOk;
}

Status DepthHeadFinder::Find(DisparityView disparity_view, const HeadPrior* prior, GrayView mask, Blob* blob,
                             HeadCandidate* out) {
  const ImageView<const int16_t> disparity = disparity_view.map;
  const int16_t invalid = disparity_view.invalid;
  if (!initialised_) return Status::kNotInitialised;
  const DepthHeadParams& p = p_;
  const HeadParams& head = head_;
  const CameraGeometry& g = g_;
  if (!disparity.IsValid() || !mask.IsValid() || !SameSize(disparity, mask) || blob == nullptr || out == nullptr ||
      (prior != nullptr && prior->radius_mm <= 0)) {
    return Status::kInvalidArgument;
  }
  if (disparity.width() > kMaxImageWidth || disparity.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  check_ = DepthHeadCheck::kNoSilhouette;
  score_ = 0;
  for (int32_t y = 0; y < mask.height(); ++y) {
    uint8_t* row = mask.Row(y);
    for (int32_t x = 0; x < mask.width(); ++x) row[x] = 0;
  }
  cw_ = (disparity.width() + kDepthCellPx - 1) / kDepthCellPx;
  ch_ = (disparity.height() + kDepthCellPx - 1) / kDepthCellPx;
  int32_t cx0 = 0, cx1 = cw_ - 1, cy0 = 0, cy1 = ch_ - 1;
  if (prior != nullptr && p.cells_near_prior_only) {
    // A candidate inside the gate lies within radius of the prior on each
    // axis (InsideGate), at a depth in [z_near, z_far]; the template reads
    // cells up to 260 mm beside it, 230 above and 450 below (Find's
    // windows), and the nearest depth spans the most pixels. Two cells more
    // for the rounding of the projections.
    const int32_t r = prior->radius_mm;
    const int32_t z_near = Max(prior->z_mm - r, Max(p.min_z_mm, 1)), z_far = Min(prior->z_mm + r, p.max_z_mm);
    if (z_far < z_near) {
      ReduceToCells(disparity_view, p, 0, -1, 0, -1);  // no depth can pass: nothing to reduce
    } else {
      auto extent = [&](int32_t lo_mm, int32_t hi_mm, int32_t principal_q4, int32_t n, int32_t* c0, int32_t* c1) {
        const int32_t centre = principal_q4 / 16;
        const int32_t lo = centre + Min(PixelsOfMm(g, lo_mm, z_near), PixelsOfMm(g, lo_mm, z_far));
        const int32_t hi = centre + Max(PixelsOfMm(g, hi_mm, z_near), PixelsOfMm(g, hi_mm, z_far));
        *c0 = Max(0, FloorDiv(lo, kDepthCellPx) - 2);
        *c1 = Min(n - 1, FloorDiv(hi, kDepthCellPx) + 2);
      };
      extent(prior->x_mm - r - 260, prior->x_mm + r + 260, g.cx_q4, cw_, &cx0, &cx1);
      extent(prior->y_mm - r - 230, prior->y_mm + r + 450, g.cy_q4, ch_, &cy0, &cy1);
      ReduceToCells(disparity_view, p, cx0, cx1, cy0, cy1);
    }
  } else {
    ReduceToCells(disparity_view, p, cx0, cx1, cy0, cy1);
  }

  // Cells whose centres lie in [centre + a_mm, centre + b_mm] on one axis.
  auto cell_range = [&](int32_t centre_px, int32_t a_mm, int32_t b_mm, int32_t z, int32_t n, int32_t* c0, int32_t* c1) {
    const int32_t lo = centre_px + PixelsOfMm(g, a_mm, z), hi = centre_px + PixelsOfMm(g, b_mm, z);
    int32_t a = -FloorDiv(-(lo - kDepthCellPx / 2), kDepthCellPx), b = FloorDiv(hi - kDepthCellPx / 2, kDepthCellPx);
    if (a > b) a = b = FloorDiv((lo + hi) / 2, kDepthCellPx);  // smaller than a cell: the nearest one
    *c0 = a < 0 ? 0 : a;
    *c1 = b >= n ? n - 1 : b;
  };
  auto count = [&](int32_t px, int32_t py, int32_t z, const Band& band, int32_t xa, int32_t xb, int32_t ya,
                   int32_t yb) {
    Counts c;
    int32_t x0, x1, y0, y1;
    cell_range(px, xa, xb, z, cw_, &x0, &x1);
    cell_range(py, ya, yb, z, ch_, &y0, &y1);
    for (int32_t y = y0; y <= y1; ++y) {
      const int16_t* row = cells_ + y * cw_;
      for (int32_t x = x0; x <= x1; ++x) {
        if (x * kDepthCellPx + kDepthCellPx / 2 < p.unseen_left_px) continue;  // never matched: no evidence
        ++c.total;
        if (row[x] <= 0) continue;
        ++c.valid;
        c.in_band += band.Contains(row[x]) ? 1 : 0;
        c.far += row[x] < band.lo ? 1 : 0;
      }
    }
    return c;
  };

  bool found = false;
  int32_t best_score = 0, best_cx = 0, best_cy = 0;
  for (int32_t cy = 0; cy < ch_; ++cy) {
    for (int32_t cx = 0; cx < cw_; ++cx) {
      const int32_t d = cells_[cy * cw_ + cx];
      if (d <= 0) continue;
      const int32_t z = DepthMm(g, d);
      if (z < p.min_z_mm || z > p.max_z_mm) continue;
      const int32_t px = cx * kDepthCellPx + kDepthCellPx / 2, py = cy * kDepthCellPx + kDepthCellPx / 2;
      if (CameraMm(g, 16 * py, g.cy_q4, z) > head.max_center_y_mm) continue;
      if (prior != nullptr) {
        HeadCandidate c;
        c.center_x_mm = CameraMm(g, 16 * px, g.cx_q4, z);
        c.center_y_mm = CameraMm(g, 16 * py, g.cy_q4, z);
        c.distance_mm = z;
        if (!InsideGate(c, *prior)) continue;
      }
      const Band band = BandAround(g, z, p.band_mm);
      const Counts h = count(px, py, z, band, -70, 70, -90, 90);
      // Of the head's matched cells (a head without texture under dim light
      // matches only at its outline), and enough of them.
      if (h.valid == 0 || h.in_band * 256 < p.min_head_share_q8 * h.valid) continue;
      const int32_t head_share = h.Share(h.in_band);
      if (head_share < p.min_head_cover_share_q8) continue;
      const Counts above = count(px, py, z, band, -70, 70, -230, -130);
      const int32_t above_share = above.Share(above.in_band);
      if (above_share > p.max_above_share_q8) continue;
      const Counts left = count(px, py, z, band, -260, -150, -110, 20);
      const Counts right = count(px, py, z, band, 150, 260, -110, 20);
      const int32_t ls = left.Share(left.in_band), rs = right.Share(right.in_band);
      if (ls > p.max_side_share_q8 || rs > p.max_side_share_q8) continue;
      // Seen background: most of each side's matched cells behind the band
      // (dim light leaves few matches beside a head, but those few agree).
      // A side in the matcher's unseen border (no cells) is judged by the other.
      auto background = [&](const Counts& c) {
        return c.total == 0 ||
               (c.valid * 256 >= p.min_side_valid_share_q8 * c.total && c.far * 256 >= p.min_side_far_share_q8 * c.valid);
      };
      if (!background(left) || !background(right) || (left.total == 0 && right.total == 0)) continue;
      const Counts body = count(px, py, z, band, -220, 220, 200, 450);
      if (body.total == 0 || body.valid == 0) continue;
      const int32_t body_share = (body.in_band * 256) / body.valid;
      if (body_share < p.min_body_share_q8 || body.Share(body.in_band) < p.min_body_cover_share_q8) continue;
      const int32_t score = head_share - above_share - (ls + rs) / 2 + body_share / 2;
      if (!found || score > best_score) {
        found = true;
        best_score = score;
        best_cx = cx;
        best_cy = cy;
      }
    }
  }
  if (!found) return Status::kNoData;
  score_ = best_score;

  // Pixel level: the head's depth from the in-band cells of its region.
  // The best cell's centre, inside the image (the last cells may be partial).
  const int32_t pcx0 = best_cx * kDepthCellPx + kDepthCellPx / 2, pcy0 = best_cy * kDepthCellPx + kDepthCellPx / 2;
  const int32_t pcx = pcx0 < disparity.width() ? pcx0 : disparity.width() - 1;
  const int32_t pcy = pcy0 < disparity.height() ? pcy0 : disparity.height() - 1;
  int32_t z = DepthMm(g, cells_[best_cy * cw_ + best_cx]);
  {
    const Band band = BandAround(g, z, p.band_mm);
    int32_t x0, x1, y0, y1;
    cell_range(pcx, -70, 70, z, cw_, &x0, &x1);
    cell_range(pcy, -90, 90, z, ch_, &y0, &y1);
    int64_t sum = 0;
    int32_t n = 0;
    for (int32_t y = y0; y <= y1; ++y) {
      for (int32_t x = x0; x <= x1; ++x) {
        const int32_t v = cells_[y * cw_ + x];
        if (v > 0 && band.Contains(v)) {
          sum += v;
          ++n;
        }
      }
    }
    if (n > 0) z = DepthMm(g, static_cast<int32_t>(RoundedDiv(sum, n)));
  }
  const Band band = BandAround(g, z, p.band_mm);
  const int32_t w = disparity.width(), hgt = disparity.height();
  auto clampx = [&](int32_t x) { return x < 0 ? 0 : (x >= w ? w - 1 : x); };
  auto clampy = [&](int32_t y) { return y < 0 ? 0 : (y >= hgt ? hgt - 1 : y); };
  auto in_band = [&](int32_t x, int32_t y) {
    const int16_t v = disparity.Row(y)[x];
    return v != invalid && v > 0 && band.Contains(v);
  };
  // Top: the first row (from 230 mm above the centre) with a third of the
  // central 140 mm in band.
  const int32_t inner0 = clampx(pcx + PixelsOfMm(g, -70, z)), inner1 = clampx(pcx + PixelsOfMm(g, 70, z));
  const int32_t search0 = clampy(pcy + PixelsOfMm(g, -230, z)), search1 = clampy(pcy + PixelsOfMm(g, 90, z));
  int32_t top = -1;
  for (int32_t y = search0; y <= search1 && top < 0; ++y) {
    int32_t n = 0;
    for (int32_t x = inner0; x <= inner1; ++x) n += in_band(x, y) ? 1 : 0;
    if (3 * n >= inner1 - inner0 + 1) top = y;
  }
  if (top < 0) return Status::kNoData;
  const int32_t bottom = clampy(top + PixelsOfMm(g, head.model.height_mm.mean, z) - 1);
  // Columns: the run of columns around the centre with at least a tenth of
  // the skull's rows (the top 165 mm: no shoulder below a short neck) in
  // band, bridging gaps up to 20 mm (an untextured cheek).
  const int32_t outer0 = clampx(pcx + PixelsOfMm(g, -130, z)), outer1 = clampx(pcx + PixelsOfMm(g, 130, z));
  const int32_t skull_bottom = clampy(top + PixelsOfMm(g, 165, z) - 1);
  const int32_t rows = skull_bottom - top + 1;
  const int32_t max_gap = PixelsOfMm(g, 20, z) > 2 ? PixelsOfMm(g, 20, z) : 2;
  auto column_ok = [&](int32_t x) {
    int32_t n = 0;
    for (int32_t y = top; y <= skull_bottom; ++y) n += in_band(x, y) ? 1 : 0;
    return 10 * n >= rows;
  };
  // From `start` in direction `step` up to `limit`: the nearest and the
  // furthest good column (-1 if none).
  struct Run {
    int32_t nearest = -1, furthest = -1;
  };
  auto walk = [&](int32_t start, int32_t step, int32_t limit) {
    Run run;
    for (int32_t x = start, gap = 0; (step < 0 ? x >= limit : x <= limit) && gap <= max_gap; x += step) {
      if (column_ok(x)) {
        run.furthest = x;
        if (run.nearest < 0) run.nearest = x;
        gap = 0;
      } else {
        ++gap;
      }
    }
    return run;
  };
  const Run left = walk(pcx, -1, outer0), right = walk(pcx + 1, 1, outer1);
  const int32_t x0 = left.furthest >= 0 ? left.furthest : right.nearest;
  const int32_t x1 = right.furthest >= 0 ? right.furthest : left.nearest;
  if (x0 < 0 || x1 < 0) return Status::kNoData;

  Blob b;
  int64_t sx = 0, sy = 0;
  int32_t bx0 = w, by0 = hgt, bx1 = -1, by1 = -1;
  for (int32_t y = top; y <= bottom; ++y) {
    uint8_t* mrow = mask.Row(y);
    for (int32_t x = x0; x <= x1; ++x) {
      if (!in_band(x, y)) continue;
      mrow[x] = 255;
      ++b.area;
      sx += x;
      sy += y;
      bx0 = x < bx0 ? x : bx0;
      bx1 = x > bx1 ? x : bx1;
      by0 = y < by0 ? y : by0;
      by1 = y > by1 ? y : by1;
    }
  }
  if (b.area < 16) return Status::kNoData;
  b.x = bx0;
  b.y = by0;
  b.w = bx1 - bx0 + 1;
  b.h = by1 - by0 + 1;
  b.cx_q4 = static_cast<int32_t>(RoundedDiv(sx * 16, b.area));
  b.cy_q4 = static_cast<int32_t>(RoundedDiv(sy * 16, b.area));
  // Median disparity of the mask: counting pass over the band's values.
  {
    const int32_t half = (b.area + 1) / 2;
    int32_t lo = band.lo, hi = band.hi;  // binary search on the value: O(log range) passes
    while (lo < hi) {
      const int32_t mid = lo + (hi - lo) / 2;
      int32_t n = 0;
      for (int32_t y = by0; y <= by1; ++y) {
        const int16_t* row = disparity.Row(y);
        const uint8_t* mrow = mask.Row(y);
        for (int32_t x = bx0; x <= bx1; ++x) n += (mrow[x] != 0 && row[x] <= mid) ? 1 : 0;
      }
      if (n >= half) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    b.median_disparity_q4 = static_cast<int16_t>(lo);
    b.valid_disparity_pixels = b.area;
  }
  HeadCandidate c;
  HPE_RETURN_IF_ERROR(ScoreBlob(b, -1, g, head, &c));
  const int32_t max_cost = prior != nullptr ? head.max_cost_gated_q16 : head.max_cost_q16;
  if (c.cost_q16 > max_cost || c.center_y_mm > head.max_center_y_mm) {
    check_ = DepthHeadCheck::kBodyModel;
    return Status::kNoData;
  }
  if (prior != nullptr && !InsideGate(c, *prior)) {
    check_ = DepthHeadCheck::kOutsideGate;
    return Status::kNoData;
  }
  check_ = DepthHeadCheck::kFound;
  *blob = b;
  *out = c;
  return Status::kOk;
}

}  // namespace hpe::face
