// MulRound64(a, b, shift): the same function as core/rounding.h
// MulShiftRound64 (the exact product, rounded by the engine's rule — ties away
// from zero — and saturated to int64), computed with the compiler's 128-bit
// integers where the target has them (x86-64, aarch64) and by the portable
// 32-bit-limb code elsewhere (armhf). Bit-identical either way: exact integer
// arithmetic; tests/filter checks it against MulShiftRound64 and the
// cross-architecture CRC covers both paths.
#pragma once

#include <cstdint>

#include "engine/core/rounding.h"

namespace hpe::filter {

#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 Uint128;

// shift in 1..126.
inline int64_t MulRound64(int64_t a, int64_t b, int shift) {
  const Int128 p = static_cast<Int128>(a) * b;
  const bool neg = p < 0;
  Uint128 m = neg ? Uint128{0} - static_cast<Uint128>(p) : static_cast<Uint128>(p);
  m = (m + (Uint128{1} << (shift - 1))) >> shift;
  constexpr Uint128 kTop = Uint128{1} << 63;
  if (neg) return m >= kTop ? INT64_MIN : -static_cast<int64_t>(m);
  return m >= kTop ? INT64_MAX : static_cast<int64_t>(m);
}
#else
inline int64_t MulRound64(int64_t a, int64_t b, int shift) { return MulShiftRound64(a, b, shift); }
#endif

}  // namespace hpe::filter
