// NEON twin of the integral row (integral_image.h): 8 pixels a step, the
// prefix sums inside the step by shifted adds (u16 for the values, u32 for the
// squares, which reach 8 * 255^2), the running sums carried as vectors.
#include "engine/face/integral_image.h"

#if defined(__ARM_NEON) && !defined(__SSE2__)
#include <arm_neon.h>

namespace hpe::face::kernels {
namespace neon {

void IntegralRow(const uint8_t* src, int32_t w, const uint32_t* above_sum, const uint64_t* above_sq, uint32_t* row_sum,
                 uint64_t* row_sq) {
  uint32x4_t rs = vdupq_n_u32(0);
  uint64x2_t rq = vdupq_n_u64(0);
  const uint16x8_t z16 = vdupq_n_u16(0);
  const uint32x4_t z32 = vdupq_n_u32(0);
  int32_t x = 0;
  for (; x + 8 <= w; x += 8) {
    const uint8x8_t v = vld1_u8(src + x);
    uint16x8_t p = vmovl_u8(v);
    p = vaddq_u16(p, vextq_u16(z16, p, 7));
    p = vaddq_u16(p, vextq_u16(z16, p, 6));
    p = vaddq_u16(p, vextq_u16(z16, p, 4));  // p[i] = v[0] + ... + v[i] <= 2040
    const uint32x4_t s0 = vaddw_u16(rs, vget_low_u16(p));
    const uint32x4_t s1 = vaddw_u16(rs, vget_high_u16(p));
    rs = vdupq_lane_u32(vget_high_u32(s1), 1);
    vst1q_u32(row_sum + x + 1, vaddq_u32(vld1q_u32(above_sum + x + 1), s0));
    vst1q_u32(row_sum + x + 5, vaddq_u32(vld1q_u32(above_sum + x + 5), s1));

    const uint16x8_t sq = vmull_u8(v, v);
    uint32x4_t q0 = vmovl_u16(vget_low_u16(sq)), q1 = vmovl_u16(vget_high_u16(sq));
    q0 = vaddq_u32(q0, vextq_u32(z32, q0, 3));
    q0 = vaddq_u32(q0, vextq_u32(z32, q0, 2));
    q1 = vaddq_u32(q1, vextq_u32(z32, q1, 3));
    q1 = vaddq_u32(q1, vextq_u32(z32, q1, 2));
    q1 = vaddq_u32(q1, vdupq_lane_u32(vget_high_u32(q0), 1));  // q1[i] = sq[0] + ... + sq[4 + i]
    const uint64x2_t t0 = vaddw_u32(rq, vget_low_u32(q0)), t1 = vaddw_u32(rq, vget_high_u32(q0));
    const uint64x2_t t2 = vaddw_u32(rq, vget_low_u32(q1)), t3 = vaddw_u32(rq, vget_high_u32(q1));
    rq = vdupq_lane_u64(vget_high_u64(t3), 0);
    vst1q_u64(row_sq + x + 1, vaddq_u64(vld1q_u64(above_sq + x + 1), t0));
    vst1q_u64(row_sq + x + 3, vaddq_u64(vld1q_u64(above_sq + x + 3), t1));
    vst1q_u64(row_sq + x + 5, vaddq_u64(vld1q_u64(above_sq + x + 5), t2));
    vst1q_u64(row_sq + x + 7, vaddq_u64(vld1q_u64(above_sq + x + 7), t3));
  }
  if (x == w) return;
  // The rest one pixel at a time, the running sums through memory (a lane
  // read can become a VFP register move on armv7, which the engine rules refuse).
  uint32_t s;
  uint64_t q;
  vst1q_lane_u32(&s, rs, 0);
  vst1q_lane_u64(&q, rq, 0);
  for (; x < w; ++x) {
    const uint32_t v = src[x];
    s += v;
    q += v * v;
    row_sum[x + 1] = above_sum[x + 1] + s;
    row_sq[x + 1] = above_sq[x + 1] + q;
  }
}

}  // namespace neon

IntegralRowFn SimdIntegralRow() { return neon::IntegralRow; }

}  // namespace hpe::face::kernels

#endif
