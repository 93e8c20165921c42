// Integral and squared-integral images of an 8-bit gray image (Viola-Jones,
// thesis appendix B).
//
// For an image of W x H pixels the integral images have (W + 1) x (H + 1)
// cells, row stride kIntegralStride cells (fixed: kMaxImageWidth + 1, so the
// cascade's rectangle offsets are computed once for every scale):
//   sum[y * stride + x]   = sum of pixel values       over [0, x) x [0, y)
//   sqsum[y * stride + x] = sum of squared pixel values over [0, x) x [0, y)
// Row 0 and column 0 are zero. Units: gray levels (0..255) and their squares.
// Ranges: sum <= 640 * 480 * 255 < 2^27 (uint32), sqsum < 2^35 (uint64).
// The object owns its cells (about 3.7 MB at 640x480): keep it in static
// storage, never on the stack.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::face {

inline constexpr int32_t kIntegralStride = kMaxImageWidth + 1;
inline constexpr size_t kIntegralCells =
    static_cast<size_t>(kMaxImageWidth + 1) * static_cast<size_t>(kMaxImageHeight + 1);

struct IntegralImage {
  uint32_t sum[kIntegralCells];
  uint64_t sqsum[kIntegralCells];
  int32_t width = 0;   // image width W (integral has W + 1 columns)
  int32_t height = 0;  // image height H (integral has H + 1 rows)

  static constexpr size_t kBytes = kIntegralCells * (sizeof(uint32_t) + sizeof(uint64_t));
};

// Fills *out from img (1 <= W <= kMaxImageWidth, 1 <= H <= kMaxImageHeight).
// kInvalidArgument for an invalid view, kCapacityExceeded for a too-large one.
Status ComputeIntegral(ConstGrayView img, IntegralImage* out);

namespace kernels {
// One row of both integrals: for x < w, row_sum[x + 1] = above_sum[x + 1] +
// src[0] + ... + src[x], and row_sq[x + 1] the same with the squares
// (row_sum[0] and row_sq[0] are not written). The scalar reference and a NEON
// twin, bit for bit the same (tests/face/integral_test.cpp).
using IntegralRowFn = void (*)(const uint8_t* src, int32_t w, const uint32_t* above_sum, const uint64_t* above_sq,
                               uint32_t* row_sum, uint64_t* row_sq);
namespace scalar {
void IntegralRow(const uint8_t* src, int32_t w, const uint32_t* above_sum, const uint64_t* above_sq, uint32_t* row_sum,
                 uint64_t* row_sq);
}  // namespace scalar
#if defined(__ARM_NEON) && !defined(__SSE2__)
namespace neon {
void IntegralRow(const uint8_t* src, int32_t w, const uint32_t* above_sum, const uint64_t* above_sq, uint32_t* row_sum,
                 uint64_t* row_sq);
}  // namespace neon
#endif
// The NEON twin where the build has NEON, else the scalar reference.
IntegralRowFn SimdIntegralRow();
}  // namespace kernels

// Sum of the rectangle [x, x + w) x [y, y + h) from an integral (no checks:
// the rectangle must lie inside the image).
inline uint32_t RectSum(const IntegralImage& ii, int32_t x, int32_t y, int32_t w, int32_t h) {
  const uint32_t* p = ii.sum + static_cast<ptrdiff_t>(y) * kIntegralStride + x;
  const ptrdiff_t dy = static_cast<ptrdiff_t>(h) * kIntegralStride;
  return p[0] - p[w] - p[dy] + p[dy + w];
}
inline uint64_t RectSqSum(const IntegralImage& ii, int32_t x, int32_t y, int32_t w, int32_t h) {
  const uint64_t* p = ii.sqsum + static_cast<ptrdiff_t>(y) * kIntegralStride + x;
  const ptrdiff_t dy = static_cast<ptrdiff_t>(h) * kIntegralStride;
  return p[0] - p[w] - p[dy] + p[dy + w];
}

}  // namespace hpe::face
