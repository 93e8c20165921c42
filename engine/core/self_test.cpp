#include "engine/core/self_test.h"

#include <array>

#include "engine/core/byte_io.h"
#include "engine/core/crc32.h"
#include "engine/core/fixed_point.h"
#include "engine/core/int_math.h"
#include "engine/core/prng.h"
#include "engine/core/rounding.h"

namespace hpe {

uint32_t CoreSelfTestHash(uint32_t rounds) {
  if (rounds == 0) rounds = 1;
  if (rounds > 1'000'000u) rounds = 1'000'000u;
  Pcg32 rng(0x68706521u);  // "hpe!"
  uint32_t crc = 0;
  std::array<uint8_t, 64> buf{};
  for (uint32_t i = 0; i < rounds; ++i) {
    const int32_t a = static_cast<int32_t>(rng.NextU32());
    const int32_t b = static_cast<int32_t>(rng.NextU32());
    const int shift = static_cast<int>(rng.NextBelow(40));
    ByteWriter w(buf);
    w.I64(RoundingShiftRight(static_cast<int64_t>(a) * b, shift));
    w.I32(SatAdd32(a, b));
    w.I32(SatSub32(a, b));
    w.I16(SatAdd16(static_cast<int16_t>(a), static_cast<int16_t>(b)));
    w.I32((Q16_16::FromRaw(a) * Q16_16::FromRaw(b)).raw());
    w.I32((Q16_16::FromRaw(a) / Q16_16::FromRaw(b | 1)).raw());
    w.I16((Q1_15::FromRaw(static_cast<int16_t>(a)) * Q1_15::FromRaw(static_cast<int16_t>(b))).raw());
    w.I64((Q32_32::FromRaw(static_cast<int64_t>(a) << 20) * Q32_32::FromRaw(b)).raw());
    w.U32(Isqrt64(static_cast<uint64_t>(static_cast<uint32_t>(a)) * static_cast<uint32_t>(b)));
    w.I32(Log2Q16(static_cast<uint32_t>(a)));
    w.U32(Exp2Q16(b % (20 << 16)));
    w.I32(MultiplyByQuantizedMultiplier(a, b | 0x40000000, shift % 32 - 20));
    w.I64(MulShiftRound64(static_cast<int64_t>(a) << 24, static_cast<int64_t>(b) << 8, shift + 20));
    w.I64(RoundedDiv(static_cast<int64_t>(a) << 16, b));
    crc = Crc32(std::span<const uint8_t>(buf.data(), w.position()), crc);
  }
  return crc;
}

}  // namespace hpe
