// SSE2 twin of the network kernel (mlp_kernels.h): bit for bit the scalar result.
#include "engine/pose/mlp_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>

namespace hpe::pose::kernels {
namespace sse2 {

void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out) {
  // x zero-extended to int16 once; sum x for the +128 offset of the weights.
  alignas(16) int16_t x16[1536 + 16];
  const int32_t n16 = n & ~15;
  const __m128i zero = _mm_setzero_si128();
  __m128i xsum = zero;
  for (int32_t i = 0; i < n16; i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(x + i));
    _mm_store_si128(reinterpret_cast<__m128i*>(x16 + i), _mm_unpacklo_epi8(v, zero));
    _mm_store_si128(reinterpret_cast<__m128i*>(x16 + i + 8), _mm_unpackhi_epi8(v, zero));
    xsum = _mm_add_epi64(xsum, _mm_sad_epu8(v, zero));
  }
  alignas(16) int64_t xs[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(xs), xsum);
  const int32_t offset = 128 * static_cast<int32_t>(xs[0] + xs[1]);
  const __m128i flip = _mm_set1_epi8(static_cast<char>(0x80));
  for (int32_t j = 0; j < rows; ++j) {
    const int8_t* row = w + static_cast<int64_t>(j) * n;
    __m128i acc0 = zero, acc1 = zero;
    for (int32_t i = 0; i < n16; i += 16) {
      const __m128i wu = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i)), flip);
      const __m128i xa = _mm_load_si128(reinterpret_cast<const __m128i*>(x16 + i));
      const __m128i xb = _mm_load_si128(reinterpret_cast<const __m128i*>(x16 + i + 8));
      acc0 = _mm_add_epi32(acc0, _mm_madd_epi16(_mm_unpacklo_epi8(wu, zero), xa));
      acc1 = _mm_add_epi32(acc1, _mm_madd_epi16(_mm_unpackhi_epi8(wu, zero), xb));
    }
    __m128i acc = _mm_add_epi32(acc0, acc1);
    acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(1, 0, 3, 2)));
    acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(2, 3, 0, 1)));
    int32_t sum = _mm_cvtsi128_si32(acc) - offset;
    for (int32_t i = n16; i < n; ++i) sum += static_cast<int32_t>(row[i]) * x[i];
    out[j] = sum;
  }
}

}  // namespace sse2
}  // namespace hpe::pose::kernels
#endif
