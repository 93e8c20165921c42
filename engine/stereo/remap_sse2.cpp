// SSE2 twin of the remap row (remap_kernels.h): 8 pixels a step. The table
// entries are decoded, tested and weighted in vectors; the source pixels are
// gathered in scalar code, two horizontal neighbours per 16-bit load. Same
// bytes as scalar::RemapRow.
#include "engine/stereo/remap_kernels.h"

#if defined(__SSE2__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#include <emmintrin.h>

#include <cstddef>

#include "engine/stereo/rectify.h"

namespace hpe::stereo::remap {
namespace sse2 {

namespace {

inline int32_t Load2(const uint8_t* p) { return p[0] | (p[1] << 8); }

}  // namespace

void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst) {
  const __m128i frac_mask = _mm_set1_epi16(kRemapOne - 1);
  const __m128i full = _mm_set1_epi16(kRemapOne);
  const __m128i max_sx = _mm_set1_epi16(static_cast<int16_t>((src_w - 1) * kRemapOne));
  const __m128i max_sy = _mm_set1_epi16(static_cast<int16_t>((src_h - 1) * kRemapOne));
  const __m128i last_x = _mm_set1_epi16(static_cast<int16_t>(src_w - 1));
  const __m128i last_y = _mm_set1_epi16(static_cast<int16_t>(src_h - 1));
  const __m128i minus1 = _mm_set1_epi16(-1);
  const __m128i v_stride = _mm_set1_epi16(static_cast<int16_t>(stride));
  const __m128i madd_xy = _mm_set1_epi32(1 | (stride << 16));  // (x, y) pairs -> x + y * stride
  const __m128i low8 = _mm_set1_epi16(0xff);
  const __m128i half = _mm_set1_epi32(1 << (2 * kRemapFracBits - 1));
  int32_t x = 0;
  for (; x + 8 <= n; x += 8) {
    const uint8_t* e = entries + kRemapEntryBytes * static_cast<size_t>(x);
    const __m128i e0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e));
    const __m128i e1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(e + 16));
    // Entries are (sx, sy) int16 pairs: sx in the low half of each 32-bit lane.
    const __m128i sx = _mm_packs_epi32(_mm_srai_epi32(_mm_slli_epi32(e0, 16), 16),
                                       _mm_srai_epi32(_mm_slli_epi32(e1, 16), 16));
    const __m128i sy = _mm_packs_epi32(_mm_srai_epi32(e0, 16), _mm_srai_epi32(e1, 16));
    // Inside <=> 0 <= sx <= max_sx and 0 <= sy <= max_sy (all below 32768).
    const __m128i inside = _mm_and_si128(
        _mm_andnot_si128(_mm_cmpgt_epi16(sx, max_sx), _mm_cmpgt_epi16(sx, minus1)),
        _mm_andnot_si128(_mm_cmpgt_epi16(sy, max_sy), _mm_cmpgt_epi16(sy, minus1)));
    const __m128i x0 = _mm_srai_epi16(sx, kRemapFracBits);
    const __m128i y0 = _mm_srai_epi16(sy, kRemapFracBits);
    const __m128i fx = _mm_and_si128(sx, frac_mask);
    const __m128i fy = _mm_and_si128(sy, frac_mask);
    // has_right: x0 < w - 1. Otherwise fx = 0 (inside) and the pair is read one
    // pixel to the left with the weight on its right half, which is x0.
    const __m128i has_right = _mm_cmplt_epi16(x0, last_x);
    const __m128i wx1 = _mm_or_si128(_mm_and_si128(has_right, fx), _mm_andnot_si128(has_right, full));
    const __m128i wx0 = _mm_sub_epi16(full, wx1);
    const __m128i wy0 = _mm_sub_epi16(full, fy);
    // Pair start column (x0 or x0 - 1) and the next row's offset, 0 outside.
    const __m128i px = _mm_and_si128(inside, _mm_add_epi16(x0, _mm_andnot_si128(has_right, minus1)));
    const __m128i py = _mm_and_si128(inside, y0);
    const __m128i dy = _mm_and_si128(_mm_and_si128(inside, _mm_cmplt_epi16(y0, last_y)), v_stride);
    alignas(16) int32_t base[8];
    alignas(16) int16_t down[8];
    _mm_store_si128(reinterpret_cast<__m128i*>(base), _mm_madd_epi16(_mm_unpacklo_epi16(px, py), madd_xy));
    _mm_store_si128(reinterpret_cast<__m128i*>(base + 4), _mm_madd_epi16(_mm_unpackhi_epi16(px, py), madd_xy));
    _mm_store_si128(reinterpret_cast<__m128i*>(down), dy);
    // Outside lanes read src[0], src[1] (w >= 2) and are zeroed below.
    __m128i top = _mm_setzero_si128(), bottom = _mm_setzero_si128();
#define HPE_REMAP_GATHER(i)                                                    \
  {                                                                            \
    const uint8_t* p = src + base[i];                                          \
    top = _mm_insert_epi16(top, Load2(p), i);                                  \
    bottom = _mm_insert_epi16(bottom, Load2(p + down[i]), i);                  \
  }
    HPE_REMAP_GATHER(0)
    HPE_REMAP_GATHER(1)
    HPE_REMAP_GATHER(2)
    HPE_REMAP_GATHER(3)
    HPE_REMAP_GATHER(4)
    HPE_REMAP_GATHER(5)
    HPE_REMAP_GATHER(6)
    HPE_REMAP_GATHER(7)
#undef HPE_REMAP_GATHER
    // Horizontal: left * wx0 + right * wx1 <= 255 * 32, exact in int16.
    const __m128i t = _mm_add_epi16(_mm_mullo_epi16(_mm_and_si128(top, low8), wx0),
                                    _mm_mullo_epi16(_mm_srli_epi16(top, 8), wx1));
    const __m128i b = _mm_add_epi16(_mm_mullo_epi16(_mm_and_si128(bottom, low8), wx0),
                                    _mm_mullo_epi16(_mm_srli_epi16(bottom, 8), wx1));
    // Vertical: t * (32 - fy) + b * fy <= 255 * 1024, in int32; then + 512 >> 10.
    const __m128i wy_lo = _mm_unpacklo_epi16(wy0, fy), wy_hi = _mm_unpackhi_epi16(wy0, fy);
    const __m128i v_lo = _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(t, b), wy_lo), half),
                                        2 * kRemapFracBits);
    const __m128i v_hi = _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(t, b), wy_hi), half),
                                        2 * kRemapFracBits);
    const __m128i v = _mm_and_si128(_mm_packs_epi32(v_lo, v_hi), inside);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + x), _mm_packus_epi16(v, v));
  }
  if (x < n) scalar::RemapRow(src, stride, src_w, src_h, entries + kRemapEntryBytes * static_cast<size_t>(x), n - x,
                              dst + x);
}

}  // namespace sse2
}  // namespace hpe::stereo::remap
#endif
