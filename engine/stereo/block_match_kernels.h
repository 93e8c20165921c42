// Hot kernels of the block matcher, as a scalar reference and SIMD twins with
// the same names and signatures (namespaces scalar, sse2, avx2, neon). The
// matcher calls them through a KernelSet; ScalarKernels() and SimdKernels()
// are both available in every build so tests can compare them bit for bit
// (on x86-64 also Sse2Kernels() and, where the CPU has AVX2, Avx2Kernels()).
//
// Cost volume layout (see stereo_matcher.h for the algorithm):
//   colsum[x * num_disp + k]  int16, the window column sum of the pixel cost
//                             of left pixel x at disparity index k.
//   "reversed" right rows     rrev[j] = R[clamp(W - 1 - min_disparity - j)],
//                             so the right pixel matching left pixel x at
//                             disparity index k is rrev[W - 1 - x + k]: for a
//                             fixed x the candidates are contiguous, ascending
//                             in k.
// Value ranges (why int16 never overflows): a pixel cost is at most 62 (SAD of
// prefiltered values 0..2*31; the Hamming distance of 32-bit census codes is at most 32);
// a column sum at most 21 * 62 = 1302; a window sum at most 441 * 62 = 27342.
// num_disp is a multiple of 16 in [16, 128].
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/core/cpu_features.h"

namespace hpe::stereo::kernels {

// colsum[x*D + k] += |l_add[x] - rrev_add[W-1-x+k]| - |l_sub[x] - rrev_sub[W-1-x+k]|
// for x in [x_begin, x_end), k in [0, D).
using ColumnUpdateSadFn = void (*)(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                                   const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end,
                                   int32_t width, int32_t num_disp, int16_t* colsum);
// As above with popcount(l[x] ^ rrev[W-1-x+k]) of 32-bit census codes.
using ColumnUpdateCensusFn = void (*)(const uint32_t* l_add, const uint32_t* rrev_add,
                                      const uint32_t* l_sub, const uint32_t* rrev_sub,
                                      int32_t x_begin, int32_t x_end, int32_t width,
                                      int32_t num_disp, int16_t* colsum);
// The census update with the pixel costs of the rows in the window kept in a
// ring (each Hamming distance computed once, not again when its row leaves):
// h = popcount(l_add[x] ^ rrev_add[W-1-x+k]); q = ring_row + (x - x_begin) * D + k;
// colsum[x*D + k] += h - (subtract ? *q : 0); then *q = h (0..32). ring_row
// holds the costs of the row leaving the window (the one added block_size
// rows before) and receives those of the row added.
using ColumnUpdateCensusRingFn = void (*)(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row,
                                          bool subtract, int32_t x_begin, int32_t x_end, int32_t width,
                                          int32_t num_disp, int16_t* colsum);
// One pixel step of the window sums, fused: sums[k] += add[k] - sub[k] for k
// in [0, n); then, when rb_cost is not null, for every k: if sums[k] <
// rb_cost[k] then rb_cost[k] = sums[k], rb_k[k] = k (strict: on ties the
// earlier writer keeps the right pixel). Returns the index of the first
// minimum of the new sums, its value in *min_value, and in *second_value the
// least new sum more than one index away from it (k outside [best-1, best+1]).
using AggregateArgMinFn = int32_t (*)(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n,
                                      int16_t* rb_cost, int16_t* rb_k, int16_t* min_value,
                                      int16_t* second_value);

// Winner-take-all results of one row, a structure of arrays indexed by the
// left pixel x (caller-owned, at least width entries each): the window costs
// of the disparity index best and of its two neighbours (0 where a neighbour
// does not exist).
struct RowWta {
  int16_t* best;  // disparity index of the first minimum
  int16_t* c1;    // its window cost
  int16_t* c2;    // least cost more than one index away (INT16_MAX if none)
  int16_t* cm;    // cost at best - 1
  int16_t* cp;    // cost at best + 1
};

// A whole row of window steps: for x in [x_begin, x_end) the window sum of
// colsum columns x - r .. x + r (sums is nd entries of scratch), its
// AggregateArgMin (right-view update at rb_cost + (width - 1 - x) when rb_cost
// is not null), and out's entries at x. Needs x_begin - r >= 0 and x_end - 1 + r < width.
using AggregateRowFn = void (*)(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin,
                                int32_t x_end, int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k,
                                const RowWta& out);

// Sparse 9x7 census codes of the pixels x in [x_begin, x_end) of one row:
// rows[i] = image row y + i - 3; every rows[i][x - 4 .. x + 4] must be
// readable (the caller handles the image borders). The 32 neighbours (i, j)
// of the window (i = 0..6 rows, j = 0..8 columns) with i + j even, a
// checkerboard that leaves out the centre (3, 4), are visited in row-major
// order; the n-th (n = 0..31) sets bit 31 - n when it is darker than the centre.
using CensusRowFn = void (*)(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst);
// The n-th neighbour (n = 0..31) of that order: its row i and column j. The
// SIMD twins unroll the 32 comparisons with it at compile time.
struct CensusNeighbour {
  int32_t i, j;
};
constexpr CensusNeighbour NthCensusNeighbour(int32_t n) {
  for (int32_t i = 0; i < 7; ++i) {
    for (int32_t j = (i & 1); j < 9; j += 2) {
      if (n-- == 0) return {i, j};
    }
  }
  return {0, 0};
}

// The census's 3x3 binomial smoothing inside a row: for x in [x_begin,
// x_end), with v(i) = a[i] + 2 b[i] + c[i] (rows y - 1, y, y + 1),
// dst[x] = (v(x - 1) + 2 v(x) + v(x + 1) + 8) >> 4 (0..255). Reads columns
// x_begin - 1 .. x_end; dst must not overlap a, b or c.
using SmoothRowFn = void (*)(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end,
                             uint8_t* dst);

// The per-pixel tests and outputs of one row (stereo_matcher.h has their
// meaning), from a row's winner-take-all results.
struct FinishParams {
  int32_t min_disparity;       // [-128, 256]
  int32_t num_disp;            // [16, 128]
  int32_t texture_threshold;   // [0, 27342]; used when tex is not null
  int32_t uniqueness_ratio;    // [0, 100]; 0 = no test
  bool subpixel;               // add the 1/16 px offset (subpixel.h) when 0 < best < num_disp - 1
  bool equiangular;            // the offset's V fit instead of the parabola
  bool want_conf;              // conf from the uniqueness margin; false: 1 for every passing pixel
};
// For x in [x_begin, x_end): pass = (tex == null || tex[x] >= texture_threshold)
// and (ratio == 0 || 100 (c2 - c1) > c1 ratio); disp[x] = pass ? 16 (min_disparity
// + best) + offset : INT16_MIN (in 1/16 px); conf[x] = pass ? (want_conf ?
// clamp(round(255 (c2 - c1) / c2), 1, 255), or 1 when c2 = 0 : 1) : 0.
// tex[x]: the window sum of |prefiltered| (at most 27342). Division-free in
// every twin (restoring division, 8 quotient bits).
using FinishRowFn = void (*)(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin,
                             int32_t x_end, int16_t* disp, uint8_t* conf);

// For the SIMD twins' row kernels: step(x) at x = x_begin, x_begin + 16, ...
// and, when the length is not a multiple of 16, once more at x_end - 16. That
// last step overlaps the one before and writes its values again, the same.
// Needs x_end - x_begin >= 16 (shorter rows go to the scalar kernel).
template <typename Step>
inline void Steps16Overlapping(int32_t x_begin, int32_t x_end, Step step) {
  int32_t x = x_begin;
  for (; x + 16 <= x_end; x += 16) step(x);
  if (x < x_end) step(x_end - 16);
}

struct KernelSet {
  const char* name;
  ColumnUpdateSadFn column_update_sad;
  ColumnUpdateCensusFn column_update_census;
  ColumnUpdateCensusRingFn column_update_census_ring;
  AggregateArgMinFn aggregate_arg_min;
  AggregateRowFn aggregate_row;
  CensusRowFn census_row;
  FinishRowFn finish_row;
  SmoothRowFn smooth_row;
};

namespace scalar {
void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum);
int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value);
void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out);
void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst);
void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst);
void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf);
// Population count of a 32-bit word (SWAR, no library call).
constexpr int32_t Popcount32(uint32_t v) {
  v = v - ((v >> 1) & 0x55555555u);
  v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
  v = (v + (v >> 4)) & 0x0f0f0f0fu;
  return static_cast<int32_t>((v * 0x01010101u) >> 24);
}
}  // namespace scalar

#if defined(__SSE2__)
namespace sse2 {
void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum);
int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value);
void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out);
void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst);
void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf);
void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst);
}  // namespace sse2
const KernelSet& Sse2Kernels();
#endif

#if defined(__SSE2__) && defined(HPE_HAVE_AVX2_DISPATCH)
#define HPE_STEREO_HAVE_AVX2_KERNELS 1
// Need a CPU with AVX2 and an OS that saves YMM state (hpe::Avx2Usable()).
namespace avx2 {
void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum);
int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value);
void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out);
void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst);
void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf);
}  // namespace avx2
const KernelSet& Avx2Kernels();
#endif

#if defined(__ARM_NEON) && !defined(__SSE2__)
namespace neon {
void ColumnUpdateSad(const uint8_t* l_add, const uint8_t* rrev_add, const uint8_t* l_sub,
                     const uint8_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                     int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensus(const uint32_t* l_add, const uint32_t* rrev_add, const uint32_t* l_sub,
                        const uint32_t* rrev_sub, int32_t x_begin, int32_t x_end, int32_t width,
                        int32_t num_disp, int16_t* colsum);
void ColumnUpdateCensusRing(const uint32_t* l_add, const uint32_t* rrev_add, uint8_t* ring_row, bool subtract,
                            int32_t x_begin, int32_t x_end, int32_t width, int32_t num_disp, int16_t* colsum);
int32_t AggregateArgMin(int16_t* sums, const int16_t* add, const int16_t* sub, int32_t n, int16_t* rb_cost,
                        int16_t* rb_k, int16_t* min_value, int16_t* second_value);
void AggregateRow(const int16_t* colsum, int32_t num_disp, int32_t radius, int32_t x_begin, int32_t x_end,
                  int32_t width, int16_t* sums, int16_t* rb_cost, int16_t* rb_k, const RowWta& out);
void CensusRow(const uint8_t* const* rows, int32_t x_begin, int32_t x_end, uint32_t* dst);
void SmoothRow(const uint8_t* a, const uint8_t* b, const uint8_t* c, int32_t x_begin, int32_t x_end, uint8_t* dst);
void FinishRow(const RowWta& wta, const int16_t* tex, const FinishParams& p, int32_t x_begin, int32_t x_end,
               int16_t* disp, uint8_t* conf);
}  // namespace neon
#endif

// The scalar reference.
const KernelSet& ScalarKernels();
// The fastest SIMD path this CPU runs (avx2 on x86-64 where usable, else
// sse2; neon on aarch64/armhf), or the scalar reference when the target has
// none. Asks the CPU each call: the matcher keeps its choice from Init.
const KernelSet& SimdKernels();

}  // namespace hpe::stereo::kernels
