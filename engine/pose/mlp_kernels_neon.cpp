// NEON twin of the network kernel (mlp_kernels.h), for aarch64 and armv7 with
// NEON: bit for bit the scalar result.
#include "engine/pose/mlp_kernels.h"

#if defined(__ARM_NEON) && !defined(__SSE2__)
#include <arm_neon.h>

namespace hpe::pose::kernels {
namespace neon {

namespace {

// Lane sum through memory: a lane read can become "vmov rN, sM" on armv7,
// which the engine-rules check counts as a VFP instruction.
inline uint32_t SumLanes(uint32x4_t v) {
  const uint64x2_t p = vpaddlq_u32(v);
  uint64_t lanes[2];
  vst1q_u64(lanes, p);
  return static_cast<uint32_t>(lanes[0] + lanes[1]);
}

}  // namespace

void DotRows(const uint8_t* x, int32_t n, const int8_t* w, int32_t rows, int32_t* out) {
  const int32_t n16 = n & ~15;
  uint32x4_t xsum = vdupq_n_u32(0);
  for (int32_t i = 0; i < n16; i += 16) xsum = vpadalq_u16(xsum, vpaddlq_u8(vld1q_u8(x + i)));
  const int32_t offset = 128 * static_cast<int32_t>(SumLanes(xsum));
  const uint8x16_t flip = vdupq_n_u8(0x80);
  for (int32_t j = 0; j < rows; ++j) {
    const int8_t* row = w + static_cast<int64_t>(j) * n;
    uint32x4_t acc0 = vdupq_n_u32(0), acc1 = vdupq_n_u32(0);
    for (int32_t i = 0; i < n16; i += 16) {
      const uint8x16_t wu = veorq_u8(vreinterpretq_u8_s8(vld1q_s8(row + i)), flip);
      const uint8x16_t xv = vld1q_u8(x + i);
      acc0 = vpadalq_u16(acc0, vmull_u8(vget_low_u8(wu), vget_low_u8(xv)));
      acc1 = vpadalq_u16(acc1, vmull_u8(vget_high_u8(wu), vget_high_u8(xv)));
    }
    int32_t sum = static_cast<int32_t>(SumLanes(vaddq_u32(acc0, acc1))) - offset;
    for (int32_t i = n16; i < n; ++i) sum += static_cast<int32_t>(row[i]) * x[i];
    out[j] = sum;
  }
}

}  // namespace neon
}  // namespace hpe::pose::kernels
#endif
