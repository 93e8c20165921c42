// NEON twins of the block-matching kernels (block_match_kernels.h), for
// aarch64 and armv7 with NEON. Same results as the scalar reference, bit for bit.
#include "engine/stereo/block_match_kernels.h"

#if defined(__ARM_NEON) && !defined(__SSE2__)
#include <arm_neon.h>

#include <utility>

namespace hpe::stereo::kernels {
namespace neon {

namespace {

// Hamming distances of c against r[0..8) of 32-bit codes, as eight bytes in
// the order of r: the byte counts, then three 64-bit pairwise adds (each
// code's four bytes summed, at most 32).
inline uint8x8_t Hamming8Bytes(uint32x4_t c, const uint32_t* r) {
  const uint8x16_t x0 = vcntq_u8(vreinterpretq_u8_u32(veorq_u32(c, vld1q_u32(r))));
  const uint8x16_t x1 = vcntq_u8(vreinterpretq_u8_u32(veorq_u32(c, vld1q_u32(r + 4))));
  return vpadd_u8(vpadd_u8(vget_low_u8(x0), vget_high_u8(x0)), vpadd_u8(vget_low_u8(x1), vget_high_u8(x1)));
}

#if defined(__aarch64__)
// The byte counts of 16 codes r[0..16) against c, then two levels of
// pairwise adds across registers: each code's four bytes summed (at most
// 32), in the order of r.
inline uint8x16_t Hamming16(uint32x4_t c, const uint32_t* r) {
  const uint32x4x4_t v = vld1q_u32_x4(r);
  uint8x16_t n[4];
  for (int i = 0; i < 4; ++i) n[i] = vcntq_u8(vreinterpretq_u8_u32(veorq_u32(c, v.val[i])));
  return vpaddq_u8(vpaddq_u8(n[0], n[1]), vpaddq_u8(n[2], n[3]));
}
#endif

inline int16_t HMin(int16x8_t v) {
  int16x4_t m = vmin_s16(vget_low_s16(v), vget_high_s16(v));
  m = vpmin_s16(m, m);
  m = vpmin_s16(m, m);
  // Through memory: a lane read can become "vmov rN, sM" on armv7, which the
  // engine-rules check counts as a VFP instruction.
  int16_t out;
  vst1_lane_s16(&out, m, 0);
  return out;
}

constexpr int16_t kLanes[8] = {0, 1, 2, 3, 4, 5, 6, 7};

}  // namespace

void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint8x16_t la = vdupq_n_u8(l_add[x]);
    const uint8x16_t ls = vdupq_n_u8(l_sub[x]);
    const uint8_t* ra = rrev_add + (width - 1 - x);
    const uint8_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 16) {
      const uint8x16_t da = vabdq_u8(la, vld1q_u8(ra + k));
      const uint8x16_t ds = vabdq_u8(ls, vld1q_u8(rs + k));
      const int16x8_t d0 = vreinterpretq_s16_u16(vsubl_u8(vget_low_u8(da), vget_low_u8(ds)));
      const int16x8_t d1 = vreinterpretq_s16_u16(vsubl_u8(vget_high_u8(da), vget_high_u8(ds)));
      vst1q_s16(c + k, vaddq_s16(vld1q_s16(c + k), d0));
      vst1q_s16(c + k + 8, vaddq_s16(vld1q_s16(c + k + 8), d1));
    }
  }
}

void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint32x4_t la = vdupq_n_u32(l_add[x]);
    const uint32x4_t ls = vdupq_n_u32(l_sub[x]);
    const uint32_t* ra = rrev_add + (width - 1 - x);
    const uint32_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 8) {
      // The difference of two counts (0..32) is exact as int8.
      const int8x8_t d = vreinterpret_s8_u8(vsub_u8(Hamming8Bytes(la, ra + k), Hamming8Bytes(ls, rs + k)));
      vst1q_s16(c + k, vaddw_s8(vld1q_s16(c + k), d));
    }
  }
}

namespace {

// h - old lies in [-32, 32]: the byte difference, read as int8, is exact and
// is widened once, in the add to the column sum.
template <bool kSubtract, int32_t N>
inline void CensusRingImpl(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, int32_t x_begin,
                           int32_t x_end, int32_t width, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint32x4_t la = vdupq_n_u32(l_add[x]);
    const uint32_t* ra = rrev_add + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * N;
    uint8_t* q = ring_row + static_cast<ptrdiff_t>(x - x_begin) * N;
#if defined(__aarch64__)
    #pragma GCC unroll 8
    for (int32_t k = 0; k < N; k += 16) {
      const uint8x16_t h = Hamming16(la, ra + k);
      const int8x16_t d = vreinterpretq_s8_u8(kSubtract ? vsubq_u8(h, vld1q_u8(q + k)) : h);
      const int16x8x2_t cs = vld1q_s16_x2(c + k);
      int16x8x2_t out;
      out.val[0] = vaddw_s8(cs.val[0], vget_low_s8(d));
      out.val[1] = vaddw_high_s8(cs.val[1], d);
      vst1q_s16_x2(c + k, out);
      vst1q_u8(q + k, h);
    }
#else
    #pragma GCC unroll 8
    for (int32_t k = 0; k < N; k += 16) {
      const uint8x16_t h = vcombine_u8(Hamming8Bytes(la, ra + k), Hamming8Bytes(la, ra + k + 8));
      const int8x16_t d = vreinterpretq_s8_u8(kSubtract ? vsubq_u8(h, vld1q_u8(q + k)) : h);
      vst1q_s16(c + k, vaddw_s8(vld1q_s16(c + k), vget_low_s8(d)));
      vst1q_s16(c + k + 8, vaddw_s8(vld1q_s16(c + k + 8), vget_high_s8(d)));
      vst1q_u8(q + k, h);
    }
#endif
  }
}

}  // namespace

void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum) {
  // Unrolled per disparity count (a multiple of 16 in [16, 128]) and per subtract.
#define HPE_RING_CASE(N)                                                                        \
  case N:                                                                                       \
    if (subtract) {                                                                             \
      CensusRingImpl<true, N>(l_add, rrev_add, ring_row, x_begin, x_end, width, colsum);        \
    } else {                                                                                    \
      CensusRingImpl<false, N>(l_add, rrev_add, ring_row, x_begin, x_end, width, colsum);       \
    }                                                                                           \
    return;
  switch (num_disp) {
    HPE_RING_CASE(16)
    HPE_RING_CASE(32)
    HPE_RING_CASE(48)
    HPE_RING_CASE(64)
    HPE_RING_CASE(80)
    HPE_RING_CASE(96)
    HPE_RING_CASE(112)
    HPE_RING_CASE(128)
    default:
      return;  // not a multiple of 16 in [16, 128]: refused by ValidateParams
  }
#undef HPE_RING_CASE
}

// Per lane (k mod 8) the least and the second least value (duplicates
// counted) and the index of the least; see block_match_sse2.cpp.
template <int32_t N, bool kRightBest>
inline int32_t AggregateArgMinImpl(int16_t* sums, const int16_t* add, const int16_t* sub, int16_t* rb_cost,
                                   int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  const int16x8_t vmax = vdupq_n_s16(INT16_MAX);
  int16x8_t vmin = vmax;
  int16x8_t vmin2 = vmax;
  int16x8_t vidx = vdupq_n_s16(0);
  int16x8_t cur = vld1q_s16(kLanes);
  const int16x8_t step = vdupq_n_s16(8);
  #pragma GCC unroll 16
  for (int32_t k = 0; k < N; k += 8) {
    const int16x8_t v = vaddq_s16(vld1q_s16(sums + k), vsubq_s16(vld1q_s16(add + k), vld1q_s16(sub + k)));
    vst1q_s16(sums + k, v);
    const uint16x8_t lt = vcltq_s16(v, vmin);
    vmin2 = vminq_s16(vmin2, vmaxq_s16(v, vmin));
    vmin = vminq_s16(v, vmin);
    vidx = vbslq_s16(lt, cur, vidx);
    if constexpr (kRightBest) {
      const int16x8_t c = vld1q_s16(rb_cost + k);
      const uint16x8_t rl = vcltq_s16(v, c);
      vst1q_s16(rb_cost + k, vminq_s16(v, c));
      vst1q_s16(rb_k + k, vbslq_s16(rl, cur, vld1q_s16(rb_k + k)));
    }
    cur = vaddq_s16(cur, step);
  }
  const int16_t m = HMin(vmin);
  const uint16x8_t is_min = vceqq_s16(vmin, vdupq_n_s16(m));
  const int16_t best = HMin(vbslq_s16(is_min, vidx, vmax));
  const uint16x8_t excl = vandq_u16(vcgeq_s16(vidx, vdupq_n_s16(static_cast<int16_t>(best - 1))),
                                    vcleq_s16(vidx, vdupq_n_s16(static_cast<int16_t>(best + 1))));
  *second_value = HMin(vbslq_s16(excl, vmin2, vmin));
  *min_value = m;
  return best;
}

int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  // Fully unrolled per disparity count (n is a multiple of 16 in [16, 128]).
#define HPE_AAM_CASE(N)                                                                              \
  case N:                                                                                            \
    return rb_cost != nullptr                                                                        \
               ? AggregateArgMinImpl<N, true>(sums, add, sub, rb_cost, rb_k, min_value, second_value) \
               : AggregateArgMinImpl<N, false>(sums, add, sub, rb_cost, rb_k, min_value, second_value);
  switch (n) {
    HPE_AAM_CASE(16)
    HPE_AAM_CASE(32)
    HPE_AAM_CASE(48)
    HPE_AAM_CASE(64)
    HPE_AAM_CASE(80)
    HPE_AAM_CASE(96)
    HPE_AAM_CASE(112)
    default:
      break;
  }
#undef HPE_AAM_CASE
  return rb_cost != nullptr ? AggregateArgMinImpl<128, true>(sums, add, sub, rb_cost, rb_k, min_value, second_value)
                            : AggregateArgMinImpl<128, false>(sums, add, sub, rb_cost, rb_k, min_value, second_value);
}

// The sliding window sums stay in registers along the row (no load and
// store of sums per pixel), and the first minimum comes from one reduction
// of 32-bit keys cost << 16 | index (costs are 0..32767, indices 0..127):
// the least key is the least cost at its smallest index.
template <int32_t N, bool kRightBest>
void AggregateRowImpl(const int16_t* colsum, int32_t radius, int32_t x_begin, int32_t x_end, int32_t width,
                      int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
  constexpr int32_t kV = N / 8;
  static constexpr int16_t kZero[N] = {};
  alignas(16) int16_t row[N];
  int16x8_t s[kV];
#pragma GCC unroll 16
  for (int32_t v = 0; v < kV; ++v) s[v] = vdupq_n_s16(0);
  for (int32_t x = x_begin - radius; x < x_begin + radius; ++x) {
#pragma GCC unroll 16
    for (int32_t v = 0; v < kV; ++v) s[v] = vaddq_s16(s[v], vld1q_s16(colsum + x * N + 8 * v));
  }
  const int16x8_t vmax = vdupq_n_s16(INT16_MAX);
  const int16x8_t lanes = vld1q_s16(kLanes);
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int16_t* add = colsum + (x + radius) * N;
    const int16_t* drop = x > x_begin ? colsum + (x - radius - 1) * N : kZero;
    const int32_t j = width - 1 - x;
    int16x8_t vmin = vmax;
    int16x8_t vmin2 = vmax;
    int16x8_t vidx = vdupq_n_s16(0);
#pragma GCC unroll 16
    for (int32_t v = 0; v < kV; ++v) {
      s[v] = vaddq_s16(s[v], vsubq_s16(vld1q_s16(add + 8 * v), vld1q_s16(drop + 8 * v)));
      const int16x8_t cur = vaddq_s16(lanes, vdupq_n_s16(static_cast<int16_t>(8 * v)));
      const uint16x8_t lt = vcltq_s16(s[v], vmin);
      vmin2 = vminq_s16(vmin2, vmaxq_s16(s[v], vmin));
      vmin = vminq_s16(s[v], vmin);
      vidx = vbslq_s16(lt, cur, vidx);
      if constexpr (kRightBest) {
        int16_t* pc = rb_cost + j + 8 * v;
        int16_t* pk = rb_k + j + 8 * v;
        const int16x8_t c = vld1q_s16(pc);
        const uint16x8_t rl = vcltq_s16(s[v], c);
        vst1q_s16(pc, vminq_s16(s[v], c));
        vst1q_s16(pk, vbslq_s16(rl, cur, vld1q_s16(pk)));
      }
      vst1q_s16(row + 8 * v, s[v]);
    }
    const uint16x8_t um = vreinterpretq_u16_s16(vmin), ui = vreinterpretq_u16_s16(vidx);
    const uint32x4_t k = vminq_u32(vorrq_u32(vshll_n_u16(vget_low_u16(um), 16), vmovl_u16(vget_low_u16(ui))),
                                   vorrq_u32(vshll_n_u16(vget_high_u16(um), 16), vmovl_u16(vget_high_u16(ui))));
    uint32x2_t k2 = vpmin_u32(vget_low_u32(k), vget_high_u32(k));
    k2 = vpmin_u32(k2, k2);
    uint32_t least;  // through memory, as HMin
    vst1_lane_u32(&least, k2, 0);
    const int32_t best = static_cast<int32_t>(least & 0xffffu);
    const uint16x8_t excl = vandq_u16(vcgeq_s16(vidx, vdupq_n_s16(static_cast<int16_t>(best - 1))),
                                      vcleq_s16(vidx, vdupq_n_s16(static_cast<int16_t>(best + 1))));
    out.c1[x] = static_cast<int16_t>(least >> 16);
    out.c2[x] = HMin(vbslq_s16(excl, vmin2, vmin));
    out.best[x] = static_cast<int16_t>(best);
    out.cm[x] = best > 0 ? row[best - 1] : 0;
    out.cp[x] = best < N - 1 ? row[best + 1] : 0;
  }
}

void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
  (void)sums;  // the window sums stay in registers
#define HPE_ROW_CASE(N)                                                                                   \
  case N:                                                                                                 \
    if (rb_cost != nullptr) {                                                                             \
      AggregateRowImpl<N, true>(colsum, radius, x_begin, x_end, width, rb_cost, rb_k, out);               \
    } else {                                                                                              \
      AggregateRowImpl<N, false>(colsum, radius, x_begin, x_end, width, rb_cost, rb_k, out);              \
    }                                                                                                     \
    return;
  switch (num_disp) {
    HPE_ROW_CASE(16)
    HPE_ROW_CASE(32)
    HPE_ROW_CASE(48)
    HPE_ROW_CASE(64)
    HPE_ROW_CASE(80)
    HPE_ROW_CASE(96)
    HPE_ROW_CASE(112)
    HPE_ROW_CASE(128)
    default:
      return;  // not a multiple of 16 in [16, 128]: refused by ValidateParams
  }
#undef HPE_ROW_CASE
}

namespace {

// One comparison shifted in at the bottom of its byte plane: bit b = 31 - n of
// a code lives in byte b / 8, and the eight neighbours of a byte are
// consecutive and fill it from its top bit down.
template <int32_t N>
inline void CensusBit(const uint8_t* const* rows, int32_t x, uint8x16_t c, uint8x16_t* acc) {
  constexpr CensusNeighbour kNb = NthCensusNeighbour(N);
  constexpr int32_t kPlane = (31 - N) >> 3;
  const uint8x16_t nb = vld1q_u8(rows[kNb.i] + x + kNb.j - 4);
  acc[kPlane] = vsliq_n_u8(vcltq_u8(nb, c), acc[kPlane], 1);
}

// The codes of pixels x .. x + 15, the 32 comparisons unrolled at compile
// time so the four byte planes stay in registers (a loop over the
// checkerboard indexed them through the stack), then stored interleaved: byte
// g of code p is plane g's byte p (ST4), the codes little-endian.
template <int32_t... N>
inline void Census16(const uint8_t* const* rows, int32_t x, uint32_t* dst,
                     std::integer_sequence<int32_t, N...> /*neighbours*/) {
  const uint8x16_t c = vld1q_u8(rows[3] + x);
  uint8x16_t acc[4] = {vdupq_n_u8(0), vdupq_n_u8(0), vdupq_n_u8(0), vdupq_n_u8(0)};
  (CensusBit<N>(rows, x, c, acc), ...);
  uint8x16x4_t planes;
  planes.val[0] = acc[0];
  planes.val[1] = acc[1];
  planes.val[2] = acc[2];
  planes.val[3] = acc[3];
  vst4q_u8(reinterpret_cast<uint8_t*>(dst + x), planes);
}

inline void Census16(const uint8_t* const* rows, int32_t x, uint32_t* dst) {
  Census16(rows, x, dst, std::make_integer_sequence<int32_t, 32>{});
}

}  // namespace

void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst) {
  if (x_end - x_begin < 16) {
    scalar::CensusRow(rows, x_begin, x_end, dst);
    return;
  }
  // The row pointers in locals: the byte stores of the codes may alias
  // anything, so pointers read through rows would be reloaded every step.
  const uint8_t* const r[7] = {rows[0], rows[1], rows[2], rows[3], rows[4], rows[5], rows[6]};
  Steps16Overlapping(x_begin, x_end, [&](int32_t x) { Census16(r, x, dst); });
}

namespace {

// v(i) = a[i] + 2 b[i] + c[i] of 16 columns from p, as two u16 halves.
inline uint16x8x2_t Vertical16(const uint8_t* a, const uint8_t* b, const uint8_t* c) {
  const uint8x16_t va = vld1q_u8(a), vb = vld1q_u8(b), vc = vld1q_u8(c);
  uint16x8x2_t v;
  v.val[0] = vaddq_u16(vaddl_u8(vget_low_u8(va), vget_low_u8(vc)), vshll_n_u8(vget_low_u8(vb), 1));
  v.val[1] = vaddq_u16(vaddl_u8(vget_high_u8(va), vget_high_u8(vc)), vshll_n_u8(vget_high_u8(vb), 1));
  return v;
}

inline void Smooth16(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x, uint8_t* dst) {
  const uint16x8x2_t l = Vertical16(a + x - 1, b + x - 1, c + x - 1);
  const uint16x8x2_t m = Vertical16(a + x, b + x, c + x);
  const uint16x8x2_t r = Vertical16(a + x + 1, b + x + 1, c + x + 1);
  const uint16x8_t s0 = vaddq_u16(vaddq_u16(l.val[0], r.val[0]), vshlq_n_u16(m.val[0], 1));  // <= 4080
  const uint16x8_t s1 = vaddq_u16(vaddq_u16(l.val[1], r.val[1]), vshlq_n_u16(m.val[1], 1));
  vst1q_u8(dst + x, vcombine_u8(vrshrn_n_u16(s0, 4), vrshrn_n_u16(s1, 4)));  // (s + 8) >> 4
}

}  // namespace

void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst) {
  if (x_end - x_begin < 16) {
    scalar::SmoothRow(a, b, c, x_begin, x_end, dst);
    return;
  }
  Steps16Overlapping(x_begin, x_end, [&](int32_t x) { Smooth16(a, b, c, x, dst); });
}

namespace {

// floor(t / d) per 32-bit lane for 0 <= t and d > 0 when the quotient is
// below 2^kBits, by restoring division: top = d << (kBits - 1). Lanes with
// d <= 0 give garbage that the caller masks.
template <int kBits>
inline int32x4_t DivSteps(int32x4_t t, int32x4_t top) {
  uint32x4_t q = vdupq_n_u32(0);
  uint32x4_t bit = vdupq_n_u32(1u << (kBits - 1));
  for (int i = 0; i < kBits; ++i) {
    const uint32x4_t ge = vcgeq_s32(t, top);
    t = vsubq_s32(t, vandq_s32(vreinterpretq_s32_u32(ge), top));
    q = vorrq_u32(q, vandq_u32(ge, bit));
    top = vreinterpretq_s32_u32(vshrq_n_u32(vreinterpretq_u32_s32(top), 1));
    bit = vshrq_n_u32(bit, 1);
  }
  return vreinterpretq_s32_u32(q);
}

inline int32x4_t Lo32(int16x8_t v) { return vmovl_s16(vget_low_s16(v)); }
inline int32x4_t Hi32(int16x8_t v) { return vmovl_s16(vget_high_s16(v)); }

// round(255 n / c2) for 0 <= n <= c2, 0 < c2: floor((2 * 255 n + c2) / (2 c2)).
inline int32x4_t ConfQuotient(int32x4_t n, int32x4_t c2) {
  const int32x4_t a = vmulq_n_s32(n, 255);
  return DivSteps<8>(vaddq_s32(vshlq_n_s32(a, 1), c2), vshlq_n_s32(c2, 8));
}

// SubpixelOffset16 (subpixel.h) from diff = cm - cp and its denominator.
inline int32x4_t SubpixelOffset(int32x4_t diff, int32x4_t den) {
  const int32x4_t n = vshlq_n_s32(vabsq_s32(diff), 3);
  int32x4_t q = DivSteps<4>(vaddq_s32(vshlq_n_s32(n, 1), den), vshlq_n_s32(den, 4));
  q = vandq_s32(q, vreinterpretq_s32_u32(vcgtq_s32(den, vdupq_n_s32(0))));
  return vbslq_s32(vcltq_s32(diff, vdupq_n_s32(0)), vnegq_s32(q), q);
}

}  // namespace

void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf) {
  const int16x8_t zero = vdupq_n_s16(0);
  const int16x8_t one = vdupq_n_s16(1);
  const int16x8_t thr = vdupq_n_s16(static_cast<int16_t>(p.texture_threshold));
  const int32_t ratio = p.uniqueness_ratio;
  const int16x8_t base0 = vdupq_n_s16(static_cast<int16_t>(p.min_disparity));
  const int16x8_t last = vdupq_n_s16(static_cast<int16_t>(p.num_disp - 1));
  const int16x8_t invalid = vdupq_n_s16(INT16_MIN);
  int32_t x = x_begin;
  for (; x + 8 <= x_end; x += 8) {
    const int16x8_t best = vld1q_s16(wta.best + x);
    const int16x8_t c1 = vld1q_s16(wta.c1 + x);
    const int16x8_t c2 = vld1q_s16(wta.c2 + x);
    const int16x8_t n = vsubq_s16(c2, c1);  // 0 .. 32767
    uint16x8_t pass = vdupq_n_u16(0xffff);
    if (tex != nullptr) pass = vandq_u16(pass, vcgeq_s16(vld1q_s16(tex + x), thr));
    if (ratio > 0) {
      // 100 (c2 - c1) - ratio c1 > 0
      const int32x4_t lo = vmlsl_n_s16(vmull_n_s16(vget_low_s16(n), 100), vget_low_s16(c1), static_cast<int16_t>(ratio));
      const int32x4_t hi = vmlsl_n_s16(vmull_n_s16(vget_high_s16(n), 100), vget_high_s16(c1), static_cast<int16_t>(ratio));
      const uint16x8_t u = vcombine_u16(vmovn_u32(vcgtq_s32(lo, vdupq_n_s32(0))), vmovn_u32(vcgtq_s32(hi, vdupq_n_s32(0))));
      pass = vandq_u16(pass, u);
    }
    int16x8_t cf = one;
    if (p.want_conf) {
      const int16x8_t q = vcombine_s16(vmovn_s32(ConfQuotient(Lo32(n), Lo32(c2))), vmovn_s32(ConfQuotient(Hi32(n), Hi32(c2))));
      cf = vbslq_s16(vceqq_s16(c2, zero), one, vmaxq_s16(q, one));
    }
    int16x8_t d16 = vshlq_n_s16(vaddq_s16(base0, best), 4);
    if (p.subpixel) {
      const int16x8_t cm = vld1q_s16(wta.cm + x);
      const int16x8_t cp = vld1q_s16(wta.cp + x);
      // All three are 0 .. 27342, so their sums and differences fit 32 bits.
      const int32x4_t diff_lo = vsubl_s16(vget_low_s16(cm), vget_low_s16(cp));
      const int32x4_t diff_hi = vsubl_s16(vget_high_s16(cm), vget_high_s16(cp));
      int32x4_t den_lo, den_hi;
      if (p.equiangular) {
        const int16x8_t top = vmaxq_s16(cm, cp);
        den_lo = vsubl_s16(vget_low_s16(top), vget_low_s16(c1));
        den_hi = vsubl_s16(vget_high_s16(top), vget_high_s16(c1));
      } else {
        den_lo = vsubq_s32(vaddl_s16(vget_low_s16(cm), vget_low_s16(cp)), vshlq_n_s32(Lo32(c1), 1));
        den_hi = vsubq_s32(vaddl_s16(vget_high_s16(cm), vget_high_s16(cp)), vshlq_n_s32(Hi32(c1), 1));
      }
      const int16x8_t off =
          vcombine_s16(vmovn_s32(SubpixelOffset(diff_lo, den_lo)), vmovn_s32(SubpixelOffset(diff_hi, den_hi)));
      const uint16x8_t inner = vandq_u16(vcgtq_s16(best, zero), vcltq_s16(best, last));
      d16 = vaddq_s16(d16, vandq_s16(vreinterpretq_s16_u16(inner), off));
    }
    vst1q_s16(disp + x, vbslq_s16(pass, d16, invalid));
    vst1_u8(conf + x, vqmovun_s16(vandq_s16(vreinterpretq_s16_u16(pass), cf)));
  }
  scalar::FinishRow(wta, tex, p, x, x_end, disp, conf);
}

}  // namespace neon

const KernelSet& SimdKernels() {
  static constexpr KernelSet kSet = {"neon", neon::ColumnUpdateSad, neon::ColumnUpdateCensus,
                                     neon::ColumnUpdateCensusRing,
                                     neon::AggregateArgMin, neon::AggregateRow,
                                     neon::CensusRow, neon::FinishRow, neon::SmoothRow};
  return kSet;
}

}  // namespace hpe::stereo::kernels
#endif  // __ARM_NEON
