#include "engine/stereo/stereo_matcher.h"

#include <algorithm>
#include <cstring>

#include "engine/core/rounding.h"

namespace hpe::stereo {

namespace {

// Row y of an int16 view whose stride is a whole number of elements (checked
// in Compute). Pointer arithmetic on int16_t* instead of ImageView::Row's
// byte-pointer cast, which -Wcast-align refuses on armhf.
inline int16_t* Row16(const ImageView<int16_t>& v, int32_t y) {
  return v.data() + static_cast<ptrdiff_t>(y) * (v.stride_bytes() / static_cast<int32_t>(sizeof(int16_t)));
}

// Zero rows for the "add only" column updates.
constexpr uint8_t kZeroU8[StereoMatcher::kRevLen] = {};
constexpr uint32_t kZeroU32[StereoMatcher::kRevLen] = {};

// Laplacian of the 5x5 binomial Gaussian (weights sum 256), negated so that a
// bright spot on a dark ground is positive: a 7x7 integer kernel, sum 0.
struct LogKernel {
  int32_t k[7][7] = {};
};
constexpr LogKernel MakeLogKernel() {
  constexpr int32_t b[5] = {1, 4, 6, 4, 1};
  int32_t g[7][7] = {};
  for (int32_t y = 0; y < 5; ++y) {
    for (int32_t x = 0; x < 5; ++x) g[y + 1][x + 1] = b[y] * b[x];
  }
  LogKernel out;
  for (int32_t y = 0; y < 7; ++y) {
    for (int32_t x = 0; x < 7; ++x) {
      int32_t v = 4 * g[y][x];
      if (y > 0) v -= g[y - 1][x];
      if (y < 6) v -= g[y + 1][x];
      if (x > 0) v -= g[y][x - 1];
      if (x < 6) v -= g[y][x + 1];
      out.k[y][x] = v;
    }
  }
  return out;
}
constexpr LogKernel kLog = MakeLogKernel();

}  // namespace

Status RangeForDepths(const CameraGeometry& g, int32_t near_mm, int32_t far_mm, MatcherParams* p) {
  if (p == nullptr || near_mm < 100 || far_mm <= near_mm) return Status::kInvalidArgument;
  HPE_RETURN_IF_ERROR(g.Validate());
  // d(z) in pixels = focal_q4 * baseline_um / (16 * 1000 * z).
  const int64_t fb = static_cast<int64_t>(g.focal_q4) * g.baseline_um;
  const int64_t near_den = int64_t{16000} * near_mm, far_den = int64_t{16000} * far_mm;
  const int64_t d_near = (fb + near_den - 1) / near_den, d_far = fb / far_den;
  const int64_t num = (d_near - d_far + 1 + 15) / 16 * 16;
  const int64_t lowest = d_near + 1 - num;
  if (num > kMaxDisparities || lowest > 256) return Status::kOutOfRange;
  p->num_disparities = static_cast<int32_t>(num < 16 ? 16 : num);
  p->min_disparity = static_cast<int32_t>(lowest > 0 ? lowest : 0);
  return Status::kOk;
}

int32_t NearestDepthMm(const CameraGeometry& g, const MatcherParams& p) {
  return DepthMm(g, (p.min_disparity + p.num_disparities - 1) * kDisparityOne);
}

Status ValidateParams(const MatcherParams& p) {
  if (p.num_disparities < 16 || p.num_disparities > kMaxDisparities || p.num_disparities % 16 != 0) {
    return Status::kInvalidArgument;
  }
  if (p.min_disparity < kMinDisparityLowest || p.min_disparity > kMinDisparityHighest) {
    return Status::kInvalidArgument;
  }
  if (p.block_size < 5 || p.block_size > kMaxBlockSize || p.block_size % 2 == 0) {
    return Status::kInvalidArgument;
  }
  if (p.cost != CostKind::kSad && p.cost != CostKind::kCensus) return Status::kInvalidArgument;
  if (p.prefilter != PrefilterKind::kSobelX && p.prefilter != PrefilterKind::kLoG) {
    return Status::kInvalidArgument;
  }
  if (p.prefilter_cap < 1 || p.prefilter_cap > kMaxPrefilterCap) return Status::kInvalidArgument;
  if (p.texture_threshold < 0 || p.texture_threshold > kMaxWindowCost) return Status::kInvalidArgument;
  if (p.uniqueness_ratio < 0 || p.uniqueness_ratio > 100) return Status::kInvalidArgument;
  if (p.lr_max_diff < 0 || p.lr_max_diff > 16) return Status::kInvalidArgument;
  if (p.lr_mode != LrMode::kFull && p.lr_mode != LrMode::kWinners) return Status::kInvalidArgument;
  if (p.speckle_window < 0 || p.speckle_window > 65536) return Status::kInvalidArgument;
  if (p.speckle_range < 0 || p.speckle_range > 2048) return Status::kInvalidArgument;
  return Status::kOk;
}

Status StereoMatcher::Init(const MatcherParams& params, Scratch* scratch) {
  initialised_ = false;
  if (scratch == nullptr) return Status::kInvalidArgument;
  HPE_RETURN_IF_ERROR(ValidateParams(params));
  ws_ = scratch;
  params_ = params;
  kernels_ = params.reference_kernels ? &kernels::ScalarKernels() : &kernels::SimdKernels();
  initialised_ = true;
  return Status::kOk;
}

void StereoMatcher::PrefilterRows(ConstGrayView src, int32_t y0, int32_t y1, int32_t x0, int32_t x1,
                                  uint8_t* dst) const {
  const int32_t w = src.width();
  const int32_t h = src.height();
  const int32_t cap = params_.prefilter_cap;
  if (params_.prefilter == PrefilterKind::kSobelX) {
    for (int32_t y = y0; y < y1; ++y) {
      const uint8_t* a = src.Row(Max(y - 1, 0));
      const uint8_t* b = src.Row(y);
      const uint8_t* c = src.Row(Min(y + 1, h - 1));
      uint8_t* out = dst + static_cast<ptrdiff_t>(y) * w;
      auto at = [&](int32_t xl, int32_t xr) {
        const int32_t v = (a[xr] - a[xl]) + 2 * (b[xr] - b[xl]) + (c[xr] - c[xl]);
        return static_cast<uint8_t>(Clamp(v, -cap, cap) + cap);
      };
      if (x0 == 0) out[0] = at(0, w > 1 ? 1 : 0);
      // Interior without border tests (the compiler vectorises this loop).
      const int32_t i0 = Max(x0, 1), i1 = Min(x1, w - 2);
      for (int32_t x = i0; x <= i1; ++x) {
        const int32_t v = (a[x + 1] - a[x - 1]) + 2 * (b[x + 1] - b[x - 1]) + (c[x + 1] - c[x - 1]);
        const int32_t cl = v < -cap ? -cap : (v > cap ? cap : v);
        out[x] = static_cast<uint8_t>(cl + cap);
      }
      if (w > 1 && x1 == w - 1) out[w - 1] = at(w - 2, w - 1);
    }
    return;
  }
  // LoG: 7x7 kernel, replicated borders; 4 x LoG of the normalised Gaussian.
  for (int32_t y = y0; y < y1; ++y) {
    const uint8_t* rows[7];
    for (int32_t i = 0; i < 7; ++i) rows[i] = src.Row(Clamp(y + i - 3, 0, h - 1));
    uint8_t* out = dst + static_cast<ptrdiff_t>(y) * w;
    for (int32_t x = x0; x <= x1; ++x) {
      int32_t acc = 0;
      if (x >= 3 && x < w - 3) {
        for (int32_t i = 0; i < 7; ++i) {
          const uint8_t* r = rows[i] + x - 3;
          for (int32_t j = 0; j < 7; ++j) acc += kLog.k[i][j] * r[j];
        }
      } else {
        for (int32_t i = 0; i < 7; ++i) {
          for (int32_t j = 0; j < 7; ++j) acc += kLog.k[i][j] * rows[i][Clamp(x + j - 3, 0, w - 1)];
        }
      }
      const int32_t v = RoundingShiftRight32(acc, 6);
      out[x] = static_cast<uint8_t>(Clamp(v, -cap, cap) + cap);
    }
  }
}

// Sparse 9x7 census (block_match_kernels.h): the 32 neighbours with i + j
// even, in row-major order, each bit set when the neighbour is darker than the
// centre. Replicated borders.
void StereoMatcher::CensusRow(const uint8_t* const* rows, int32_t w, int32_t x0, int32_t x1, uint32_t* dst) const {
  // Interior through the kernel, the four columns at each border with clamping.
  const int32_t in0 = Max(x0, 4), in1 = Min(x1, w - 4);
  if (in0 < in1) kernels_->census_row(rows, in0, in1, dst);
  for (int32_t x = x0; x < x1; ++x) {
    if (x >= in0 && x < in1) {
      x = in1 - 1;
      continue;
    }
    const uint8_t c = rows[3][x];
    uint32_t code = 0;
    for (int32_t i = 0; i < 7; ++i) {
      for (int32_t j = (i & 1); j < 9; j += 2) {
        code = (code << 1) | (rows[i][Clamp(x + j - 4, 0, w - 1)] < c ? 1u : 0u);
      }
    }
    dst[x] = code;
  }
}

// (a + 2b + c) vertically, then [1 2 1] horizontally, (sum + 8) >> 4: the
// rounded 3x3 binomial mean (the sum is non-negative, so this is the core
// rounding rule), 0..255.
void StereoMatcher::SmoothRow(ConstGrayView src, int32_t y, int32_t x0, int32_t x1, uint8_t* dst) const {
  const int32_t w = src.width();
  const int32_t h = src.height();
  const uint8_t* a = src.Row(Max(y - 1, 0));
  const uint8_t* b = src.Row(y);
  const uint8_t* c = src.Row(Min(y + 1, h - 1));
  auto v = [&](int32_t x) { return a[x] + 2 * b[x] + c[x]; };
  if (w == 1) {
    dst[0] = static_cast<uint8_t>(RoundingShiftRight32(4 * v(0), 4));
    return;
  }
  if (x0 == 0) dst[0] = static_cast<uint8_t>(RoundingShiftRight32(3 * v(0) + v(1), 4));
  const int32_t in0 = Max(x0, 1), in1 = Min(x1, w - 2) + 1;
  if (in0 < in1) kernels_->smooth_row(a, b, c, in0, in1, dst);
  if (x1 == w - 1) dst[w - 1] = static_cast<uint8_t>(RoundingShiftRight32(v(w - 2) + 3 * v(w - 1), 4));
}

Status StereoMatcher::Compute(ConstGrayView left, ConstGrayView right, ImageView<int16_t> disparity,
                              GrayView confidence, const Rect* roi) {
  if (!initialised_) return Status::kNotInitialised;
  if (!left.IsValid() || !right.IsValid() || !disparity.IsValid()) return Status::kInvalidArgument;
  if (!SameSize(left, right) || !SameSize(left, disparity)) return Status::kInvalidArgument;
  if (disparity.stride_bytes() % static_cast<int32_t>(sizeof(int16_t)) != 0) return Status::kInvalidArgument;
  const bool want_conf = !confidence.empty();
  if (want_conf && (!confidence.IsValid() || !SameSize(left, confidence))) return Status::kInvalidArgument;
  const int32_t w = left.width();
  const int32_t h = left.height();
  if (w > kMaxW || h > kMaxH) return Status::kCapacityExceeded;

  Rect o{0, 0, w, h};
  if (roi != nullptr) {
    if (roi->x < 0 || roi->y < 0 || roi->w <= 0 || roi->h <= 0 || roi->x > w - roi->w ||
        roi->y > h - roi->h) {
      return Status::kOutOfRange;
    }
    o = *roi;
  }
  const int32_t ox1 = o.x + o.w - 1;
  const int32_t oy1 = o.y + o.h - 1;

  // Everything in the output rectangle starts invalid.
  for (int32_t y = o.y; y <= oy1; ++y) {
    std::fill_n(Row16(disparity, y) + o.x, o.w, kInvalidDisparity);
    if (want_conf) std::memset(confidence.Row(y) + o.x, 0, static_cast<size_t>(o.w));
  }

  const int32_t r = params_.block_size / 2;
  const int32_t nd = params_.num_disparities;
  const int32_t min_d = params_.min_disparity;
  const int32_t vy0 = r, vy1 = h - 1 - r;
  const int32_t vx0 = r + Max(0, min_d + nd - 1);
  const int32_t vx1 = w - 1 - r + Min(0, min_d);
  const int32_t cy0 = Max(vy0, o.y), cy1 = Min(vy1, oy1);
  // Columns that get window sums: the output pixels and, with the left-right
  // check, those that can meet them in the right view (nd - 1 either side).
  // With kWinners only pixels in [vx0, vx1] claim right pixels, so nothing
  // outside that range is needed (the full frame saves nd - 1 columns a row).
  const bool lr = params_.lr_check;
  const bool lr_full = lr && params_.lr_mode == LrMode::kFull;
  const bool lr_winners = lr && params_.lr_mode == LrMode::kWinners;
  const bool claim_inside = lr_winners && params_.lr_claimants_inside_roi && roi != nullptr;
  const int32_t margin = lr && !claim_inside ? nd - 1 : 0;
  const int32_t cx0 = Max(Max(r, Max(o.x, vx0) - margin), lr_winners ? vx0 : 0);
  const int32_t cx1 = Min(Min(w - 1 - r, Min(ox1, vx1) + margin), lr_winners ? vx1 : w);
  const int32_t px0 = Max(o.x, vx0), px1 = Min(ox1, vx1);  // pixels that get a disparity
  if (cy0 > cy1 || px0 > px1 || cx0 > cx1) return Status::kOk;

  const kernels::KernelSet& kn = *kernels_;
  const bool sad = params_.cost == CostKind::kSad;
  const int32_t cap = params_.prefilter_cap;
  const int32_t tex_thr = params_.texture_threshold;
  const bool use_tex = tex_thr > 0;
  // Columns of the column sums, and the right-image columns they read.
  const int32_t sx0 = cx0 - r, sx1 = cx1 + r;  // inclusive, inside [0, w-1]
  const int32_t rx0 = Clamp(sx0 - min_d - nd + 1, 0, w - 1);
  const int32_t rx1 = Clamp(sx1 - min_d, 0, w - 1);
  const int32_t j_lo = w - 1 - sx1, j_hi = w - 1 - sx0 + nd - 1;  // reversed-row index range

  // Only the columns the column sums read: [sx0, sx1] of the left image,
  // [rx0, rx1] of the right (the reversed rows' source).
  if (sad || use_tex) PrefilterRows(left, cy0 - r, cy1 + r + 1, sx0, sx1, ws_->pre_l);
  if (sad) PrefilterRows(right, cy0 - r, cy1 + r + 1, rx0, rx1, ws_->pre_r);

  // rev[j] = src[clamp(w - 1 - min_d - j)]: the part inside the row is a
  // reversed copy, the ends replicate the border pixels.
  const int32_t j_in_lo = Max(j_lo, -min_d), j_in_hi = Min(j_hi, w - 1 - min_d);
  // The bounds are copied to locals: byte stores may alias anything, so a
  // bound read through the capture would be reloaded after every byte (and the
  // reversed copy would not be vectorised).
  auto build_rev_u8 = [&](int32_t y, uint8_t* rev) {
    const uint8_t* src = ws_->pre_r + static_cast<ptrdiff_t>(y) * w;
    const int32_t lo = j_lo, hi = j_hi, in_lo = j_in_lo, in_hi = j_in_hi;
    const uint8_t first = src[0], last = src[w - 1];
    for (int32_t j = lo; j < Min(in_lo, hi + 1); ++j) rev[j] = last;
    const uint8_t* s = src + (w - 1 - min_d);
    for (int32_t j = in_lo; j <= in_hi; ++j) rev[j] = s[-j];
    for (int32_t j = Max(in_hi + 1, lo); j <= hi; ++j) rev[j] = first;
  };
  auto build_rev_u32 = [&](int32_t y, uint32_t* rev) {
    const uint32_t* src = ws_->census_r[y & (kCensusRing - 1)];
    const int32_t lo = j_lo, hi = j_hi, in_lo = j_in_lo, in_hi = j_in_hi;
    for (int32_t j = lo; j < Min(in_lo, hi + 1); ++j) rev[j] = src[w - 1];
    const uint32_t* s = src + (w - 1 - min_d);
    for (int32_t j = in_lo; j <= in_hi; ++j) rev[j] = s[-j];
    for (int32_t j = Max(in_hi + 1, lo); j <= hi; ++j) rev[j] = src[0];
  };
  // Census rows: of the smoothed images (a ring of kSmoothRing rows each, made
  // in increasing y as the census rows need them) or of the raw images.
  const bool smooth = params_.census_smooth;
  int32_t smooth_next = Max(cy0 - r - 3, 0);  // next row to smooth
  auto census_rows = [&](int32_t y) {
    const uint8_t* rows_l[7];
    const uint8_t* rows_r[7];
    if (smooth) {
      for (; smooth_next <= Min(y + 3, h - 1); ++smooth_next) {
        // Only the columns the census rows read: 4 either side of theirs, inside the image.
        SmoothRow(left, smooth_next, Max(sx0 - 4, 0), Min(sx1 + 4, w - 1), ws_->smooth_l[smooth_next & (kSmoothRing - 1)]);
        SmoothRow(right, smooth_next, Max(rx0 - 4, 0), Min(rx1 + 4, w - 1),
                  ws_->smooth_r[smooth_next & (kSmoothRing - 1)]);
      }
    }
    for (int32_t i = 0; i < 7; ++i) {
      const int32_t yy = Clamp(y + i - 3, 0, h - 1);
      rows_l[i] = smooth ? ws_->smooth_l[yy & (kSmoothRing - 1)] : left.Row(yy);
      rows_r[i] = smooth ? ws_->smooth_r[yy & (kSmoothRing - 1)] : right.Row(yy);
    }
    CensusRow(rows_l, w, sx0, sx1 + 1, ws_->census_l[y & (kCensusRing - 1)]);
    CensusRow(rows_r, w, rx0, rx1 + 1, ws_->census_r[y & (kCensusRing - 1)]);
  };
  const size_t ring_row_bytes = static_cast<size_t>(sx1 - sx0 + 1) * static_cast<size_t>(nd);
  const bool ring = !sad && params_.census_cost_ring && static_cast<size_t>(2 * r + 1) * ring_row_bytes <= Scratch::kCostRingBytes;
  const int32_t ring_y0 = cy0 - r;  // the first row added: ring slot (y - ring_y0) mod block_size
  // Adds image row ya to the column sums and removes row ys (ys < 0: nothing).
  auto column_update = [&](int32_t ya, int32_t ys) {
    if (sad) {
      build_rev_u8(ya, ws_->rev_add);
      const uint8_t* la = ws_->pre_l + static_cast<ptrdiff_t>(ya) * w;
      const uint8_t* ls = kZeroU8;
      const uint8_t* rs = kZeroU8;
      if (ys >= 0) {
        build_rev_u8(ys, ws_->rev_sub);
        ls = ws_->pre_l + static_cast<ptrdiff_t>(ys) * w;
        rs = ws_->rev_sub;
      }
      kn.column_update_sad(la, ws_->rev_add, ls, rs, sx0, sx1 + 1, w, nd, ws_->colsum);
    } else if (ring) {
      census_rows(ya);
      build_rev_u32(ya, ws_->rev32_add);
      uint8_t* slot = ws_->cost_ring + static_cast<size_t>((ya - ring_y0) % (2 * r + 1)) * ring_row_bytes;
      kn.column_update_census_ring(ws_->census_l[ya & (kCensusRing - 1)], ws_->rev32_add, slot, ys >= 0, sx0,
                                   sx1 + 1, w, nd, ws_->colsum);
    } else {
      census_rows(ya);
      build_rev_u32(ya, ws_->rev32_add);
      const uint32_t* ls = kZeroU32;
      const uint32_t* rs = kZeroU32;
      if (ys >= 0) {
        build_rev_u32(ys, ws_->rev32_sub);
        ls = ws_->census_l[ys & (kCensusRing - 1)];
        rs = ws_->rev32_sub;
      }
      kn.column_update_census(ws_->census_l[ya & (kCensusRing - 1)], ws_->rev32_add, ls, rs, sx0, sx1 + 1, w,
                              nd, ws_->colsum);
    }
    if (use_tex) {
      const uint8_t* la = ws_->pre_l + static_cast<ptrdiff_t>(ya) * w;
      const uint8_t* ls = ys >= 0 ? ws_->pre_l + static_cast<ptrdiff_t>(ys) * w : nullptr;
      int32_t* const tex_col = ws_->tex_col;
      for (int32_t x = sx0, x_end = sx1; x <= x_end; ++x) {
        int32_t v = tex_col[x] + (la[x] > cap ? la[x] - cap : cap - la[x]);
        if (ls != nullptr) v -= ls[x] > cap ? ls[x] - cap : cap - ls[x];
        tex_col[x] = v;
      }
    }
  };

  std::memset(ws_->colsum + static_cast<ptrdiff_t>(sx0) * nd, 0,
              sizeof(int16_t) * static_cast<size_t>(sx1 - sx0 + 1) * static_cast<size_t>(nd));
  std::memset(ws_->tex_col + sx0, 0, sizeof(int32_t) * static_cast<size_t>(sx1 - sx0 + 1));
  for (int32_t yy = cy0 - r; yy <= cy0 + r; ++yy) column_update(yy, -1);

  const kernels::RowWta wta{ws_->wta_best, ws_->wta_c1, ws_->wta_c2, ws_->wta_cm, ws_->wta_cp};
  const kernels::FinishParams finish{min_d, nd, tex_thr, params_.uniqueness_ratio, params_.subpixel,
                                     params_.subpixel_equiangular, want_conf};
  for (int32_t y = cy0; y <= cy1; ++y) {
    if (y > cy0) column_update(y + r, y - r - 1);
    if (lr) {
      const int32_t j0 = w - 1 - cx1, n = cx1 - cx0 + nd;
      std::fill_n(ws_->rb_cost + j0, n, int16_t{INT16_MAX});
      std::fill_n(ws_->rb_k + j0, n, int16_t{0});
    }
    kn.aggregate_row(ws_->colsum, nd, r, cx0, cx1 + 1, w, ws_->sums, lr_full ? ws_->rb_cost : nullptr,
                     lr_full ? ws_->rb_k : nullptr, wta);
    // Pixels outside the output only matter as claimants of right pixels
    // (kWinners, where [cx0, cx1] lies inside [vx0, vx1]).
    const int32_t fx0 = lr_winners ? cx0 : px0, fx1 = lr_winners ? cx1 : px1;
    if (use_tex) {
      int32_t tex = 0;
      for (int32_t x = fx0 - r; x < fx0 + r; ++x) tex += ws_->tex_col[x];
      for (int32_t x = fx0; x <= fx1; ++x) {
        tex += ws_->tex_col[x + r];
        ws_->tex_win[x] = static_cast<int16_t>(tex);  // at most 441 * 31
        tex -= ws_->tex_col[x - r];
      }
    }
    kn.finish_row(wta, use_tex ? ws_->tex_win : nullptr, finish, fx0, fx1 + 1, ws_->row_disp, ws_->row_conf);
    if (lr_winners) {
      // In increasing x, branch-free (whether a pixel passed is data-dependent):
      // the least cost claims, ties keep the earlier claimant.
      // Local pointers: an int16 store may alias the matcher's members.
      int16_t* const rb_cost = ws_->rb_cost;
      int16_t* const rb_k = ws_->rb_k;
      const int16_t* const row_disp = ws_->row_disp;
      for (int32_t x = cx0, x_end = cx1; x <= x_end; ++x) {
        const int32_t j = w - 1 - x + wta.best[x];
        const int32_t c1 = wta.c1[x];
        const bool take = row_disp[x] != kInvalidDisparity && c1 < rb_cost[j];
        rb_cost[j] = take ? static_cast<int16_t>(c1) : rb_cost[j];
        rb_k[j] = take ? wta.best[x] : rb_k[j];
      }
    }
    int16_t* drow = Row16(disparity, y);
    uint8_t* crow = want_conf ? confidence.Row(y) : nullptr;
    const int32_t lr_max_diff = params_.lr_max_diff;
    if (lr) {
      // |k - kr| > lr_max_diff as one unsigned compare, a select (branch-free:
      // the outcome is data-dependent).
      const uint32_t span = 2u * static_cast<uint32_t>(lr_max_diff);
      const int16_t* const rb_k = ws_->rb_k;
      const int16_t* const row_disp = ws_->row_disp;
      for (int32_t x = px0, x_end = px1; x <= x_end; ++x) {
        const int32_t k = wta.best[x];
        const int32_t kr = rb_k[w - 1 - x + k];
        const bool off = static_cast<uint32_t>(k - kr + lr_max_diff) > span;
        drow[x] = off ? kInvalidDisparity : row_disp[x];
      }
    } else {
      std::copy_n(ws_->row_disp + px0, px1 - px0 + 1, drow + px0);
    }
    if (crow != nullptr) {
      const uint8_t* const row_conf = ws_->row_conf;
      for (int32_t x = px0, x_end = px1; x <= x_end; ++x) crow[x] = drow[x] == kInvalidDisparity ? uint8_t{0} : row_conf[x];
    }
  }

  if (params_.speckle_window > 0) SpeckleFilter(disparity, confidence, o);
  return Status::kOk;
}

void StereoMatcher::SpeckleFilter(ImageView<int16_t> disp, GrayView conf, const Rect& rc) {
  const int32_t w = disp.width();
  const int32_t x1 = rc.x + rc.w - 1, y1 = rc.y + rc.h - 1;
  const int32_t range = params_.speckle_range;
  const int32_t min_size = params_.speckle_window;
  auto idx = [w](int32_t x, int32_t y) { return static_cast<uint32_t>(y) * static_cast<uint32_t>(w) + static_cast<uint32_t>(x); };
  auto seen = [this](uint32_t i) { return (ws_->speckle_seen[i >> 5] >> (i & 31u)) & 1u; };
  auto mark = [this](uint32_t i) { ws_->speckle_seen[i >> 5] |= 1u << (i & 31u); };
  for (int32_t y = rc.y; y <= y1; ++y) {
    for (int32_t x = rc.x; x <= x1; ++x) {
      const uint32_t i = idx(x, y);
      ws_->speckle_seen[i >> 5] &= ~(1u << (i & 31u));
    }
  }
  for (int32_t y = rc.y; y <= y1; ++y) {
    for (int32_t x = rc.x; x <= x1; ++x) {
      const uint32_t seed = idx(x, y);
      if (Row16(disp, y)[x] == kInvalidDisparity || seen(seed)) continue;
      mark(seed);
      uint32_t n = 0;
      ws_->speckle_queue[n++] = seed;
      for (uint32_t head = 0; head < n; ++head) {
        const uint32_t p = ws_->speckle_queue[head];
        const int32_t px = static_cast<int32_t>(p % static_cast<uint32_t>(w));
        const int32_t py = static_cast<int32_t>(p / static_cast<uint32_t>(w));
        const int32_t dp = Row16(disp, py)[px];
        const int32_t nx[4] = {px - 1, px + 1, px, px};
        const int32_t ny[4] = {py, py, py - 1, py + 1};
        for (int32_t t = 0; t < 4; ++t) {
          if (nx[t] < rc.x || nx[t] > x1 || ny[t] < rc.y || ny[t] > y1) continue;
          const uint32_t q = idx(nx[t], ny[t]);
          if (seen(q)) continue;
          const int32_t dq = Row16(disp, ny[t])[nx[t]];
          if (dq == kInvalidDisparity || dq - dp > range || dp - dq > range) continue;
          mark(q);
          ws_->speckle_queue[n++] = q;
        }
      }
      if (n < static_cast<uint32_t>(min_size)) {
        for (uint32_t t = 0; t < n; ++t) {
          const int32_t px = static_cast<int32_t>(ws_->speckle_queue[t] % static_cast<uint32_t>(w));
          const int32_t py = static_cast<int32_t>(ws_->speckle_queue[t] / static_cast<uint32_t>(w));
          Row16(disp, py)[px] = kInvalidDisparity;
          if (!conf.empty()) conf.At(px, py) = 0;
        }
      }
    }
  }
}

}  // namespace hpe::stereo
