// Scalar reference of the block-matching kernels (block_match_kernels.h).
#include "engine/stereo/block_match_kernels.h"

#include <cstddef>

#include "engine/core/rounding.h"
#include "engine/stereo/subpixel.h"

namespace hpe::stereo::kernels {
namespace scalar {

namespace {
inline int32_t AbsDiff(uint8_t a, uint8_t b) { return a > b ? a - b : b - a; }

// round(num / den), ties away from zero: the core rule (RoundedDiv in
// core/rounding.h) in 32 bits, for den > 0 and |num| < 2^29.
constexpr int32_t RoundedDivPos(int32_t num, int32_t den) {
  const int32_t a = num < 0 ? -num : num;
  const int32_t q = (2 * a + den) / (2 * den);
  return num < 0 ? -q : q;
}
static_assert(RoundedDivPos(5, 2) == RoundedDiv(5, 2) && RoundedDivPos(-5, 2) == RoundedDiv(-5, 2));
static_assert(RoundedDivPos(-7, 3) == RoundedDiv(-7, 3) && RoundedDivPos(7, 3) == RoundedDiv(7, 3));
static_assert(RoundedDivPos(-8, 3) == RoundedDiv(-8, 3) && RoundedDivPos(0, 9) == 0);
static_assert(RoundedDivPos(255 * 9, 18) == RoundedDiv(255 * 9, 18) && RoundedDivPos(-1, 2) == RoundedDiv(-1, 2));
}  // namespace

void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint8_t la = l_add[x];
    const uint8_t ls = l_sub[x];
    const uint8_t* ra = rrev_add + (width - 1 - x);
    const uint8_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; ++k) {
      c[k] = static_cast<int16_t>(c[k] + AbsDiff(la, ra[k]) - AbsDiff(ls, rs[k]));
    }
  }
}

void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint32_t la = l_add[x];
    const uint32_t ls = l_sub[x];
    const uint32_t* ra = rrev_add + (width - 1 - x);
    const uint32_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; ++k) {
      c[k] = static_cast<int16_t>(c[k] + Popcount32(la ^ ra[k]) - Popcount32(ls ^ rs[k]));
    }
  }
}

void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint32_t la = l_add[x];
    const uint32_t* ra = rrev_add + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    uint8_t* q = ring_row + static_cast<ptrdiff_t>(x - x_begin) * num_disp;
    for (int32_t k = 0; k < num_disp; ++k) {
      const int32_t h = Popcount32(la ^ ra[k]);
      c[k] = static_cast<int16_t>(c[k] + h - (subtract ? q[k] : 0));
      q[k] = static_cast<uint8_t>(h);
    }
  }
}

int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  int32_t best = 0;
  int16_t m = INT16_MAX;
  for (int32_t k = 0; k < n; ++k) {
    const int16_t v = static_cast<int16_t>(sums[k] + add[k] - sub[k]);
    sums[k] = v;
    if (v < m) {
      m = v;
      best = k;
    }
    if (rb_cost != nullptr && v < rb_cost[k]) {
      rb_cost[k] = v;
      rb_k[k] = static_cast<int16_t>(k);
    }
  }
  int16_t m2 = INT16_MAX;
  for (int32_t k = 0; k < n; ++k) {
    if ((k < best - 1 || k > best + 1) && sums[k] < m2) m2 = sums[k];
  }
  *min_value = m;
  *second_value = m2;
  return best;
}

void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
  static constexpr int16_t kZero[128] = {};
  for (int32_t k = 0; k < num_disp; ++k) sums[k] = 0;
  int16_t unused = 0;
  for (int32_t x = x_begin - radius; x < x_begin + radius; ++x) {
    (void)AggregateArgMin(sums, colsum + x * num_disp, kZero, num_disp, nullptr, nullptr, &unused, &unused);
  }
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int16_t* drop = x > x_begin ? colsum + (x - radius - 1) * num_disp : kZero;
    const int32_t j = width - 1 - x;
    const int32_t best = AggregateArgMin(sums, colsum + (x + radius) * num_disp, drop, num_disp,
                                         rb_cost != nullptr ? rb_cost + j : nullptr,
                                         rb_cost != nullptr ? rb_k + j : nullptr, &out.c1[x], &out.c2[x]);
    out.best[x] = static_cast<int16_t>(best);
    out.cm[x] = best > 0 ? sums[best - 1] : 0;
    out.cp[x] = best < num_disp - 1 ? sums[best + 1] : 0;
  }
}

void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint8_t c = rows[3][x];
    uint32_t code = 0;
    for (int32_t i = 0; i < 7; ++i) {
      const uint8_t* r = rows[i] + x - 4;
      for (int32_t j = (i & 1); j < 9; j += 2) {  // i + j even
        code = (code << 1) | (r[j] < c ? 1u : 0u);
      }
    }
    dst[x] = code;
  }
}

void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf) {
  const int32_t ratio = p.uniqueness_ratio;
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int32_t best = wta.best[x];
    const int32_t c1 = wta.c1[x], c2 = wta.c2[x];
    // Uniqueness: c2 - c1 <= floor(c1 * ratio / 100) <=> 100 (c2 - c1) <= c1 * ratio
    // (integers: 100 a <= b <=> a <= floor(b / 100)), without the division.
    const bool pass = !(tex != nullptr && tex[x] < p.texture_threshold) && !(ratio > 0 && 100 * (c2 - c1) <= c1 * ratio);
    const int32_t cf = p.want_conf ? Clamp(c2 > 0 ? RoundedDivPos(255 * (c2 - c1), c2) : 0, 1, 255) : 1;
    int32_t d16 = (p.min_disparity + best) * 16;
    if (p.subpixel && best > 0 && best < p.num_disp - 1) {
      d16 += SubpixelOffset16(wta.cm[x], c1, wta.cp[x], p.equiangular);
    }
    disp[x] = pass ? static_cast<int16_t>(d16) : int16_t{INT16_MIN};
    conf[x] = pass ? static_cast<uint8_t>(cf) : uint8_t{0};
  }
}

void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int32_t s = (a[x - 1] + 2 * b[x - 1] + c[x - 1]) + 2 * (a[x] + 2 * b[x] + c[x]) +
                      (a[x + 1] + 2 * b[x + 1] + c[x + 1]);
    dst[x] = static_cast<uint8_t>((s + 8) >> 4);
  }
}

}  // namespace scalar

const KernelSet& ScalarKernels() {
  static constexpr KernelSet kSet = {"scalar", scalar::ColumnUpdateSad, scalar::ColumnUpdateCensus,
                                     scalar::ColumnUpdateCensusRing,
                                     scalar::AggregateArgMin, scalar::AggregateRow,
                                     scalar::CensusRow, scalar::FinishRow, scalar::SmoothRow};
  return kSet;
}

#if !defined(__SSE2__) && !defined(__ARM_NEON)
const KernelSet& SimdKernels() { return ScalarKernels(); }
#endif

}  // namespace hpe::stereo::kernels
