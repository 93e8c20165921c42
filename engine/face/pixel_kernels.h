// Row kernels of the skin and mask stages (the skin-colour lookup, the
// threshold and the binary 3x3 passes of the closing), as a scalar reference
// and a NEON twin with the same results, bit for bit
// (tests/face/pixel_kernels_test.cpp). Masks are bytes, 0 = background, any
// other value = foreground; every output mask is 0/255. Inputs and outputs of
// one call must not overlap. n is the row length in pixels, 0..kMaxImageWidth.
#pragma once

#include <cstdint>

#include "engine/core/image_view.h"

namespace hpe::face::kernels {

// out[x] = lut[SkinBin(px[x].r, px[x].g, px[x].b)] for x < n; lut has
// kSkinLutSize (4096) entries.
using SkinLookupRowFn = void (*)(const Rgb888* px, int32_t n, const uint8_t* lut, uint8_t* out);
// out[x] = in[x] >= threshold ? 255 : 0.
using ThresholdRowFn = void (*)(const uint8_t* in, int32_t n, uint8_t threshold, uint8_t* out);
// One row of the horizontal 1x3 pass: out[x] = op(m(x - 1), m(x), m(x + 1)) with
// m(i) = in[i] != 0 ? 255 : 0 inside the row and `border` (0 or 255) outside;
// op is max (OR) when dilate, else min (AND).
using Binary1x3RowFn = void (*)(const uint8_t* in, int32_t n, bool dilate, uint8_t border, uint8_t* out);
// One row of the vertical 3x1 pass over 0/255 rows: out[x] = op(up[x], mid[x],
// dn[x]); a null up or dn is a row of `border`.
using Binary3x1RowFn = void (*)(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, bool dilate,
                                uint8_t border, uint8_t* out);
// out[x] |= in[x] != 0 ? 255 : 0 (out is 0/255).
using OrMaskRowFn = void (*)(const uint8_t* in, int32_t n, uint8_t* out);

struct PixelKernels {
  const char* name;  // "scalar", "neon"
  SkinLookupRowFn skin_lookup_row;
  ThresholdRowFn threshold_row;
  Binary1x3RowFn binary_1x3_row;
  Binary3x1RowFn binary_3x1_row;
  OrMaskRowFn or_mask_row;
};

const PixelKernels& ScalarPixelKernels();
// The NEON twins where the build has NEON, the scalar reference elsewhere
// (on x86 the scalar byte loops are already word-parallel or table-bound).
const PixelKernels& SimdPixelKernels();

namespace scalar {
void SkinLookupRow(const Rgb888* px, int32_t n, const uint8_t* lut, uint8_t* out);
void ThresholdRow(const uint8_t* in, int32_t n, uint8_t threshold, uint8_t* out);
void Binary1x3Row(const uint8_t* in, int32_t n, bool dilate, uint8_t border, uint8_t* out);
void Binary3x1Row(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, bool dilate, uint8_t border,
                  uint8_t* out);
void OrMaskRow(const uint8_t* in, int32_t n, uint8_t* out);
}  // namespace scalar

#if defined(__ARM_NEON) && !defined(__SSE2__)
namespace neon {
void SkinLookupRow(const Rgb888* px, int32_t n, const uint8_t* lut, uint8_t* out);
void ThresholdRow(const uint8_t* in, int32_t n, uint8_t threshold, uint8_t* out);
void Binary1x3Row(const uint8_t* in, int32_t n, bool dilate, uint8_t border, uint8_t* out);
void Binary3x1Row(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, bool dilate, uint8_t border,
                  uint8_t* out);
void OrMaskRow(const uint8_t* in, int32_t n, uint8_t* out);
}  // namespace neon
#endif

}  // namespace hpe::face::kernels
