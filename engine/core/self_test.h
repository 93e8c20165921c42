// Built-in arithmetic self-test: runs every core primitive (rounding,
// saturation, Q-format arithmetic, integer sqrt/log2/exp2, requantisation,
// PRNG, CRC-32) over a fixed pseudo-random sequence and folds the results into
// one CRC-32. The value depends only on the code, never on the architecture:
// tests compare it against one committed golden hash on x86-64, aarch64 and
// armhf, and `hpe info` prints it so a board can be checked against the host.
#pragma once

#include <cstdint>

namespace hpe {

// `rounds` values of each primitive (1..1'000'000; the golden uses 4096).
uint32_t CoreSelfTestHash(uint32_t rounds);

}  // namespace hpe
