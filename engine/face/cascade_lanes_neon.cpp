// NEON twin of the scalar window evaluation, four windows at a time
// (cascade_lanes.h). ARMv7 NEON has no 64-bit compare: lhs < rhs is the sign
// of lhs - rhs, exact since both lie within +-2^62.
#include "engine/face/cascade_lanes.h"

#if defined(HPE_FACE_HAVE_NEON_LANES)
#include <arm_neon.h>

namespace hpe::face::lanes {
namespace {

template <int32_t kStep>
inline uint32x4_t Load(const uint32_t* p) {
  if constexpr (kStep == 1) {
    return vld1q_u32(p);
  } else {
    return vld2q_u32(p).val[0];  // the even cells: windows 2 apart
  }
}

template <int32_t kStep>
inline int32x4_t RectSum(const uint32_t* ps, const int32_t* ofs) {
  const uint32x4_t s = vaddq_u32(vsubq_u32(vsubq_u32(Load<kStep>(ps + ofs[0]), Load<kStep>(ps + ofs[1])),
                                           Load<kStep>(ps + ofs[2])),
                                 Load<kStep>(ps + ofs[3]));
  return vreinterpretq_s32_u32(s);
}

inline uint32x2_t Less64(int64x2_t a, int64x2_t b) {
  return vmovn_u64(vreinterpretq_u64_s64(vshrq_n_s64(vsubq_s64(a, b), 63)));
}

inline bool Any(uint32x4_t m) {
  const uint32x2_t h = vorr_u32(vget_low_u32(m), vget_high_u32(m));
  return (vget_lane_u32(h, 0) | vget_lane_u32(h, 1)) != 0;
}

template <int32_t kStep>
void Eval(const View& v, const uint32_t* ps, const uint64_t* pq, int32_t* r) {
  int32_t nfq_lanes[4];
  uint32_t live_lanes[4];
  for (int32_t i = 0; i < 4; ++i) {
    const int64_t n = NormFactor(v, ps + i * kStep, pq + i * kStep);
    r[i] = n < 0 ? -1 : 1;
    nfq_lanes[i] = n < 0 ? 0 : static_cast<int32_t>(n);
    live_lanes[i] = n < 0 ? 0u : ~0u;
  }
  uint32x4_t live = vld1q_u32(live_lanes);
  if (!Any(live)) return;
  const int32x4_t nfq = vld1q_s32(nfq_lanes);
  const int32x2_t nfq_lo = vget_low_s32(nfq), nfq_hi = vget_high_s32(nfq);
  const int64x2_t shift = vdupq_n_s64(v.shift);
  const Node* node = v.nodes;
  for (int32_t si = 0; si < v.stage_count; ++si) {
    const CascadeStage& stage = v.stages[si];
    int32x4_t sum = vdupq_n_s32(0);
    for (int32_t t = 0; t < stage.tree_count; ++t, ++node) {
      const Node& n = *node;
      int32x4_t f = vmulq_n_s32(RectSum<kStep>(ps, n.ofs[0]), n.weight[0]);
      f = vmlaq_n_s32(f, RectSum<kStep>(ps, n.ofs[1]), n.weight[1]);
      if (n.rect_count > 2) f = vmlaq_n_s32(f, RectSum<kStep>(ps, n.ofs[2]), n.weight[2]);
      const int32x2_t thr = vdup_n_s32(n.threshold);
      const uint32x4_t left =
          vcombine_u32(Less64(vshlq_s64(vmovl_s32(vget_low_s32(f)), shift), vmull_s32(thr, nfq_lo)),
                       Less64(vshlq_s64(vmovl_s32(vget_high_s32(f)), shift), vmull_s32(thr, nfq_hi)));
      sum = vaddq_s32(sum, vbslq_s32(left, vdupq_n_s32(n.leaf_left), vdupq_n_s32(n.leaf_right)));
    }
    const uint32x4_t fail = vandq_u32(live, vcltq_s32(sum, vdupq_n_s32(stage.threshold)));
    if (si == 0) {
      uint32_t f[4];
      vst1q_u32(f, fail);
      for (int32_t i = 0; i < 4; ++i) {
        if (f[i] != 0) r[i] = 0;
      }
      SkipAfterStageZero(r, 4, live_lanes);
      live = vandq_u32(vbicq_u32(live, fail), vld1q_u32(live_lanes));
      if (!Any(live)) return;
    } else if (Any(fail)) {
      uint32_t f[4];
      vst1q_u32(f, fail);
      for (int32_t i = 0; i < 4; ++i) {
        if (f[i] != 0) r[i] = -1;
      }
      live = vbicq_u32(live, fail);
      if (!Any(live)) return;
    }
  }
}

void EvalNeon(const View& v, const uint32_t* ps, const uint64_t* pq, int32_t step, int32_t* r) {
  if (step == 1) {
    Eval<1>(v, ps, pq, r);
  } else {
    Eval<2>(v, ps, pq, r);
  }
}

}  // namespace

const Kernel& NeonKernel() {
  static constexpr Kernel k{"neon", 4, EvalNeon};
  return k;
}

}  // namespace hpe::face::lanes
#endif  // HPE_FACE_HAVE_NEON_LANES
