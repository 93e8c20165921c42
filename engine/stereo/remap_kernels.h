// Row kernels of the integer bilinear remap (rectify.h), as a scalar
// reference and SIMD twins (SSE2 on x86-64, NEON on aarch64/armhf) with the
// same signature and the same bytes out (tests/stereo/rectify_test.cpp).
// RemapBilinear checks its arguments once and runs one of these per row.
#pragma once

#include <cstdint>

namespace hpe::stereo::remap {

// dst[x] for x in [0, n): the bilinear sample (rectify.h's rule) of the
// src_w x src_h image at src (row y at src + y * stride bytes) at the table
// entry entries[4x .. 4x + 3] (little-endian int16 source x, then y, Q11.5;
// any alignment). Needs src_w, src_h >= 1.
using RemapRowFn = void (*)(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h,
                            const uint8_t* entries, int32_t n, uint8_t* dst);

namespace scalar {
void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst);
}  // namespace scalar

#if defined(__SSE2__)
namespace sse2 {
// Needs src_w >= 2 and 0 < stride <= 32767 (RemapBilinear uses the scalar
// row otherwise).
void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst);
}  // namespace sse2
#endif

#if defined(__ARM_NEON) && !defined(__SSE2__)
namespace neon {
// Needs src_w >= 2 and 0 < stride <= 32767 (RemapBilinear uses the scalar
// row otherwise).
void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst);
}  // namespace neon
#endif

// The scalar reference, and the build's SIMD row (the scalar one when the
// target has no SIMD twin). SimdRowApplies says whether the SIMD row may be
// used for a source of this width and stride.
RemapRowFn ScalarRemapRow();
RemapRowFn SimdRemapRow();
const char* SimdRemapName();
constexpr bool SimdRowApplies(int32_t src_w, int32_t stride) { return src_w >= 2 && stride > 0 && stride <= 32767; }

}  // namespace hpe::stereo::remap
