// AVX2 twin of the network kernel (mlp_kernels.h): bit for bit the scalar
// result. Compiled for every x86-64 build with a per-function target, chosen at
// run time by SimdMlpKernels() when the CPU and the OS support AVX2.
#include "engine/pose/mlp_kernels.h"

#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
#include <cpuid.h>
#include <immintrin.h>

namespace hpe::pose::kernels {

bool Avx2Usable() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid(1, &a, &b, &c, &d) == 0) return false;
  const bool osxsave = (c & (1u << 27)) != 0, avx = (c & (1u << 28)) != 0;
  if (!osxsave || !avx) return false;
  unsigned xlo = 0, xhi = 0;
  __asm__ volatile("xgetbv" : "=a"(xlo), "=d"(xhi) : "c"(0));
  (void)xhi;
  if ((xlo & 6u) != 6u) return false;  // XMM and YMM state saved by the OS
  if (__get_cpuid_count(7, 0, &a, &b, &c, &d) == 0) return false;
  return (b & (1u << 5)) != 0;
}

namespace avx2 {

__attribute__((target("avx2"))) void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows,
                                             int32_t* out) {
  // x zero-extended to int16 in the order the in-lane unpacks of the weights
  // produce: per 32 inputs [0..7, 16..23] then [8..15, 24..31].
  alignas(32) int16_t x16[1536 + 32];
  const int32_t n32 = n & ~31;
  const __m256i zero = _mm256_setzero_si256();
  __m256i xsum = zero;
  for (int32_t i = 0; i < n32; i += 32) {
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i));
    _mm256_store_si256(reinterpret_cast<__m256i*>(x16 + i), _mm256_unpacklo_epi8(v, zero));
    _mm256_store_si256(reinterpret_cast<__m256i*>(x16 + i + 16), _mm256_unpackhi_epi8(v, zero));
    xsum = _mm256_add_epi64(xsum, _mm256_sad_epu8(v, zero));
  }
  alignas(32) int64_t xs[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(xs), xsum);
  const int32_t offset = 128 * static_cast<int32_t>(xs[0] + xs[1] + xs[2] + xs[3]);
  const __m256i flip = _mm256_set1_epi8(static_cast<char>(0x80));
  for (int32_t j = 0; j < rows; ++j) {
    const int8_t* row = w + static_cast<int64_t>(j) * n;
    __m256i acc0 = zero, acc1 = zero;
    for (int32_t i = 0; i < n32; i += 32) {
      const __m256i wu = _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + i)), flip);
      const __m256i xa = _mm256_load_si256(reinterpret_cast<const __m256i*>(x16 + i));
      const __m256i xb = _mm256_load_si256(reinterpret_cast<const __m256i*>(x16 + i + 16));
      acc0 = _mm256_add_epi32(acc0, _mm256_madd_epi16(_mm256_unpacklo_epi8(wu, zero), xa));
      acc1 = _mm256_add_epi32(acc1, _mm256_madd_epi16(_mm256_unpackhi_epi8(wu, zero), xb));
    }
    const __m256i acc = _mm256_add_epi32(acc0, acc1);
    __m128i s = _mm_add_epi32(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(1, 0, 3, 2)));
    s = _mm_add_epi32(s, _mm_shuffle_epi32(s, _MM_SHUFFLE(2, 3, 0, 1)));
    int32_t sum = _mm_cvtsi128_si32(s) - offset;
    for (int32_t i = n32; i < n; ++i) sum += static_cast<int32_t>(row[i]) * x[i];
    out[j] = sum;
  }
}

}  // namespace avx2
}  // namespace hpe::pose::kernels
#endif
