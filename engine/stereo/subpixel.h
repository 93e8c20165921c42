// Subpixel refinement of a winner-take-all disparity: the vertex of the
// parabola through the window costs at d - 1, d, d + 1, in 1/16 px.
//
//   offset16 = round(8 * (c_minus - c_plus) / (c_minus + c_plus - 2 * c0))
//
// rounded with the engine's rule (ties away from zero, RoundedDiv in
// core/rounding.h), computed without a division: c0 is the minimum of the
// three, so |offset16| <= 8 and a 4-step binary search gives the quotient.
// Inputs: 0 <= c0 <= c_minus, c_plus <= 32767. A flat triple (denominator 0)
// gives 0.
#pragma once

#include <cstdint>

namespace hpe::stereo {

// Equiangular ("V") fit, better suited to SAD's L1 cost: lines of equal and
// opposite slope through the three costs,
//   offset16 = round(8 * (c_minus - c_plus) / (max(c_minus, c_plus) - c0)).
constexpr int32_t SubpixelOffset16(int32_t c_minus, int32_t c0, int32_t c_plus, bool equiangular = false) {
  const int32_t diff = c_minus - c_plus;
  const int32_t den = equiangular ? (c_minus > c_plus ? c_minus : c_plus) - c0 : c_minus + c_plus - 2 * c0;
  if (den <= 0) return 0;
  const int32_t n = 8 * (diff < 0 ? -diff : diff);  // 0 <= n <= 8 * den
  // q = floor((2n + den) / (2 den)) = round(n / den) with ties up, in [0, 8].
  // Branch-free (0/1 flags times the step): the costs make these tests
  // unpredictable, and this runs once per valid pixel.
  int32_t t = 2 * n + den;
  const int32_t d2 = 2 * den;
  const int32_t all8 = static_cast<int32_t>(t >= 8 * d2);
  const int32_t b4 = static_cast<int32_t>(t >= 4 * d2);
  t -= b4 * 4 * d2;
  const int32_t b2 = static_cast<int32_t>(t >= 2 * d2);
  t -= b2 * 2 * d2;
  const int32_t b1 = static_cast<int32_t>(t >= d2);
  const int32_t q = all8 * 8 + (1 - all8) * (4 * b4 + 2 * b2 + b1);
  return diff < 0 ? -q : q;
}

}  // namespace hpe::stereo
