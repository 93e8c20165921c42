// The engine's one rounding rule and its saturation helpers.
//
// Rounding rule (used by every shift-and-round and every rounded division in
// engine/): round to nearest, ties away from zero.
//
//   RoundingShiftRight(x, s) = sign(x) * floor(|x| / 2^s + 1/2)
//
// so  5 >> 1 -> 3,  -5 >> 1 -> -3,  -3 >> 1 -> -2,  -1 >> 1 -> -1,
//    -5 >> 2 -> -1, -6 >> 2 -> -2, and RoundingShiftRight(-x, s) ==
// -RoundingShiftRight(x, s) for every x except the most negative value.
// The symmetry matters: a filter applied to a mirrored signal gives the
// mirrored result, and no bias toward +inf builds up in long recursions
// (the Kalman filter runs for 10^6 frames).
//
// Saturation: every helper clamps to the destination range instead of
// wrapping; nothing here has signed overflow.
#pragma once

#include <cstdint>
#include <limits>

namespace hpe {

template <typename T>
constexpr T SaturateCast(int64_t v) {
  static_assert(std::numeric_limits<T>::is_integer);
  constexpr int64_t lo = static_cast<int64_t>(std::numeric_limits<T>::min());
  constexpr int64_t hi = std::numeric_limits<T>::max() > static_cast<uint64_t>(INT64_MAX)
                             ? INT64_MAX
                             : static_cast<int64_t>(std::numeric_limits<T>::max());
  if (v < lo) return static_cast<T>(lo);
  if (v > hi) return static_cast<T>(hi);
  return static_cast<T>(v);
}

// Ties away from zero, computed from the floor quotient and the remainder so it
// cannot overflow for any int64 input. shift must be 0..63; shift 0 returns x.
constexpr int64_t RoundingShiftRight(int64_t x, int shift) {
  if (shift <= 0) return x;
  if (shift > 63) shift = 63;
  const int64_t q = x >> shift;  // floor (arithmetic shift, defined in C++20)
  const uint64_t mask = (uint64_t{1} << shift) - 1u;
  const uint64_t r = static_cast<uint64_t>(x) & mask;  // 0 <= r < 2^shift
  const uint64_t half = uint64_t{1} << (shift - 1);
  // x >= 0: round up when r >= half.  x < 0: floor already moved away from zero,
  // so move back toward zero only when the remainder is strictly above half.
  const bool up = x >= 0 ? (r >= half) : (r > half);
  return up ? q + 1 : q;
}

constexpr int32_t RoundingShiftRight32(int32_t x, int shift) {
  return static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(x), shift));
}

// round(num / den) with ties away from zero; den == 0 saturates toward the
// sign of num (0 / 0 gives 0). INT64_MIN / -1 saturates to INT64_MAX.
constexpr int64_t RoundedDiv(int64_t num, int64_t den) {
  if (den == 0) return num > 0 ? INT64_MAX : (num < 0 ? INT64_MIN : 0);
  if (num == INT64_MIN && den == -1) return INT64_MAX;
  const int64_t q = num / den;  // truncates toward zero
  const int64_t r = num % den;  // same sign as num
  // |r| >= |den| - |r|  <=>  2|r| >= |den|, written without overflow.
  const uint64_t ar = r < 0 ? 0u - static_cast<uint64_t>(r) : static_cast<uint64_t>(r);
  const uint64_t ad = den < 0 ? 0u - static_cast<uint64_t>(den) : static_cast<uint64_t>(den);
  if (ar >= ad - ar) return ((num < 0) != (den < 0)) ? q - 1 : q + 1;
  return q;
}

// v limited to [lo, hi] (lo <= hi), and the smaller / larger of two.
template <typename T>
constexpr T Clamp(T v, T lo, T hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
template <typename T>
constexpr T Min(T a, T b) {
  return a < b ? a : b;
}
template <typename T>
constexpr T Max(T a, T b) {
  return a > b ? a : b;
}

constexpr int32_t SatAdd32(int32_t a, int32_t b) {
  return SaturateCast<int32_t>(static_cast<int64_t>(a) + b);
}
constexpr int32_t SatSub32(int32_t a, int32_t b) {
  return SaturateCast<int32_t>(static_cast<int64_t>(a) - b);
}
constexpr int16_t SatAdd16(int16_t a, int16_t b) {
  return SaturateCast<int16_t>(static_cast<int32_t>(a) + b);
}
constexpr int16_t SatSub16(int16_t a, int16_t b) {
  return SaturateCast<int16_t>(static_cast<int32_t>(a) - b);
}
constexpr uint8_t SatAddU8(uint8_t a, uint8_t b) {
  return SaturateCast<uint8_t>(static_cast<int32_t>(a) + b);
}
constexpr uint8_t SatSubU8(uint8_t a, uint8_t b) {
  return SaturateCast<uint8_t>(static_cast<int32_t>(a) - b);
}

constexpr int64_t SatAdd64(int64_t a, int64_t b) {
  if (b > 0 && a > INT64_MAX - b) return INT64_MAX;
  if (b < 0 && a < INT64_MIN - b) return INT64_MIN;
  return a + b;
}
constexpr int64_t SatSub64(int64_t a, int64_t b) {
  if (b < 0 && a > INT64_MAX + b) return INT64_MAX;
  if (b > 0 && a < INT64_MIN + b) return INT64_MIN;
  return a - b;
}

// Signed 64 x 64 -> 128-bit product, then RoundingShiftRight by `shift`
// (0..126; larger counts as 126) and saturation to int64. Portable: 32-bit
// limbs (armhf has no __int128). MulShiftRound64 below is the same function.
constexpr int64_t MulShiftRound64Portable(int64_t a, int64_t b, int shift) {
  const bool neg = (a < 0) != (b < 0);
  const uint64_t ua = a < 0 ? 0u - static_cast<uint64_t>(a) : static_cast<uint64_t>(a);
  const uint64_t ub = b < 0 ? 0u - static_cast<uint64_t>(b) : static_cast<uint64_t>(b);
  const uint64_t a_lo = ua & 0xffffffffu, a_hi = ua >> 32;
  const uint64_t b_lo = ub & 0xffffffffu, b_hi = ub >> 32;
  const uint64_t ll = a_lo * b_lo, lh = a_lo * b_hi, hl = a_hi * b_lo, hh = a_hi * b_hi;
  const uint64_t mid = (ll >> 32) + (lh & 0xffffffffu) + (hl & 0xffffffffu);
  uint64_t lo = (ll & 0xffffffffu) | (mid << 32);
  uint64_t hi = hh + (lh >> 32) + (hl >> 32) + (mid >> 32);
  // Round the magnitude half up, which is ties-away-from-zero once the sign is back.
  if (shift > 0) {
    if (shift > 126) shift = 126;
    const int hs = shift - 1;  // add 2^(shift-1)
    const uint64_t add_lo = hs < 64 ? (uint64_t{1} << hs) : 0u;
    const uint64_t add_hi = hs >= 64 ? (uint64_t{1} << (hs - 64)) : 0u;
    const uint64_t new_lo = lo + add_lo;
    hi += add_hi + (new_lo < lo ? 1u : 0u);
    lo = new_lo;
    if (shift >= 64) {
      lo = hi >> (shift - 64);
      hi = 0;
    } else {
      lo = (lo >> shift) | (hi << (64 - shift));
      hi >>= shift;
    }
  }
  if (neg) {
    if (hi != 0 || lo > (uint64_t{1} << 63)) return INT64_MIN;
    return lo == (uint64_t{1} << 63) ? INT64_MIN : -static_cast<int64_t>(lo);
  }
  if (hi != 0 || lo > static_cast<uint64_t>(INT64_MAX)) return INT64_MAX;
  return static_cast<int64_t>(lo);
}

#if defined(__SIZEOF_INT128__)
// The compiler's 128-bit integers where the target has them (x86-64,
// aarch64): bit-identical to the portable limbs (exact integer arithmetic;
// tests/core checks it on edge and random operands).
constexpr int64_t MulShiftRound64(int64_t a, int64_t b, int shift) {
  __extension__ typedef __int128 Int128;
  __extension__ typedef unsigned __int128 Uint128;
  const Int128 p = static_cast<Int128>(a) * b;
  const bool neg = p < 0;
  Uint128 m = neg ? Uint128{0} - static_cast<Uint128>(p) : static_cast<Uint128>(p);
  if (shift > 126) shift = 126;
  if (shift > 0) m = (m + (Uint128{1} << (shift - 1))) >> shift;  // half up on the magnitude
  constexpr Uint128 kTop = Uint128{1} << 63;
  if (neg) return m >= kTop ? INT64_MIN : -static_cast<int64_t>(m);
  return m >= kTop ? INT64_MAX : static_cast<int64_t>(m);
}
#else
constexpr int64_t MulShiftRound64(int64_t a, int64_t b, int shift) { return MulShiftRound64Portable(a, b, shift); }
#endif

// Requantisation as TFLite Micro / CMSIS-NN describe it, with the engine's
// rounding rule: x * multiplier * 2^(shift - 31), rounded once, saturated to
// int32. multiplier is Q0.31 in [2^30, 2^31) for a normalised scale (any
// int32 works); shift in [-31, 30]. The host computes (multiplier, shift).
constexpr int32_t MultiplyByQuantizedMultiplier(int32_t x, int32_t multiplier, int shift) {
  const int64_t prod = static_cast<int64_t>(x) * multiplier;  // |prod| < 2^62
  const int total = 31 - shift;                               // 1..62
  if (total <= 0) return SaturateCast<int32_t>(prod);         // shift >= 31: not produced by the host
  return SaturateCast<int32_t>(RoundingShiftRight(prod, total));
}

}  // namespace hpe
