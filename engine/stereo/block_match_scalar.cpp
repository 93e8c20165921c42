// Scalar reference of the block-matching kernels (block_match_kernels.h).
#include "engine/stereo/block_match_kernels.h"

namespace hpe::stereo::kernels {
namespace scalar {

namespace {
inline int32_t AbsDiff(uint8_t a, uint8_t b) { return a > b ? a - b : b - a; }
}  // namespace

void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint8_t la = l_add[x];
    const uint8_t ls = l_sub[x];
    const uint8_t* ra = rrev_add + (width - 1 - x);
    const uint8_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; ++k) {
      c[k] = static_cast<int16_t>(c[k] + AbsDiff(la, ra[k]) - AbsDiff(ls, rs[k]));
    }
  }
}

void ColumnUpdateCensus(const uint64_t* l_add, const uint64_t* rrev_add, const uint64_t* l_sub,
                        const uint64_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint64_t la = l_add[x];
    const uint64_t ls = l_sub[x];
    const uint64_t* ra = rrev_add + (width - 1 - x);
    const uint64_t* rs = rrev_sub + (width - 1 - x);
    int16_t* c = colsum + static_cast<int32_t>(x) * num_disp;
    for (int32_t k = 0; k < num_disp; ++k) {
      c[k] = static_cast<int16_t>(c[k] + Popcount64(la ^ ra[k]) - Popcount64(ls ^ rs[k]));
    }
  }
}

int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value) {
  int32_t best = 0;
  int16_t m = INT16_MAX;
  for (int32_t k = 0; k < n; ++k) {
    const int16_t v = static_cast<int16_t>(sums[k] + add[k] - sub[k]);
    sums[k] = v;
    if (v < m) {
      m = v;
      best = k;
    }
    if (rb_cost != nullptr && v < rb_cost[k]) {
      rb_cost[k] = v;
      rb_k[k] = static_cast<int16_t>(k);
    }
  }
  int16_t m2 = INT16_MAX;
  for (int32_t k = 0; k < n; ++k) {
    if ((k < best - 1 || k > best + 1) && sums[k] < m2) m2 = sums[k];
  }
  *min_value = m;
  *second_value = m2;
  return best;
}

void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, RowWta* out) {
  static constexpr int16_t kZero[128] = {};
  for (int32_t k = 0; k < num_disp; ++k) sums[k] = 0;
  int16_t unused = 0;
  for (int32_t x = x_begin - radius; x < x_begin + radius; ++x) {
    (void)AggregateArgMin(sums, colsum + x * num_disp, kZero, num_disp, nullptr, nullptr, &unused, &unused);
  }
  for (int32_t x = x_begin; x < x_end; ++x) {
    const int16_t* drop = x > x_begin ? colsum + (x - radius - 1) * num_disp : kZero;
    RowWta& o = out[x];
    const int32_t j = width - 1 - x;
    const int32_t best = AggregateArgMin(sums, colsum + (x + radius) * num_disp, drop, num_disp,
                                         rb_cost != nullptr ? rb_cost + j : nullptr,
                                         rb_cost != nullptr ? rb_k + j : nullptr, &o.c1, &o.c2);
    o.best = static_cast<int16_t>(best);
    o.cm = best > 0 ? sums[best - 1] : 0;
    o.cp = best < num_disp - 1 ? sums[best + 1] : 0;
  }
}

void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint64_t* dst) {
  for (int32_t x = x_begin; x < x_end; ++x) {
    const uint8_t c = rows[3][x];
    uint64_t code = 0;
    for (int32_t i = 0; i < 7; ++i) {
      const uint8_t* r = rows[i] + x - 4;
      for (int32_t j = 0; j < 9; ++j) {
        if (i == 3 && j == 4) continue;
        code = (code << 1) | (r[j] < c ? 1u : 0u);
      }
    }
    dst[x] = code;
  }
}

}  // namespace scalar

const KernelSet& ScalarKernels() {
  static constexpr KernelSet kSet = {"scalar", scalar::ColumnUpdateSad, scalar::ColumnUpdateCensus,
                                     scalar::AggregateArgMin, scalar::AggregateRow,
                                     scalar::CensusRow};
  return kSet;
}

#if !defined(__SSE2__) && !defined(__ARM_NEON)
const KernelSet& SimdKernels() { return ScalarKernels(); }
#endif

}  // namespace hpe::stereo::kernels
