// AVX2 twin of the network kernel (mlp_kernels.h): bit for bit the scalar
// result. Compiled for every x86-64 build with a per-function target, chosen at
// run time by SimdMlpKernels() when the CPU and the OS support AVX2.
#include "engine/pose/mlp_kernels.h"

#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
#include <immintrin.h>

namespace hpe::pose::kernels {

namespace avx2 {

// Exact without sign-extending the weights: with x = 2 xh + xl (xh = x >> 1 in
// 0..127, xl = x & 1), vpmaddubsw (unsigned x signed bytes, pairs summed to
// int16 with saturation) never saturates: |xh_a w_a + xh_b w_b| <= 2 * 127 *
// 128 = 32512 and |xl_a w_a + xl_b w_b| <= 256. The xh sums are widened to
// int32 (times 2) by vpmaddwd each step; the xl sums stay int16 (at most 48
// steps of 256 for n <= 1536) and are widened once per row.
__attribute__((target("avx2"))) void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows,
                                             int32_t* out) {
  alignas(32) uint8_t xh[1536 + 32];
  alignas(32) uint8_t xl[1536 + 32];
  const int32_t n32 = n & ~31;
  const __m256i one8 = _mm256_set1_epi8(1);
  for (int32_t i = 0; i < n32; i += 32) {
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i));
    _mm256_store_si256(reinterpret_cast<__m256i*>(xh + i), _mm256_and_si256(_mm256_srli_epi16(v, 1),
                                                                            _mm256_set1_epi8(0x7f)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(xl + i), _mm256_and_si256(v, one8));
  }
  const __m256i two16 = _mm256_set1_epi16(2), one16 = _mm256_set1_epi16(1);
  for (int32_t j = 0; j < rows; ++j) {
    const int8_t* row = w + static_cast<int64_t>(j) * n;
    __m256i acc_h = _mm256_setzero_si256(), acc_l = _mm256_setzero_si256();
    for (int32_t i = 0; i < n32; i += 32) {
      const __m256i wv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + i));
      const __m256i a = _mm256_maddubs_epi16(_mm256_load_si256(reinterpret_cast<const __m256i*>(xh + i)), wv);
      const __m256i b = _mm256_maddubs_epi16(_mm256_load_si256(reinterpret_cast<const __m256i*>(xl + i)), wv);
      acc_h = _mm256_add_epi32(acc_h, _mm256_madd_epi16(a, two16));
      acc_l = _mm256_add_epi16(acc_l, b);
    }
    const __m256i acc = _mm256_add_epi32(acc_h, _mm256_madd_epi16(acc_l, one16));
    __m128i s = _mm_add_epi32(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(1, 0, 3, 2)));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(2, 3, 0, 1)));
    int32_t sum = _mm_cvtsi128_si32(s);
    for (int32_t i = n32; i < n; ++i) sum += static_cast<int32_t>(row[i]) * x[i];
    out[j] = sum;
  }
}

}  // namespace avx2
}  // namespace hpe::pose::kernels
#endif
