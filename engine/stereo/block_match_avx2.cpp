// AVX2 twins of the block-matching kernels (block_match_kernels.h): the SSE2
// kernels' algorithms on 256-bit registers, bit for bit the scalar results
// (tests/stereo/block_match_kernels_test.cpp). Compiled into every x86-64
// build with a per-function target; SimdKernels() picks them when the CPU
// and the OS support AVX2 (engine/core/cpu_features.h).
#include "engine/stereo/block_match_kernels.h"

#if defined(HPE_STEREO_HAVE_AVX2_KERNELS)
#include <immintrin.h>

#include <utility>

#define HPE_AVX2 __attribute__((target("avx2")))

namespace hpe::stereo::kernels {
namespace avx2 {

namespace {

HPE_AVX2 inline __m256i AbsDiffU8(__m256i a, __m256i b) {
  return _mm256_or_si256(_mm256_subs_epu8(a, b), _mm256_subs_epu8(b, a));
}

HPE_AVX2 inline __m128i AbsDiffU8(__m128i a, __m128i b) { return _mm_or_si128(_mm_subs_epu8(a, b), _mm_subs_epu8(b, a)); }

// Bit counts of each byte (a nibble table looked up twice).
HPE_AVX2 inline __m256i PopcountBytes(__m256i v) {
  const __m256i table = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2, 1, 2, 2, 3, 1, 2,
                                         2, 3, 2, 3, 3, 4);
  const __m256i low4 = _mm256_set1_epi8(0x0f);
  return _mm256_add_epi8(_mm256_shuffle_epi8(table, _mm256_and_si256(v, low4)),
                         _mm256_shuffle_epi8(table, _mm256_and_si256(_mm256_srli_epi16(v, 4), low4)));
}

// Hamming distances of c against r[0..16), as sixteen int16 lanes in the
// order of r: the byte counts summed per 32-bit code (two multiply-adds by
// ones), packed, and the 64-bit quarters put back in order (the pack
// interleaves the two sources per 128-bit half).
HPE_AVX2 inline __m256i Hamming16(__m256i c, const uint32_t* r) {
  const __m256i ones8 = _mm256_set1_epi8(1);
  const __m256i ones16 = _mm256_set1_epi16(1);
  const __m256i x0 = _mm256_xor_si256(c, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r)));
  const __m256i x1 = _mm256_xor_si256(c, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r + 8)));
  const __m256i h0 = _mm256_madd_epi16(_mm256_maddubs_epi16(PopcountBytes(x0), ones8), ones16);
  const __m256i h1 = _mm256_madd_epi16(_mm256_maddubs_epi16(PopcountBytes(x1), ones8), ones16);
  return _mm256_permute4x64_epi64(_mm256_packs_epi32(h0, h1), 0xD8);  // quarters 0, 2, 1, 3
}

HPE_AVX2 inline int16_t HMin(__m256i v) {
  __m128i m = _mm_min_epi16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  m = _mm_min_epi16(m, _mm_srli_si128(m, 8));
  m = _mm_min_epi16(m, _mm_srli_si128(m, 4));
  m = _mm_min_epi16(m, _mm_srli_si128(m, 2));
  return static_cast<int16_t>(_mm_extract_epi16(m, 0));
}

HPE_AVX2 inline __m256i Select(__m256i mask, __m256i if_set, __m256i otherwise) {
  return _mm256_or_si256(_mm256_and_si256(mask, if_set), _mm256_andnot_si256(mask, otherwise));
}

}  // namespace

HPE_AVX2 void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                              const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                              int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m256i la = _mm256_set1_epi8(static_cast<char>(l_add[x]));
    const __m256i ls = _mm256_set1_epi8(static_cast<char>(l_sub[x]));
    const uint8_t* ra = rrev_add + (width - 1 - x);
    const uint8_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    int32_t k = 0;
    for (; k + 32 <= num_disp; k += 32) {
      const __m256i da = AbsDiffU8(la, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ra + k)));
      const __m256i ds = AbsDiffU8(ls, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rs + k)));
      const __m256i d0 = _mm256_sub_epi16(_mm256_cvtepu8_epi16(_mm256_castsi256_si128(da)),
                                          _mm256_cvtepu8_epi16(_mm256_castsi256_si128(ds)));
      const __m256i d1 = _mm256_sub_epi16(_mm256_cvtepu8_epi16(_mm256_extracti128_si256(da, 1)),
                                          _mm256_cvtepu8_epi16(_mm256_extracti128_si256(ds, 1)));
      __m256i* cp = reinterpret_cast<__m256i*>(c + k);
      _mm256_storeu_si256(cp, _mm256_add_epi16(_mm256_loadu_si256(cp), d0));
      _mm256_storeu_si256(cp + 1, _mm256_add_epi16(_mm256_loadu_si256(cp + 1), d1));
    }
    if (k < num_disp) {  // num_disp is a multiple of 16: one block of 16 left
      const __m128i da =
          AbsDiffU8(_mm256_castsi256_si128(la), _mm_loadu_si128(reinterpret_cast<const __m128i*>(ra + k)));
      const __m128i ds =
          AbsDiffU8(_mm256_castsi256_si128(ls), _mm_loadu_si128(reinterpret_cast<const __m128i*>(rs + k)));
      __m256i* cp = reinterpret_cast<__m256i*>(c + k);
      _mm256_storeu_si256(cp, _mm256_add_epi16(_mm256_loadu_si256(cp), _mm256_sub_epi16(_mm256_cvtepu8_epi16(da),
                                                                                         _mm256_cvtepu8_epi16(ds))));
    }
  }
}

HPE_AVX2 void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                                 const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                                 int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m256i la = _mm256_set1_epi32(static_cast<int>(l_add[x]));
    const __m256i ls = _mm256_set1_epi32(static_cast<int>(l_sub[x]));
    const uint32_t* ra = rrev_add + (width - 1 - x);
    const uint32_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 16) {
      const __m256i d = _mm256_sub_epi16(Hamming16(la, ra + k), Hamming16(ls, rs + k));
      __m256i* cp = reinterpret_cast<__m256i*>(c + k);
      _mm256_storeu_si256(cp, _mm256_add_epi16(_mm256_loadu_si256(cp), d));
    }
  }
}

HPE_AVX2 void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row,
                                     bool subtract, int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp,
                                     int16_t* colsum) {
  const __m256i keep = subtract ? _mm256_set1_epi16(-1) : _mm256_setzero_si256();
  for (int32_t x = x_begin; x < x_end; ++x) {
    const __m256i la = _mm256_set1_epi32(static_cast<int>(l_add[x]));
    const uint32_t* ra = rrev_add + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    uint8_t* q = ring_row + static_cast<ptrdiff_t>(x - x_begin) * num_disp;
    for (int32_t k = 0; k < num_disp; k += 16) {
      const __m256i h = Hamming16(la, ra + k);
      __m128i* qp = reinterpret_cast<__m128i*>(q + k);
      const __m256i old = _mm256_and_si256(_mm256_cvtepu8_epi16(_mm_loadu_si128(qp)), keep);
      __m256i* cp = reinterpret_cast<__m256i*>(c + k);
      _mm256_storeu_si256(cp, _mm256_add_epi16(_mm256_loadu_si256(cp), _mm256_sub_epi16(h, old)));
      _mm_storeu_si128(qp, _mm_packus_epi16(_mm256_castsi256_si128(h), _mm256_extracti128_si256(h, 1)));
    }
  }
}

namespace {

// As the SSE2 kernel with sixteen lanes (k mod 16): three consecutive
// indices still fall in three different lanes.
template <int32_t N, bool kRightBest>
HPE_AVX2 inline int32_t AggregateArgMinImpl(int16_t* sums, const int16_t* add, const int16_t* sub, int16_t* rb_cost,
                                            int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  const __m256i vmax = _mm256_set1_epi16(INT16_MAX);
  __m256i vmin = vmax;
  __m256i vmin2 = vmax;
  __m256i vidx = _mm256_setzero_si256();
  __m256i cur = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m256i step = _mm256_set1_epi16(16);
#pragma GCC unroll 8
  for (int32_t k = 0; k < N; k += 16) {
    __m256i* ps = reinterpret_cast<__m256i*>(sums + k);
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(add + k));
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(sub + k));
    const __m256i v = _mm256_add_epi16(_mm256_loadu_si256(ps), _mm256_sub_epi16(a, b));
    _mm256_storeu_si256(ps, v);
    const __m256i lt = _mm256_cmpgt_epi16(vmin, v);
    vmin2 = _mm256_min_epi16(vmin2, _mm256_max_epi16(v, vmin));
    vmin = _mm256_min_epi16(v, vmin);
    vidx = Select(lt, cur, vidx);
    if constexpr (kRightBest) {
      __m256i* pc = reinterpret_cast<__m256i*>(rb_cost + k);
      __m256i* pk = reinterpret_cast<__m256i*>(rb_k + k);
      const __m256i c = _mm256_loadu_si256(pc);
      const __m256i rl = _mm256_cmpgt_epi16(c, v);
      _mm256_storeu_si256(pc, _mm256_min_epi16(v, c));
      _mm256_storeu_si256(pk, Select(rl, cur, _mm256_loadu_si256(pk)));
    }
    cur = _mm256_add_epi16(cur, step);
  }
  const int16_t m = HMin(vmin);
  const __m256i is_min = _mm256_cmpeq_epi16(vmin, _mm256_set1_epi16(m));
  const int16_t best = HMin(Select(is_min, vidx, vmax));
  const __m256i excl = _mm256_and_si256(_mm256_cmpgt_epi16(vidx, _mm256_set1_epi16(static_cast<int16_t>(best - 2))),
                                        _mm256_cmpgt_epi16(_mm256_set1_epi16(static_cast<int16_t>(best + 2)), vidx));
  *second_value = HMin(Select(excl, vmin2, vmin));
  *min_value = m;
  return best;
}

}  // namespace

HPE_AVX2 int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                                 int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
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

namespace {

// The sliding window sums stay in registers along the row (no load and
// store of sums per pixel), and the first minimum comes from one reduction
// of 32-bit keys cost << 16 | index (costs are 0..32767, indices 0..127):
// the least key is the least cost at its smallest index.
template <int32_t N, bool kRightBest>
HPE_AVX2 void AggregateRowImpl(const int16_t* colsum, int32_t radius, int32_t x_begin, int32_t x_end, int32_t width,
                               int16_t* rb_cost, int16_t* rb_k, const RowWta& out) {
  constexpr int32_t kV = N / 16;
  static constexpr int16_t kZero[N] = {};
  alignas(32) int16_t row[N];
  __m256i s[kV];
#pragma GCC unroll 8
  for (int32_t v = 0; v < kV; ++v) s[v] = _mm256_setzero_si256();
  for (int32_t x = x_begin - radius; x < x_begin + radius; ++x) {
#pragma GCC unroll 8
    for (int32_t v = 0; v < kV; ++v) {
      s[v] = _mm256_add_epi16(s[v], _mm256_loadu_si256(reinterpret_cast<const __m256i*>(colsum + x * N + 16 * v)));
    }
  }
  const __m256i vmax = _mm256_set1_epi16(INT16_MAX);
  const __m256i iota = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int16_t* add = colsum + (x + radius) * N;
    const int16_t* drop = x > x_begin ? colsum + (x - radius - 1) * N : kZero;
    const int32_t j = width - 1 - x;
    __m256i vmin = vmax;
    __m256i vmin2 = vmax;
    __m256i vidx = _mm256_setzero_si256();
#pragma GCC unroll 8
    for (int32_t v = 0; v < kV; ++v) {
      const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(add + 16 * v));
      const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(drop + 16 * v));
      s[v] = _mm256_add_epi16(s[v], _mm256_sub_epi16(a, b));
      const __m256i cur = _mm256_add_epi16(iota, _mm256_set1_epi16(static_cast<int16_t>(16 * v)));
      const __m256i lt = _mm256_cmpgt_epi16(vmin, s[v]);
      vmin2 = _mm256_min_epi16(vmin2, _mm256_max_epi16(s[v], vmin));
      vmin = _mm256_min_epi16(s[v], vmin);
      vidx = _mm256_blendv_epi8(vidx, cur, lt);
      if constexpr (kRightBest) {
        __m256i* pc = reinterpret_cast<__m256i*>(rb_cost + j + 16 * v);
        __m256i* pk = reinterpret_cast<__m256i*>(rb_k + j + 16 * v);
        const __m256i c = _mm256_loadu_si256(pc);
        const __m256i rl = _mm256_cmpgt_epi16(c, s[v]);
        _mm256_storeu_si256(pc, _mm256_min_epi16(s[v], c));
        _mm256_storeu_si256(pk, Select(rl, cur, _mm256_loadu_si256(pk)));
      }
      _mm256_store_si256(reinterpret_cast<__m256i*>(row + 16 * v), s[v]);
    }
    __m256i key = _mm256_min_epi32(_mm256_unpacklo_epi16(vidx, vmin), _mm256_unpackhi_epi16(vidx, vmin));
    __m128i k = _mm_min_epi32(_mm256_castsi256_si128(key), _mm256_extracti128_si256(key, 1));
    k = _mm_min_epi32(k, _mm_shuffle_epi32(k, 0x4e));
    k = _mm_min_epi32(k, _mm_shuffle_epi32(k, 0xb1));
    const int32_t least = _mm_cvtsi128_si32(k);
    const int32_t best = least & 0xffff;
    const __m256i excl = _mm256_and_si256(_mm256_cmpgt_epi16(vidx, _mm256_set1_epi16(static_cast<int16_t>(best - 2))),
                                          _mm256_cmpgt_epi16(_mm256_set1_epi16(static_cast<int16_t>(best + 2)), vidx));
    out.c1[x] = static_cast<int16_t>(least >> 16);
    out.c2[x] = HMin(Select(excl, vmin2, vmin));
    out.best[x] = static_cast<int16_t>(best);
    out.cm[x] = best > 0 ? row[best - 1] : 0;
    out.cp[x] = best < N - 1 ? row[best + 1] : 0;
  }
}

}  // namespace

HPE_AVX2 void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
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

// As the SSE2 twin's CensusBit, 32 pixels a step.
template <int32_t N>
HPE_AVX2 inline void CensusBit32(const uint8_t* const* rows, int32_t x, __m256i c, __m256i bias, __m256i* acc) {
  constexpr CensusNeighbour kNb = NthCensusNeighbour(N);
  constexpr int32_t kPlane = (31 - N) >> 3;
  const __m256i nb =
      _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(rows[kNb.i] + x + kNb.j - 4)), bias);
  acc[kPlane] = _mm256_sub_epi8(_mm256_add_epi8(acc[kPlane], acc[kPlane]), _mm256_cmpgt_epi8(c, nb));
}

template <int32_t... N>
HPE_AVX2 inline void CensusPlanes32(const uint8_t* const* rows, int32_t x, __m256i c, __m256i bias, __m256i* acc,
                                    std::integer_sequence<int32_t, N...> /*neighbours*/) {
  (CensusBit32<N>(rows, x, c, bias, acc), ...);
}

}  // namespace

HPE_AVX2 void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst) {
  const __m256i bias = _mm256_set1_epi8(static_cast<char>(0x80));
  int32_t x = x_begin;
  for (; x + 32 <= x_end; x += 32) {
    const __m256i c = _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(rows[3] + x)), bias);
    // The 32 comparisons unrolled at compile time: the byte planes stay in registers.
    __m256i acc[4] = {_mm256_setzero_si256(), _mm256_setzero_si256(), _mm256_setzero_si256(),
                      _mm256_setzero_si256()};
    CensusPlanes32(rows, x, c, bias, acc, std::make_integer_sequence<int32_t, 32>{});
    // The SSE2 transpose in each 128-bit half: the low half gives the codes
    // of pixels x .. x + 15, the high half those of x + 16 .. x + 31.
    const __m256i t01l = _mm256_unpacklo_epi8(acc[0], acc[1]), t01h = _mm256_unpackhi_epi8(acc[0], acc[1]);
    const __m256i t23l = _mm256_unpacklo_epi8(acc[2], acc[3]), t23h = _mm256_unpackhi_epi8(acc[2], acc[3]);
    const __m256i codes[4] = {_mm256_unpacklo_epi16(t01l, t23l), _mm256_unpackhi_epi16(t01l, t23l),
                              _mm256_unpacklo_epi16(t01h, t23h), _mm256_unpackhi_epi16(t01h, t23h)};
    __m128i* lo = reinterpret_cast<__m128i*>(dst + x);
    __m128i* hi = reinterpret_cast<__m128i*>(dst + x + 16);
    for (int r = 0; r < 4; ++r) {
      _mm_storeu_si128(lo + r, _mm256_castsi256_si128(codes[r]));
      _mm_storeu_si128(hi + r, _mm256_extracti128_si256(codes[r], 1));
    }
  }
  // The rest: SSE2 (with its own overlapping last group), which is exact.
  if (x < x_end) sse2::CensusRow(rows, x_end - x >= 16 || x_end - x_begin < 16 ? x : x_end - 16, x_end, dst);
}

}  // namespace avx2

const KernelSet& Avx2Kernels() {
  static constexpr KernelSet kSet = {"avx2", avx2::ColumnUpdateSad, avx2::ColumnUpdateCensus,
                                     avx2::ColumnUpdateCensusRing, avx2::AggregateArgMin,
                                     avx2::AggregateRow, avx2::CensusRow, sse2::FinishRow, sse2::SmoothRow};
  return kSet;
}

}  // namespace hpe::stereo::kernels
#endif  // HPE_STEREO_HAVE_AVX2_KERNELS
