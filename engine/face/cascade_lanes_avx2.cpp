// AVX2 twin of the scalar window evaluation, eight windows at a time
// (cascade_lanes.h). Compiled into every x86-64 build with a per-function
// target; chosen when hpe::Avx2Usable().
#include "engine/face/cascade_lanes.h"

#if defined(HPE_FACE_HAVE_AVX2_LANES)
#include <immintrin.h>

#define HPE_AVX2 __attribute__((target("avx2")))

namespace hpe::face::lanes {
namespace {

template <int32_t kStep>
HPE_AVX2 inline __m256i Load(const uint32_t* p) {
  const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  if constexpr (kStep == 1) {
    return a;
  } else {
    // The even cells of p[0..16): [a0 a2 b0 b2 | a4 a6 b4 b6], then the
    // 64-bit pairs in order.
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 8));
    const __m256 e = _mm256_shuffle_ps(_mm256_castsi256_ps(a), _mm256_castsi256_ps(b), 0x88);
    return _mm256_permute4x64_epi64(_mm256_castps_si256(e), 0xD8);
  }
}

template <int32_t kStep>
HPE_AVX2 inline __m256i RectSum(const uint32_t* ps, const int32_t* ofs) {
  return _mm256_add_epi32(
      _mm256_sub_epi32(_mm256_sub_epi32(Load<kStep>(ps + ofs[0]), Load<kStep>(ps + ofs[1])), Load<kStep>(ps + ofs[2])),
      Load<kStep>(ps + ofs[3]));
}

template <int32_t kStep>
HPE_AVX2 void Eval(const View& v, const uint32_t* ps, const uint64_t* pq, int32_t* r) {
  alignas(32) int64_t nfq_lanes[8];
  alignas(32) int64_t live_lanes[8];
  for (int32_t i = 0; i < 8; ++i) {
    const int64_t n = NormFactor(v, ps + i * kStep, pq + i * kStep);
    r[i] = n < 0 ? -1 : 1;
    nfq_lanes[i] = n < 0 ? 0 : n;
    live_lanes[i] = n < 0 ? 0 : -1;
  }
  // Two halves of four 64-bit lanes: windows 0-3 and 4-7.
  __m256i live[2] = {_mm256_load_si256(reinterpret_cast<const __m256i*>(live_lanes)),
                     _mm256_load_si256(reinterpret_cast<const __m256i*>(live_lanes + 4))};
  if (_mm256_testz_si256(_mm256_or_si256(live[0], live[1]), _mm256_or_si256(live[0], live[1]))) return;
  const __m256i nfq[2] = {_mm256_load_si256(reinterpret_cast<const __m256i*>(nfq_lanes)),
                          _mm256_load_si256(reinterpret_cast<const __m256i*>(nfq_lanes + 4))};
  const __m128i shift = _mm_cvtsi32_si128(v.shift);
  const Node* node = v.nodes;
  for (int32_t si = 0; si < v.stage_count; ++si) {
    const CascadeStage& stage = v.stages[si];
    __m256i sum[2] = {_mm256_setzero_si256(), _mm256_setzero_si256()};
    for (int32_t t = 0; t < stage.tree_count; ++t, ++node) {
      const Node& n = *node;
      __m256i f = _mm256_mullo_epi32(RectSum<kStep>(ps, n.ofs[0]), _mm256_set1_epi32(n.weight[0]));
      f = _mm256_add_epi32(f, _mm256_mullo_epi32(RectSum<kStep>(ps, n.ofs[1]), _mm256_set1_epi32(n.weight[1])));
      if (n.rect_count > 2) {
        f = _mm256_add_epi32(f, _mm256_mullo_epi32(RectSum<kStep>(ps, n.ofs[2]), _mm256_set1_epi32(n.weight[2])));
      }
      const __m256i thr = _mm256_set1_epi64x(n.threshold);
      const __m256i leaf_l = _mm256_set1_epi64x(n.leaf_left), leaf_r = _mm256_set1_epi64x(n.leaf_right);
      const __m256i lhs[2] = {_mm256_sll_epi64(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(f)), shift),
                              _mm256_sll_epi64(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(f, 1)), shift)};
      for (int h = 0; h < 2; ++h) {
        // nfq < 2^31 sits in the low half of its lane: vpmuldq is exact.
        const __m256i left = _mm256_cmpgt_epi64(_mm256_mul_epi32(nfq[h], thr), lhs[h]);
        sum[h] = _mm256_add_epi64(sum[h], _mm256_blendv_epi8(leaf_r, leaf_l, left));
      }
    }
    const __m256i st = _mm256_set1_epi64x(stage.threshold);
    for (int h = 0; h < 2; ++h) {
      const __m256i fail = _mm256_and_si256(live[h], _mm256_cmpgt_epi64(st, sum[h]));
      const int bits = _mm256_movemask_pd(_mm256_castsi256_pd(fail));
      if (bits != 0) {
        for (int i = 0; i < 4; ++i) {
          if ((bits >> i) & 1) r[4 * h + i] = si == 0 ? 0 : -1;
        }
        live[h] = _mm256_andnot_si256(fail, live[h]);
      }
    }
    if (si == 0) {
      uint32_t keep[8];
      SkipAfterStageZero(r, 8, keep);
      for (int i = 0; i < 8; ++i) live_lanes[i] = keep[i] != 0 ? -1 : 0;
      live[0] = _mm256_and_si256(live[0], _mm256_load_si256(reinterpret_cast<const __m256i*>(live_lanes)));
      live[1] = _mm256_and_si256(live[1], _mm256_load_si256(reinterpret_cast<const __m256i*>(live_lanes + 4)));
    }
    if (_mm256_testz_si256(_mm256_or_si256(live[0], live[1]), _mm256_or_si256(live[0], live[1]))) return;
  }
}

HPE_AVX2 void EvalAvx2(const View& v, const uint32_t* ps, const uint64_t* pq, int32_t step, int32_t* r) {
  if (step == 1) {
    Eval<1>(v, ps, pq, r);
  } else {
    Eval<2>(v, ps, pq, r);
  }
}

}  // namespace

const Kernel& Avx2Kernel() {
  static constexpr Kernel k{"avx2", 8, EvalAvx2};
  return k;
}

}  // namespace hpe::face::lanes
#endif  // HPE_FACE_HAVE_AVX2_LANES
