// Integer maths the stages need: square root, reciprocal, log2 and exp2 in
// fixed point. All exact-integer algorithms (no tables computed with floating
// point), so every architecture gives the same bits.
#pragma once

#include <bit>
#include <cstdint>

#include "engine/core/rounding.h"

namespace hpe {

// floor(sqrt(x)) for every uint64 (bit-by-bit method, 32 iterations).
constexpr uint32_t Isqrt64(uint64_t x) {
  uint64_t res = 0;
  uint64_t bit = uint64_t{1} << 62;
  while (bit > x) bit >>= 2;
  while (bit != 0) {
    if (x >= res + bit) {
      x -= res + bit;
      res = (res >> 1) + bit;
    } else {
      res >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(res);
}

constexpr uint16_t Isqrt32(uint32_t x) { return static_cast<uint16_t>(Isqrt64(x)); }

// round(sqrt(x)), ties cannot occur for integers (sqrt(x) = n + 1/2 has no
// integer solution), so this is the nearest integer.
constexpr uint32_t IsqrtRound64(uint64_t x) {
  const uint64_t r = Isqrt64(x);
  // r + 1/2 < sqrt(x)  <=>  r^2 + r < x  (as x and r are integers, r^2 + r + 1/4 < x)
  return static_cast<uint32_t>((r * r + r < x) ? r + 1 : r);
}

// 1 / x in Q16.16 for x in Q16.16, rounded, saturated (x == 0 -> INT32_MAX
// or by sign). Uses one 64-bit division.
constexpr int32_t ReciprocalQ16(int32_t x_q16) {
  return SaturateCast<int32_t>(RoundedDiv(int64_t{1} << 32, x_q16));
}

// log2(x) in Q16.16 for an integer x >= 1 (x == 0 returns INT32_MIN).
// Exact integer part from the bit length, 16 fraction bits by repeated
// squaring of the Q2.30 mantissa (each squaring truncated); error < 2^-15.
constexpr int32_t Log2Q16(uint32_t x) {
  if (x == 0) return INT32_MIN;
  const int n = 31 - std::countl_zero(x);  // floor(log2 x)
  uint64_t m = n <= 30 ? (static_cast<uint64_t>(x) << (30 - n)) : (static_cast<uint64_t>(x) >> (n - 30));
  int32_t frac = 0;
  for (int i = 0; i < 16; ++i) {
    m = (m * m) >> 30;  // m in [1, 4) in Q2.30
    frac <<= 1;
    if (m >= (uint64_t{2} << 30)) {
      m >>= 1;
      frac |= 1;
    }
  }
  return (n << 16) | frac;
}

namespace detail {
// kExp2Frac[k] = 2^(2^-(k+1)) in Q2.30 (k = 0..15), by repeated integer square
// roots of 2: computed at compile time, no floating point.
struct Exp2Table {
  uint32_t v[16];
  constexpr Exp2Table() : v{} {
    uint64_t c = Isqrt64(uint64_t{2} << 60);  // sqrt(2) in Q30
    for (int k = 0; k < 16; ++k) {
      v[k] = static_cast<uint32_t>(c);
      c = Isqrt64(c << 30);
    }
  }
};
inline constexpr Exp2Table kExp2Frac{};
}  // namespace detail

// 2^x for x in Q16.16, result in Q16.16, rounded, saturated to
// [0, UINT32_MAX]. x >= 16.0 saturates; x < -17.0 gives 0.
constexpr uint32_t Exp2Q16(int32_t x_q16) {
  const int32_t ip = x_q16 >> 16;  // floor
  const uint32_t fp = static_cast<uint32_t>(x_q16) & 0xffffu;
  if (ip >= 16) return UINT32_MAX;
  if (ip < -17) return 0;
  uint64_t acc = uint64_t{1} << 30;  // 1.0 in Q2.30
  for (int k = 0; k < 16; ++k) {
    if (fp & (0x8000u >> k)) {
      acc = static_cast<uint64_t>(RoundingShiftRight(static_cast<int64_t>(acc * detail::kExp2Frac.v[k]), 30));
    }
  }
  // acc * 2^ip in Q16: shift by (30 - 16 - ip).
  const int sh = 14 - ip;
  const int64_t r = sh >= 0 ? RoundingShiftRight(static_cast<int64_t>(acc), sh)
                            : static_cast<int64_t>(acc << (-sh));
  return r > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(r);
}

}  // namespace hpe
