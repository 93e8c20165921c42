// NEON twins of the pixel kernels (pixel_kernels.h), 16 pixels a step; a row
// that is not a multiple of 16 ends with a step that overlaps the one before
// (inputs and outputs never overlap, so the pixels written twice get the same
// values). Rows shorter than a step take the scalar reference.
#include "engine/face/pixel_kernels.h"

#if defined(__ARM_NEON) && !defined(__SSE2__)
#include <arm_neon.h>

#include "engine/face/skin_model.h"

namespace hpe::face::kernels {
namespace neon {
namespace {

// floor(64 c / s) clamped to 63, for s = r + g + b >= c (eight u16 lanes),
// as the six bits of a binary search: q | bit is kept while (q | bit) s <= 64 c.
// (q | bit) s <= 63 * 765 fits in 16 bits. Lanes with s = 0 are masked by the caller.
inline uint16x8_t BinOf(uint16x8_t c64, uint16x8_t s) {
  uint16x8_t q = vdupq_n_u16(0);
  for (uint16_t bit = 32; bit != 0; bit = static_cast<uint16_t>(bit >> 1)) {
    const uint16x8_t t = vorrq_u16(q, vdupq_n_u16(bit));
    q = vbslq_u16(vcleq_u16(vmulq_u16(t, s), c64), t, q);
  }
  return q;
}

// The lookup indices g_bin * 64 + r_bin of eight pixels.
inline uint16x8_t Index8(uint8x8_t r, uint8x8_t g, uint8x8_t b) {
  const uint16x8_t s = vaddw_u8(vaddl_u8(r, g), b);
  const uint16x8_t rb = BinOf(vshll_n_u8(r, 6), s);
  const uint16x8_t gb = BinOf(vshll_n_u8(g, 6), s);
  const uint16x8_t idx = vsliq_n_u16(rb, gb, 6);           // gb << 6 | rb
  return vandq_u16(idx, vtstq_u16(s, s));                    // black (s = 0) -> bin 0
}

inline void Lookup16(const Rgb888* px, const uint8_t* lut, uint8_t* out) {
  const uint8x16x3_t v = vld3q_u8(reinterpret_cast<const uint8_t*>(px));
  uint16_t idx[16];
  vst1q_u16(idx, Index8(vget_low_u8(v.val[0]), vget_low_u8(v.val[1]), vget_low_u8(v.val[2])));
  vst1q_u16(idx + 8, Index8(vget_high_u8(v.val[0]), vget_high_u8(v.val[1]), vget_high_u8(v.val[2])));
  for (int i = 0; i < 16; ++i) out[i] = lut[idx[i]];
}

inline uint8x16_t Mask(uint8x16_t v) { return vtstq_u8(v, v); }

template <bool kMax>
inline uint8x16_t Op(uint8x16_t a, uint8x16_t b) {
  return kMax ? vorrq_u8(a, b) : vandq_u8(a, b);
}

template <bool kMax>
inline void Horizontal16(const uint8_t* in, int32_t x, uint8_t* out) {
  const uint8x16_t l = vld1q_u8(in + x - 1), c = vld1q_u8(in + x), r = vld1q_u8(in + x + 1);
  if constexpr (kMax) {
    vst1q_u8(out + x, Mask(vorrq_u8(vorrq_u8(l, c), r)));
  } else {
    vst1q_u8(out + x, vandq_u8(vandq_u8(Mask(l), Mask(c)), Mask(r)));
  }
}

// One pixel of the horizontal pass (the row's first and last).
template <bool kMax>
inline uint8_t HorizontalAt(const uint8_t* in, int32_t x, int32_t n, uint8_t border) {
  const uint8_t l = x > 0 ? (in[x - 1] ? 255 : 0) : border;
  const uint8_t c = in[x] ? 255 : 0;
  const uint8_t r = x + 1 < n ? (in[x + 1] ? 255 : 0) : border;
  return static_cast<uint8_t>(kMax ? (l | c | r) : (l & c & r));
}

template <bool kMax>
void Binary1x3(const uint8_t* in, int32_t n, uint8_t border, uint8_t* out) {
  // Pixels 1 .. n - 2 have both neighbours inside the row.
  out[0] = HorizontalAt<kMax>(in, 0, n, border);
  int32_t x = 1;
  for (; x + 16 <= n - 1; x += 16) Horizontal16<kMax>(in, x, out);
  if (x < n - 1) Horizontal16<kMax>(in, n - 1 - 16, out);
  out[n - 1] = HorizontalAt<kMax>(in, n - 1, n, border);
}

template <bool kMax>
void Binary3x1(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, uint8_t border, uint8_t* out) {
  const uint8x16_t bw = vdupq_n_u8(border);
  auto step = [&](int32_t x) {
    const uint8x16_t u = up ? vld1q_u8(up + x) : bw, d = dn ? vld1q_u8(dn + x) : bw;
    vst1q_u8(out + x, Op<kMax>(Op<kMax>(u, vld1q_u8(mid + x)), d));
  };
  int32_t x = 0;
  for (; x + 16 <= n; x += 16) step(x);
  if (x < n) step(n - 16);
}

}  // namespace

void SkinLookupRow(const Rgb888* px, int32_t n, const uint8_t* lut, uint8_t* out) {
  if (n < 16) {
    scalar::SkinLookupRow(px, n, lut, out);
    return;
  }
  int32_t x = 0;
  for (; x + 16 <= n; x += 16) Lookup16(px + x, lut, out + x);
  if (x < n) Lookup16(px + n - 16, lut, out + n - 16);
}

void ThresholdRow(const uint8_t* in, int32_t n, uint8_t threshold, uint8_t* out) {
  if (n < 16) {
    scalar::ThresholdRow(in, n, threshold, out);
    return;
  }
  const uint8x16_t t = vdupq_n_u8(threshold);
  int32_t x = 0;
  for (; x + 16 <= n; x += 16) vst1q_u8(out + x, vcgeq_u8(vld1q_u8(in + x), t));
  if (x < n) vst1q_u8(out + n - 16, vcgeq_u8(vld1q_u8(in + n - 16), t));
}

void Binary1x3Row(const uint8_t* in, int32_t n, bool dilate, uint8_t border, uint8_t* out) {
  if (n < 18) {
    scalar::Binary1x3Row(in, n, dilate, border, out);
  } else if (dilate) {
    Binary1x3<true>(in, n, border, out);
  } else {
    Binary1x3<false>(in, n, border, out);
  }
}

void Binary3x1Row(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, bool dilate, uint8_t border,
                  uint8_t* out) {
  if (n < 16) {
    scalar::Binary3x1Row(up, mid, dn, n, dilate, border, out);
  } else if (dilate) {
    Binary3x1<true>(up, mid, dn, n, border, out);
  } else {
    Binary3x1<false>(up, mid, dn, n, border, out);
  }
}

void OrMaskRow(const uint8_t* in, int32_t n, uint8_t* out) {
  if (n < 16) {
    scalar::OrMaskRow(in, n, out);
    return;
  }
  int32_t x = 0;
  for (; x + 16 <= n; x += 16) vst1q_u8(out + x, vorrq_u8(Mask(vld1q_u8(in + x)), vld1q_u8(out + x)));
  // The overlapping last step reads out after the step before wrote it:
  // OR with a mask is idempotent, so the pixels done twice stay the same.
  if (x < n) vst1q_u8(out + n - 16, vorrq_u8(Mask(vld1q_u8(in + n - 16)), vld1q_u8(out + n - 16)));
}

}  // namespace neon

namespace {
constexpr PixelKernels kNeon{"neon", neon::SkinLookupRow, neon::ThresholdRow, neon::Binary1x3Row, neon::Binary3x1Row,
                             neon::OrMaskRow};
}  // namespace

const PixelKernels& SimdPixelKernels() { return kNeon; }

}  // namespace hpe::face::kernels

#endif
