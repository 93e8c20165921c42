// The scalar reference of the network kernel (mlp_kernels.h), and the kernel
// sets.
#include "engine/pose/mlp_kernels.h"

namespace hpe::pose::kernels {

namespace scalar {

void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out) {
  for (int32_t j = 0; j < rows; ++j) {
    const int8_t* row = w + static_cast<int64_t>(j) * n;
    int32_t acc = 0;
    for (int32_t i = 0; i < n; ++i) acc += static_cast<int32_t>(row[i]) * x[i];
    out[j] = acc;
  }
}

}  // namespace scalar

namespace {
constexpr MlpKernelSet kScalar{"scalar", scalar::DotRows};
#if defined(__SSE2__)
constexpr MlpKernelSet kSimd{"sse2", sse2::DotRows};
#elif defined(__ARM_NEON)
constexpr MlpKernelSet kSimd{"neon", neon::DotRows};
#else
constexpr MlpKernelSet kSimd{"scalar", scalar::DotRows};
#endif
#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
constexpr MlpKernelSet kAvx2{"avx2", avx2::DotRows};
#endif
}  // namespace

const MlpKernelSet& ScalarMlpKernels() { return kScalar; }
const MlpKernelSet& Sse2OrNeonMlpKernels() { return kSimd; }
const MlpKernelSet& SimdMlpKernels() {
#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
  if (Avx2Usable()) return kAvx2;
#endif
  return kSimd;
}

}  // namespace hpe::pose::kernels
