// The stump cascade evaluated on several windows at once: SIMD twins of
// FaceDetector's scalar window evaluation (the reference), bit for bit the
// same verdicts (tests/face/detect_test.cpp).
//
// One call evaluates the windows whose top-left integral cells are ps + i *
// step (i = 0 .. lanes - 1, step 1 or 2) of one row; r[i] is 1 when window i
// passes every stage, 0 when stage 0 rejects it, -1 when a later stage or the
// flat-window gate does, and kSkipped for a window the scan skips: the one
// after a window that stage 0 rejected, counting from lane 0 (which is not
// skipped), as FaceDetector::Detect walks them. Lanes run the stages together
// until none is left; a skipped lane stops after stage 0.
//
// Valid for stump cascades (every tree one node) whose floor(nf * 2^12)
// stays below 2^31 (inner window area * 255 * 2^12 < 2^31, windows up to about
// 47 x 47): the products threshold * nfq are then signed 32 x 32 bit, and
// ParseCascade's bound |F| * 2^shift < 2^62 keeps every comparison exact.
#pragma once

#include <cstdint>

#include "engine/core/cpu_features.h"
#include "engine/face/cascade.h"

namespace hpe::face::lanes {

// A node compiled to integral-image offsets (FaceDetector's own table).
struct Node {
  int32_t ofs[kMaxCascadeRects][4];  // corner offsets in integral cells
  int32_t weight[kMaxCascadeRects];
  int32_t threshold;
  int32_t leaf_left, leaf_right;  // stumps: the two leaf values
  int16_t left, right;
  int32_t rect_count;
};

struct View {
  const Node* nodes = nullptr;  // stage by stage, one node per tree
  const CascadeStage* stages = nullptr;
  int32_t stage_count = 0;
  int32_t norm_ofs[4] = {};
  uint64_t norm_area = 0;
  int32_t shift = 0;  // node_frac_bits + kNfFracBits
};

inline constexpr int32_t kSkipped = -2;

// After stage 0 (r[i] in {1, 0, -1}): marks the lanes the scan skips
// kSkipped and sets keep[i] to 0 for them, ~0 for the others.
inline void SkipAfterStageZero(int32_t* r, int32_t lanes, uint32_t* keep) {
  bool skip = false;
  for (int32_t i = 0; i < lanes; ++i) {
    keep[i] = skip ? 0u : ~0u;
    if (skip) {
      r[i] = kSkipped;
      skip = false;
    } else {
      skip = r[i] == 0;
    }
  }
}

using EvalFn = void (*)(const View& v, const uint32_t* ps, const uint64_t* pq, int32_t step, int32_t* r);

struct Kernel {
  const char* name;  // "avx2", "neon"
  int32_t lanes;
  EvalFn eval;
};

#if defined(__ARM_NEON) && !defined(__SSE2__)
#define HPE_FACE_HAVE_NEON_LANES 1
const Kernel& NeonKernel();
#endif
#if defined(HPE_HAVE_AVX2_DISPATCH)
#define HPE_FACE_HAVE_AVX2_LANES 1
// Needs hpe::Avx2Usable().
const Kernel& Avx2Kernel();
#endif

// The fastest lane kernel this CPU runs for the view's cascade, or nullptr
// (the scalar path): a cascade with trees, or a window too large.
const Kernel* SimdKernelFor(const Cascade& c, uint64_t norm_area);

// The per-window normalisation of the scalar path: floor(nf * 2^12), or -1
// for a flat window (nf <= 10 * area).
int64_t NormFactor(const View& v, const uint32_t* ps, const uint64_t* pq);

}  // namespace hpe::face::lanes
