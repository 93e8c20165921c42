// SSE2 twins of the block-matching kernels (block_match_kernels.h). Same
// results as the scalar reference, bit for bit (tests/stereo/kernels_test.cpp).
#include "engine/stereo/block_match_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>

#include <utility>

namespace hpe::stereo::kernels {
namespace sse2 {

namespace {

inline __m128i AbsDiffU8(__m128i a, __m128i b) { return _mm_or_si128(_mm_subs_epu8(a, b), _mm_subs_epu8(b, a)); }

// Per 32-bit lane popcount (0..32 in each lane).
inline __m128i Popcount32x4(__m128i v) {
  const __m128i m55 = _mm_set1_epi8(0x55);
  const __m128i m33 = _mm_set1_epi8(0x33);
  const __m128i m0f = _mm_set1_epi8(0x0f);
  v = _mm_sub_epi8(v, _mm_and_si128(_mm_srli_epi16(v, 1), m55));
  v = _mm_add_epi8(_mm_and_si128(v, m33), _mm_and_si128(_mm_srli_epi16(v, 2), m33));
  v = _mm_and_si128(_mm_add_epi8(v, _mm_srli_epi16(v, 4)), m0f);  // byte counts
  v = _mm_add_epi8(v, _mm_srli_epi16(v, 8));                       // byte 0 of each 16 bits: two bytes
  v = _mm_add_epi8(v, _mm_srli_epi32(v, 16));                      // byte 0 of each 32 bits: four
  return _mm_and_si128(v, _mm_set1_epi32(0x3f));
}

// Hamming distances of c against r[0..8), as eight int16 lanes.
inline __m128i Hamming8(__m128i c, const uint32_t* r) {
  const __m128i h0 = Popcount32x4(_mm_xor_si128(c, _mm_loadu_si128(reinterpret_cast<const __m128i*>(r))));
  const __m128i h1 = Popcount32x4(_mm_xor_si128(c, _mm_loadu_si128(reinterpret_cast<const __m128i*>(r + 4))));
  return _mm_packs_epi32(h0, h1);
}

inline int16_t HMin(__m128i v) {
  v = _mm_min_epi16(v, _mm_srli_si128(v, 8));
  v = _mm_min_epi16(v, _mm_srli_si128(v, 4));
  v = _mm_min_epi16(v, _mm_srli_si128(v, 2));
  return static_cast<int16_t>(_mm_extract_epi16(v, 0));
}

}  // namespace

void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum) {
  const __m128i zero = _mm_setzero_si128();
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m128i la = _mm_set1_epi8(static_cast<char>(l_add[x]));
    const __m128i ls = _mm_set1_epi8(static_cast<char>(l_sub[x]));
    const uint8_t* ra = rrev_add + (width - 1 - x);
    const uint8_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 16) {
      const __m128i da = AbsDiffU8(la, _mm_loadu_si128(reinterpret_cast<const __m128i*>(ra + k)));
      const __m128i ds = AbsDiffU8(ls, _mm_loadu_si128(reinterpret_cast<const __m128i*>(rs + k)));
      __m128i* cp = reinterpret_cast<__m128i*>(c + k);
      const __m128i c0 = _mm_loadu_si128(cp);
      const __m128i c1 = _mm_loadu_si128(cp + 1);
      const __m128i d0 = _mm_sub_epi16(_mm_unpacklo_epi8(da, zero), _mm_unpacklo_epi8(ds, zero));
      const __m128i d1 = _mm_sub_epi16(_mm_unpackhi_epi8(da, zero), _mm_unpackhi_epi8(ds, zero));
      _mm_storeu_si128(cp, _mm_add_epi16(c0, d0));
      _mm_storeu_si128(cp + 1, _mm_add_epi16(c1, d1));
    }
  }
}

void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m128i la = _mm_set1_epi32(static_cast<int>(l_add[x]));
    const __m128i ls = _mm_set1_epi32(static_cast<int>(l_sub[x]));
    const uint32_t* ra = rrev_add + (width - 1 - x);
    const uint32_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 8) {
      __m128i* cp = reinterpret_cast<__m128i*>(c + k);
      const __m128i d = _mm_sub_epi16(Hamming8(la, ra + k), Hamming8(ls, rs + k));
      _mm_storeu_si128(cp, _mm_add_epi16(_mm_loadu_si128(cp), d));
    }
  }
}

// Per lane (k mod 8) the least and the second least value (duplicates
// counted) and the index of the least. Three consecutive indices fall in three
// different lanes, so the least value outside [best-1, best+1] is, per lane,
// its least value unless that sits at an excluded index, then its second.
template <int32_t N, bool kRightBest>
inline int32_t AggregateArgMinImpl(int16_t* sums, const int16_t* add, const int16_t* sub, int16_t* rb_cost,
                                   int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  const __m128i vmax = _mm_set1_epi16(INT16_MAX);
  __m128i vmin = vmax;
  __m128i vmin2 = vmax;
  __m128i vidx = _mm_setzero_si128();
  __m128i cur = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i step = _mm_set1_epi16(8);
  #pragma GCC unroll 16
  for (int32_t k = 0; k < N; k += 8) {
    __m128i* ps = reinterpret_cast<__m128i*>(sums + k);
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(add + k));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sub + k));
    const __m128i v = _mm_add_epi16(_mm_loadu_si128(ps), _mm_sub_epi16(a, b));
    _mm_storeu_si128(ps, v);
    const __m128i lt = _mm_cmplt_epi16(v, vmin);
    vmin2 = _mm_min_epi16(vmin2, _mm_max_epi16(v, vmin));
    vmin = _mm_min_epi16(v, vmin);
    vidx = _mm_or_si128(_mm_and_si128(lt, cur), _mm_andnot_si128(lt, vidx));
    if constexpr (kRightBest) {
      __m128i* pc = reinterpret_cast<__m128i*>(rb_cost + k);
      __m128i* pk = reinterpret_cast<__m128i*>(rb_k + k);
      const __m128i c = _mm_loadu_si128(pc);
      const __m128i rl = _mm_cmplt_epi16(v, c);
      _mm_storeu_si128(pc, _mm_min_epi16(v, c));
      _mm_storeu_si128(pk, _mm_or_si128(_mm_and_si128(rl, cur), _mm_andnot_si128(rl, _mm_loadu_si128(pk))));
    }
    cur = _mm_add_epi16(cur, step);
  }
  const int16_t m = HMin(vmin);
  // Lanes holding the minimum keep their index; others get INT16_MAX.
  const __m128i is_min = _mm_cmpeq_epi16(vmin, _mm_set1_epi16(m));
  const int16_t best = HMin(_mm_or_si128(_mm_and_si128(is_min, vidx), _mm_andnot_si128(is_min, vmax)));
  // Lanes whose least value sits in [best-1, best+1] use their second least.
  const __m128i excl = _mm_and_si128(_mm_cmpgt_epi16(vidx, _mm_set1_epi16(static_cast<int16_t>(best - 2))),
                                     _mm_cmplt_epi16(vidx, _mm_set1_epi16(static_cast<int16_t>(best + 2))));
  *second_value = HMin(_mm_or_si128(_mm_and_si128(excl, vmin2), _mm_andnot_si128(excl, vmin)));
  *min_value = m;
  return best;
}

void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i keep = subtract ? _mm_set1_epi16(-1) : zero;
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m128i la = _mm_set1_epi32(static_cast<int>(l_add[x]));
    const uint32_t* ra = rrev_add + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    uint8_t* q = ring_row + static_cast<ptrdiff_t>(x - x_begin) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 8) {
      const __m128i h = Hamming8(la, ra + k);
      __m128i* qp = reinterpret_cast<__m128i*>(q + k);
      const __m128i old = _mm_and_si128(_mm_unpacklo_epi8(_mm_loadl_epi64(qp), zero), keep);
      __m128i* cp = reinterpret_cast<__m128i*>(c + k);
      _mm_storeu_si128(cp, _mm_add_epi16(_mm_loadu_si128(cp), _mm_sub_epi16(h, old)));
      _mm_storel_epi64(qp, _mm_packus_epi16(h, h));
    }
  }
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

template <int32_t N, bool kRightBest>
void AggregateRowImpl(const int16_t* colsum, int32_t radius, int32_t x_begin, int32_t x_end, int32_t width,
                      int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
  static constexpr int16_t kZero[N] = {};
  for (int32_t k = 0; k < N; ++k) sums[k] = 0;
  int16_t unused = 0;
  for (int32_t x = x_begin - radius; x < x_begin + radius; ++x) {
    (void)AggregateArgMinImpl<N, false>(sums, colsum + x * N, kZero, nullptr, nullptr, &unused, &unused);
  }
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int16_t* drop = x > x_begin ? colsum + (x - radius - 1) * N : kZero;
    const int32_t j = width - 1 - x;
    const int32_t best = AggregateArgMinImpl<N, kRightBest>(sums, colsum + (x + radius) * N, drop,
                                                            kRightBest ? rb_cost + j : nullptr,
                                                            kRightBest ? rb_k + j : nullptr, &out.c1[x], &out.c2[x]);
    out.best[x] = static_cast<int16_t>(best);
    out.cm[x] = best > 0 ? sums[best - 1] : 0;
    out.cp[x] = best < N - 1 ? sums[best + 1] : 0;
  }
}

void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
#define HPE_ROW_CASE(N)                                                                                   \
  case N:                                                                                                 \
    if (rb_cost != nullptr) {                                                                             \
      AggregateRowImpl<N, true>(colsum, radius, x_begin, x_end, width, sums, rb_cost, rb_k, out);         \
    } else {                                                                                              \
      AggregateRowImpl<N, false>(colsum, radius, x_begin, x_end, width, sums, rb_cost, rb_k, out);        \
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

// One comparison shifted in at the bottom of its byte plane: bit b = 31 - n
// lives in byte b / 8 of a code, and the eight neighbours of one byte are
// consecutive (acc = 2 acc - mask: the mask is 0 or -1). Signed compares of
// the biased bytes.
template <int32_t N>
inline void CensusBit(const uint8_t* const* rows, int32_t x, __m128i c, __m128i bias, __m128i* acc) {
  constexpr CensusNeighbour kNb = NthCensusNeighbour(N);
  constexpr int32_t kPlane = (31 - N) >> 3;
  const __m128i nb =
      _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[kNb.i] + x + kNb.j - 4)), bias);
  acc[kPlane] = _mm_sub_epi8(_mm_add_epi8(acc[kPlane], acc[kPlane]), _mm_cmpgt_epi8(c, nb));
}

// The codes of pixels x .. x + 15, the 32 comparisons unrolled at compile
// time so the four byte planes stay in registers.
template <int32_t... N>
inline void Census16(const uint8_t* const* rows, int32_t x, uint32_t* dst,
                     std::integer_sequence<int32_t, N...> /*neighbours*/) {
  const __m128i bias = _mm_set1_epi8(static_cast<char>(0x80));
  const __m128i c = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[3] + x)), bias);
  __m128i acc[4] = {_mm_setzero_si128(), _mm_setzero_si128(), _mm_setzero_si128(), _mm_setzero_si128()};
  (CensusBit<N>(rows, x, c, bias, acc), ...);
  // Transpose 4 planes of 16 bytes into 16 little-endian 32-bit codes.
  const __m128i t01l = _mm_unpacklo_epi8(acc[0], acc[1]), t01h = _mm_unpackhi_epi8(acc[0], acc[1]);
  const __m128i t23l = _mm_unpacklo_epi8(acc[2], acc[3]), t23h = _mm_unpackhi_epi8(acc[2], acc[3]);
  __m128i* out = reinterpret_cast<__m128i*>(dst + x);
  _mm_storeu_si128(out + 0, _mm_unpacklo_epi16(t01l, t23l));
  _mm_storeu_si128(out + 1, _mm_unpackhi_epi16(t01l, t23l));
  _mm_storeu_si128(out + 2, _mm_unpacklo_epi16(t01h, t23h));
  _mm_storeu_si128(out + 3, _mm_unpackhi_epi16(t01h, t23h));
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
  Steps16Overlapping(x_begin, x_end, [&](int32_t x) { Census16(rows, x, dst); });
}

namespace {

// floor(t / d) per 32-bit lane for 0 <= t and d > 0 when the quotient is
// below 2^kBits, by restoring division: top = d << (kBits - 1). Lanes with
// d <= 0 give garbage that the caller masks.
template <int kBits>
inline __m128i DivSteps(__m128i t, __m128i top) {
  const __m128i ones = _mm_set1_epi32(-1);
  __m128i q = _mm_setzero_si128();
  __m128i bit = _mm_set1_epi32(1 << (kBits - 1));
  for (int i = 0; i < kBits; ++i) {
    const __m128i ge = _mm_xor_si128(_mm_cmpgt_epi32(top, t), ones);
    t = _mm_sub_epi32(t, _mm_and_si128(ge, top));
    q = _mm_or_si128(q, _mm_and_si128(ge, bit));
    top = _mm_srli_epi32(top, 1);
    bit = _mm_srli_epi32(bit, 1);
  }
  return q;
}

// round(255 n / c2) for 0 <= n <= c2, 0 < c2 (32-bit lanes): floor((2 * 255 n + c2) / (2 c2)).
inline __m128i ConfQuotient(__m128i n, __m128i c2) {
  const __m128i a = _mm_sub_epi32(_mm_slli_epi32(n, 8), n);
  return DivSteps<8>(_mm_add_epi32(_mm_slli_epi32(a, 1), c2), _mm_slli_epi32(c2, 8));
}

// SubpixelOffset16 (subpixel.h) from diff = cm - cp and its denominator (32-bit lanes).
inline __m128i SubpixelOffset(__m128i diff, __m128i den) {
  const __m128i s = _mm_srai_epi32(diff, 31);
  const __m128i n = _mm_slli_epi32(_mm_sub_epi32(_mm_xor_si128(diff, s), s), 3);
  __m128i q = DivSteps<4>(_mm_add_epi32(_mm_slli_epi32(n, 1), den), _mm_slli_epi32(den, 4));
  q = _mm_and_si128(q, _mm_cmpgt_epi32(den, _mm_setzero_si128()));
  return _mm_sub_epi32(_mm_xor_si128(q, s), s);
}

}  // namespace

void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i one16 = _mm_set1_epi16(1);
  const __m128i thr = _mm_set1_epi16(static_cast<int16_t>(p.texture_threshold));
  const int32_t ratio = p.uniqueness_ratio;
  // madd pairs (c2 - c1, c1) with (100, -ratio): 100 (c2 - c1) - ratio c1.
  const __m128i wu = _mm_set1_epi32(static_cast<int32_t>((static_cast<uint32_t>(-ratio) << 16) | 100u));
  const __m128i base0 = _mm_set1_epi16(static_cast<int16_t>(p.min_disparity));
  const __m128i last = _mm_set1_epi16(static_cast<int16_t>(p.num_disp - 1));
  const __m128i invalid = _mm_set1_epi16(INT16_MIN);
  int32_t x = x_begin;
  for (; x + 8 <= x_end; x += 8) {
    const __m128i best = _mm_loadu_si128(reinterpret_cast<const __m128i*>(wta.best + x));
    const __m128i c1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(wta.c1 + x));
    const __m128i c2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(wta.c2 + x));
    const __m128i n = _mm_sub_epi16(c2, c1);  // 0 .. 32767
    __m128i pass = _mm_set1_epi16(-1);
    if (tex != nullptr) {
      pass = _mm_andnot_si128(_mm_cmpgt_epi16(thr, _mm_loadu_si128(reinterpret_cast<const __m128i*>(tex + x))), pass);
    }
    if (ratio > 0) {
      const __m128i lo = _mm_madd_epi16(_mm_unpacklo_epi16(n, c1), wu);
      const __m128i hi = _mm_madd_epi16(_mm_unpackhi_epi16(n, c1), wu);
      pass = _mm_and_si128(pass, _mm_packs_epi32(_mm_cmpgt_epi32(lo, zero), _mm_cmpgt_epi32(hi, zero)));
    }
    __m128i cf = one16;
    if (p.want_conf) {
      const __m128i q = _mm_packs_epi32(ConfQuotient(_mm_unpacklo_epi16(n, zero), _mm_unpacklo_epi16(c2, zero)),
                                        ConfQuotient(_mm_unpackhi_epi16(n, zero), _mm_unpackhi_epi16(c2, zero)));
      const __m128i c2_zero = _mm_cmpeq_epi16(c2, zero);
      cf = _mm_or_si128(_mm_and_si128(c2_zero, one16), _mm_andnot_si128(c2_zero, _mm_max_epi16(q, one16)));
    }
    __m128i d16 = _mm_slli_epi16(_mm_add_epi16(base0, best), 4);
    if (p.subpixel) {
      const __m128i cm = _mm_loadu_si128(reinterpret_cast<const __m128i*>(wta.cm + x));
      const __m128i cp = _mm_loadu_si128(reinterpret_cast<const __m128i*>(wta.cp + x));
      // All three are 0 .. 27342, so their sums and differences fit 32 bits.
      const __m128i diff_lo = _mm_sub_epi32(_mm_unpacklo_epi16(cm, zero), _mm_unpacklo_epi16(cp, zero));
      const __m128i diff_hi = _mm_sub_epi32(_mm_unpackhi_epi16(cm, zero), _mm_unpackhi_epi16(cp, zero));
      __m128i den_lo, den_hi;
      if (p.equiangular) {
        const __m128i top = _mm_max_epi16(cm, cp);
        den_lo = _mm_sub_epi32(_mm_unpacklo_epi16(top, zero), _mm_unpacklo_epi16(c1, zero));
        den_hi = _mm_sub_epi32(_mm_unpackhi_epi16(top, zero), _mm_unpackhi_epi16(c1, zero));
      } else {
        den_lo = _mm_sub_epi32(_mm_add_epi32(_mm_unpacklo_epi16(cm, zero), _mm_unpacklo_epi16(cp, zero)),
                               _mm_slli_epi32(_mm_unpacklo_epi16(c1, zero), 1));
        den_hi = _mm_sub_epi32(_mm_add_epi32(_mm_unpackhi_epi16(cm, zero), _mm_unpackhi_epi16(cp, zero)),
                               _mm_slli_epi32(_mm_unpackhi_epi16(c1, zero), 1));
      }
      const __m128i off = _mm_packs_epi32(SubpixelOffset(diff_lo, den_lo), SubpixelOffset(diff_hi, den_hi));
      const __m128i inner = _mm_and_si128(_mm_cmpgt_epi16(best, zero), _mm_cmpgt_epi16(last, best));
      d16 = _mm_add_epi16(d16, _mm_and_si128(inner, off));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(disp + x),
                     _mm_or_si128(_mm_and_si128(pass, d16), _mm_andnot_si128(pass, invalid)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(conf + x), _mm_packus_epi16(_mm_and_si128(pass, cf), zero));
  }
  scalar::FinishRow(wta, tex, p, x, x_end, disp, conf);
}

namespace {

// v(i) = a[i] + 2 b[i] + c[i] of the 16 columns from offset o, as two u16 halves.
inline void Vertical16(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t o, __m128i* lo, __m128i* hi) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i va = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + o));
  const __m128i vb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + o));
  const __m128i vc = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + o));
  const __m128i bl = _mm_unpacklo_epi8(vb, zero), bh = _mm_unpackhi_epi8(vb, zero);
  *lo = _mm_add_epi16(_mm_add_epi16(_mm_unpacklo_epi8(va, zero), _mm_unpacklo_epi8(vc, zero)), _mm_add_epi16(bl, bl));
  *hi = _mm_add_epi16(_mm_add_epi16(_mm_unpackhi_epi8(va, zero), _mm_unpackhi_epi8(vc, zero)), _mm_add_epi16(bh, bh));
}

inline void Smooth16(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x, uint8_t* dst) {
  __m128i l0, l1, m0, m1, r0, r1;
  Vertical16(a, b, c, x - 1, &l0, &l1);
  Vertical16(a, b, c, x, &m0, &m1);
  Vertical16(a, b, c, x + 1, &r0, &r1);
  const __m128i eight = _mm_set1_epi16(8);
  // At most 4080 + 8: the unsigned shift is exact.
  const __m128i s0 = _mm_srli_epi16(_mm_add_epi16(_mm_add_epi16(_mm_add_epi16(l0, r0), _mm_add_epi16(m0, m0)), eight), 4);
  const __m128i s1 = _mm_srli_epi16(_mm_add_epi16(_mm_add_epi16(_mm_add_epi16(l1, r1), _mm_add_epi16(m1, m1)), eight), 4);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x), _mm_packus_epi16(s0, s1));
}

}  // namespace

void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst) {
  if (x_end - x_begin < 16) {
    scalar::SmoothRow(a, b, c, x_begin, x_end, dst);
    return;
  }
  Steps16Overlapping(x_begin, x_end, [&](int32_t x) { Smooth16(a, b, c, x, dst); });
}

}  // namespace sse2

const KernelSet& Sse2Kernels() {
  static constexpr KernelSet kSet = {"sse2", sse2::ColumnUpdateSad, sse2::ColumnUpdateCensus,
                                     sse2::ColumnUpdateCensusRing,
                                     sse2::AggregateArgMin, sse2::AggregateRow,
                                     sse2::CensusRow, sse2::FinishRow, sse2::SmoothRow};
  return kSet;
}

const KernelSet& SimdKernels() {
#if defined(HPE_STEREO_HAVE_AVX2_KERNELS)
  if (Avx2Usable()) return Avx2Kernels();
#endif
  return Sse2Kernels();
}

}  // namespace hpe::stereo::kernels
#endif  // __SSE2__
