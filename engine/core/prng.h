// Deterministic pseudo-random numbers: PCG-XSH-RR 64/32 (M. O'Neill, 2014).
// The same seed gives the same sequence on every architecture; the engine uses
// it wherever the thesis picks "a random pixel". Not for cryptography.
#pragma once

#include <cstdint>

namespace hpe {

class Pcg32 {
 public:
  constexpr explicit Pcg32(uint64_t seed, uint64_t stream = 0x5851f42d4c957f2dull)
      : inc_((stream << 1) | 1u) {
    Step();
    state_ += seed;
    Step();
  }

  constexpr uint32_t NextU32() {
    const uint64_t old = state_;
    Step();
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18) ^ old) >> 27);
    const uint32_t rot = static_cast<uint32_t>(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform in [0, bound) without modulo bias (Lemire's multiply-and-reject).
  // bound == 0 returns 0.
  constexpr uint32_t NextBelow(uint32_t bound) {
    if (bound == 0) return 0;
    uint64_t m = static_cast<uint64_t>(NextU32()) * bound;
    uint32_t low = static_cast<uint32_t>(m);
    if (low < bound) {
      const uint32_t threshold = (0u - bound) % bound;
      while (low < threshold) {
        m = static_cast<uint64_t>(NextU32()) * bound;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }

  // Uniform in [lo, hi] (inclusive); hi < lo returns lo.
  constexpr int32_t NextInRange(int32_t lo, int32_t hi) {
    if (hi <= lo) return lo;
    const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1u;
    if (span > UINT32_MAX) return static_cast<int32_t>(static_cast<int64_t>(lo) + NextU32());
    return static_cast<int32_t>(static_cast<int64_t>(lo) + NextBelow(static_cast<uint32_t>(span)));
  }

 private:
  constexpr void Step() { state_ = state_ * 6364136223846793005ull + inc_; }

  uint64_t state_ = 0;
  uint64_t inc_;
};

}  // namespace hpe
