// NEON twin of the remap row (remap_kernels.h), for aarch64 and armv7 with
// NEON: 8 pixels a step, decoded, tested and weighted in vectors, the source
// pixels gathered in scalar code (two horizontal neighbours per 16-bit load).
// Same bytes as scalar::RemapRow.
#include "engine/stereo/remap_kernels.h"

#if defined(__ARM_NEON) && !defined(__SSE2__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#include <arm_neon.h>

#include <cstddef>

#include "engine/stereo/rectify.h"

namespace hpe::stereo::remap {
namespace neon {

namespace {

inline uint16_t Load2(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

}  // namespace

void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst) {
  const int16x8_t max_sx = vdupq_n_s16(static_cast<int16_t>((src_w - 1) * kRemapOne));
  const int16x8_t max_sy = vdupq_n_s16(static_cast<int16_t>((src_h - 1) * kRemapOne));
  const int16x8_t last_x = vdupq_n_s16(static_cast<int16_t>(src_w - 1));
  const int16x8_t last_y = vdupq_n_s16(static_cast<int16_t>(src_h - 1));
  const int16x8_t zero = vdupq_n_s16(0);
  const uint16x8_t full = vdupq_n_u16(kRemapOne);
  const uint16x8_t frac_mask = vdupq_n_u16(kRemapOne - 1);
  const uint16x8_t low8 = vdupq_n_u16(0xff);
  const int32x4_t v_stride = vdupq_n_s32(stride);
  int32_t x = 0;
  for (; x + 8 <= n; x += 8) {
    const uint8_t* e = entries + kRemapEntryBytes * static_cast<size_t>(x);
    // Entries are (sx, sy) little-endian int16 pairs: unzip even / odd halves.
    const uint16x8x2_t xy = vuzpq_u16(vreinterpretq_u16_u8(vld1q_u8(e)), vreinterpretq_u16_u8(vld1q_u8(e + 16)));
    const int16x8_t sx = vreinterpretq_s16_u16(xy.val[0]);
    const int16x8_t sy = vreinterpretq_s16_u16(xy.val[1]);
    const uint16x8_t inside = vandq_u16(vandq_u16(vcgeq_s16(sx, zero), vcleq_s16(sx, max_sx)),
                                        vandq_u16(vcgeq_s16(sy, zero), vcleq_s16(sy, max_sy)));
    const int16x8_t x0 = vshrq_n_s16(sx, kRemapFracBits);
    const int16x8_t y0 = vshrq_n_s16(sy, kRemapFracBits);
    const uint16x8_t fx = vandq_u16(vreinterpretq_u16_s16(sx), frac_mask);
    const uint16x8_t fy = vandq_u16(vreinterpretq_u16_s16(sy), frac_mask);
    // has_right: x0 < w - 1. Otherwise fx = 0 (inside) and the pair is read one
    // pixel to the left with the weight on its right half, which is x0.
    const uint16x8_t has_right = vcltq_s16(x0, last_x);
    const uint16x8_t wx1 = vbslq_u16(has_right, fx, full);
    const uint16x8_t wx0 = vsubq_u16(full, wx1);
    const uint16x8_t wy0 = vsubq_u16(full, fy);
    // Pair start column (x0 or x0 - 1) and row, 0 outside; the next row's offset.
    const int16x8_t px = vreinterpretq_s16_u16(
        vandq_u16(inside, vreinterpretq_u16_s16(vaddq_s16(x0, vreinterpretq_s16_u16(vmvnq_u16(has_right))))));
    const int16x8_t py = vreinterpretq_s16_u16(vandq_u16(inside, vreinterpretq_u16_s16(y0)));
    const uint16x8_t has_down = vandq_u16(inside, vcltq_s16(y0, last_y));
    int32_t base[8];
    int32_t down[8];
    vst1q_s32(base, vmlaq_s32(vmovl_s16(vget_low_s16(px)), vmovl_s16(vget_low_s16(py)), v_stride));
    vst1q_s32(base + 4, vmlaq_s32(vmovl_s16(vget_high_s16(px)), vmovl_s16(vget_high_s16(py)), v_stride));
    const int16x8_t down_mask = vreinterpretq_s16_u16(has_down);  // 0 or -1, widened with its sign
    vst1q_s32(down, vandq_s32(vmovl_s16(vget_low_s16(down_mask)), v_stride));
    vst1q_s32(down + 4, vandq_s32(vmovl_s16(vget_high_s16(down_mask)), v_stride));
    // Outside lanes read src[0], src[1] (w >= 2) and are zeroed below.
    uint16_t top_px[8], bottom_px[8];
    for (int i = 0; i < 8; ++i) {
      const uint8_t* p = src + base[i];
      top_px[i] = Load2(p);
      bottom_px[i] = Load2(p + down[i]);
    }
    const uint16x8_t top = vld1q_u16(top_px);
    const uint16x8_t bottom = vld1q_u16(bottom_px);
    // Horizontal: left * wx0 + right * wx1 <= 255 * 32, exact in uint16.
    const uint16x8_t t = vmlaq_u16(vmulq_u16(vandq_u16(top, low8), wx0), vshrq_n_u16(top, 8), wx1);
    const uint16x8_t b = vmlaq_u16(vmulq_u16(vandq_u16(bottom, low8), wx0), vshrq_n_u16(bottom, 8), wx1);
    // Vertical: t * (32 - fy) + b * fy <= 255 * 1024, in uint32; (v + 512) >> 10.
    const uint32x4_t v_lo = vmlal_u16(vmull_u16(vget_low_u16(t), vget_low_u16(wy0)), vget_low_u16(b), vget_low_u16(fy));
    const uint32x4_t v_hi =
        vmlal_u16(vmull_u16(vget_high_u16(t), vget_high_u16(wy0)), vget_high_u16(b), vget_high_u16(fy));
    const uint16x8_t v = vcombine_u16(vrshrn_n_u32(v_lo, 2 * kRemapFracBits), vrshrn_n_u32(v_hi, 2 * kRemapFracBits));
    vst1_u8(dst + x, vmovn_u16(vandq_u16(v, inside)));
  }
  if (x < n) scalar::RemapRow(src, stride, src_w, src_h, entries + kRemapEntryBytes * static_cast<size_t>(x), n - x,
                              dst + x);
}

}  // namespace neon
}  // namespace hpe::stereo::remap
#endif
