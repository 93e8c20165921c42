// The network's hot kernel as a scalar reference and SIMD twins of the same
// name and signature (namespaces scalar, sse2, avx2, neon). Every twin gives
// exactly the scalar result: the sums are exact int32 arithmetic (no
// saturation can occur within the documented ranges), so any order agrees.
//
// SIMD tricks. SSE2 and NEON: w ^ 0x80 turns an int8 weight w into the
// unsigned byte w + 128, so a row's sum is sum (w + 128) x - 128 sum x with
// both factors unsigned bytes: a zero-extending unpack (SSE2) or vmull_u8
// (NEON) replaces the sign extension, and sum x is computed once per call.
// AVX2: x = 2 (x >> 1) + (x & 1), so vpmaddubsw (u8 x s8 pairs) cannot
// saturate (see mlp_kernels_avx2.cpp).
#pragma once

#include <cstdint>

#include "engine/core/cpu_features.h"

namespace hpe::pose::kernels {

// out[j] = sum_{i < n} w[j * n + i] * x[i] for j < rows.
// n in [1, 1536], rows >= 1; no alignment needed.
using DotRowsFn = void (*)(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out);

struct MlpKernelSet {
  const char* name;  // "scalar", "sse2", "avx2", "neon"
  DotRowsFn dot_rows;
};

namespace scalar {
void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out);
}

#if defined(__SSE2__)
namespace sse2 {
void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out);
}
#endif

#if defined(HPE_HAVE_AVX2_DISPATCH)
#define HPE_POSE_HAVE_AVX2_KERNEL 1
namespace avx2 {
// Needs a CPU with AVX2 and an OS that saves YMM state (Avx2Usable()).
void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out);
}
using ::hpe::Avx2Usable;  // engine/core/cpu_features.h
#endif

#if defined(__ARM_NEON) && !defined(__SSE2__)
namespace neon {
void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out);
}
#endif

// The scalar reference.
const MlpKernelSet& ScalarMlpKernels();
// The SSE2 twin on x86-64, NEON on aarch64 / armhf, else scalar.
const MlpKernelSet& Sse2OrNeonMlpKernels();
// The fastest twin this CPU runs (AVX2 where usable, else as above). Asks the
// CPU each call: callers keep the reference (PoseEstimator does at Init).
const MlpKernelSet& SimdMlpKernels();

}  // namespace hpe::pose::kernels
