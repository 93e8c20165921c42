#include "engine/core/rounding.h"

#include <gtest/gtest.h>

#include <cstdint>

#include "engine/core/prng.h"

namespace hpe {
namespace {

constexpr int64_t kI64Max = INT64_MAX;
constexpr int64_t kI64Min = INT64_MIN;

TEST(RoundingShiftRight, TiesGoAwayFromZero) {
  EXPECT_EQ(RoundingShiftRight(5, 1), 3);    //  2.5
  EXPECT_EQ(RoundingShiftRight(-5, 1), -3);  // -2.5
  EXPECT_EQ(RoundingShiftRight(3, 1), 2);    //  1.5
  EXPECT_EQ(RoundingShiftRight(-3, 1), -2);  // -1.5
  EXPECT_EQ(RoundingShiftRight(1, 1), 1);    //  0.5
  EXPECT_EQ(RoundingShiftRight(-1, 1), -1);  // -0.5
  EXPECT_EQ(RoundingShiftRight(6, 2), 2);    //  1.5
  EXPECT_EQ(RoundingShiftRight(-6, 2), -2);  // -1.5
  EXPECT_EQ(RoundingShiftRight(-2, 2), -1);  // -0.5
}

TEST(RoundingShiftRight, NonTiesGoToNearest) {
  EXPECT_EQ(RoundingShiftRight(5, 2), 1);    //  1.25
  EXPECT_EQ(RoundingShiftRight(-5, 2), -1);  // -1.25
  EXPECT_EQ(RoundingShiftRight(7, 2), 2);    //  1.75
  EXPECT_EQ(RoundingShiftRight(-7, 2), -2);  // -1.75
  EXPECT_EQ(RoundingShiftRight(-1, 2), 0);   // -0.25
  EXPECT_EQ(RoundingShiftRight(1, 2), 0);    //  0.25
  EXPECT_EQ(RoundingShiftRight(-4, 2), -1);  // exact
  EXPECT_EQ(RoundingShiftRight(0, 5), 0);
  EXPECT_EQ(RoundingShiftRight(-123, 0), -123);
}

TEST(RoundingShiftRight, Extremes) {
  EXPECT_EQ(RoundingShiftRight(kI64Max, 1), 4611686018427387904);   // 2^62 - 0.5 -> 2^62
  EXPECT_EQ(RoundingShiftRight(kI64Min, 1), -4611686018427387904);  // exact
  EXPECT_EQ(RoundingShiftRight(kI64Min, 63), -1);
  EXPECT_EQ(RoundingShiftRight(kI64Max, 63), 1);
  EXPECT_EQ(RoundingShiftRight(-1, 63), 0);
  EXPECT_EQ(RoundingShiftRight32(INT32_MIN, 31), -1);
  EXPECT_EQ(RoundingShiftRight32(INT32_MAX, 31), 1);
  EXPECT_EQ(RoundingShiftRight32(-1073741824, 31), -1);  // -0.5
  EXPECT_EQ(RoundingShiftRight32(1073741824, 31), 1);    //  0.5
  EXPECT_EQ(RoundingShiftRight32(1073741823, 31), 0);
}

TEST(RoundingShiftRight, IsOddSymmetric) {
  for (int64_t x = -5000; x <= 5000; ++x) {
    for (int s = 1; s < 8; ++s) ASSERT_EQ(RoundingShiftRight(-x, s), -RoundingShiftRight(x, s)) << x << " " << s;
  }
}

TEST(RoundedDiv, TiesAwayFromZeroAllSigns) {
  EXPECT_EQ(RoundedDiv(7, 2), 4);
  EXPECT_EQ(RoundedDiv(-7, 2), -4);
  EXPECT_EQ(RoundedDiv(7, -2), -4);
  EXPECT_EQ(RoundedDiv(-7, -2), 4);
  EXPECT_EQ(RoundedDiv(5, 3), 2);
  EXPECT_EQ(RoundedDiv(4, 3), 1);
  EXPECT_EQ(RoundedDiv(-4, 3), -1);
  EXPECT_EQ(RoundedDiv(-5, 3), -2);
  EXPECT_EQ(RoundedDiv(1, 0), kI64Max);
  EXPECT_EQ(RoundedDiv(-1, 0), kI64Min);
  EXPECT_EQ(RoundedDiv(0, 0), 0);
  EXPECT_EQ(RoundedDiv(kI64Min, -1), kI64Max);
  EXPECT_EQ(RoundedDiv(kI64Max, kI64Max), 1);
  EXPECT_EQ(RoundedDiv(kI64Max, 2), 4611686018427387904);  // (2^63-1)/2 = 2^62 - 0.5
}

TEST(Saturate, Add32And16AtTheLimits) {
  EXPECT_EQ(SatAdd32(INT32_MAX, 1), INT32_MAX);
  EXPECT_EQ(SatAdd32(INT32_MAX - 1, 1), INT32_MAX);
  EXPECT_EQ(SatAdd32(INT32_MAX - 2, 1), INT32_MAX - 1);
  EXPECT_EQ(SatAdd32(INT32_MIN, -1), INT32_MIN);
  EXPECT_EQ(SatAdd32(INT32_MIN + 1, -1), INT32_MIN);
  EXPECT_EQ(SatAdd32(INT32_MAX, INT32_MIN), -1);
  EXPECT_EQ(SatSub32(INT32_MIN, 1), INT32_MIN);
  EXPECT_EQ(SatSub32(0, INT32_MIN), INT32_MAX);
  EXPECT_EQ(SatSub32(-1, INT32_MIN), 2147483647);
  EXPECT_EQ(SatSub32(-2, INT32_MAX), INT32_MIN);
  EXPECT_EQ(SatAdd16(32767, 1), 32767);
  EXPECT_EQ(SatAdd16(32766, 1), 32767);
  EXPECT_EQ(SatAdd16(-32768, -1), -32768);
  EXPECT_EQ(SatAdd16(-32767, -1), -32768);
  EXPECT_EQ(SatSub16(0, -32768), 32767);
  EXPECT_EQ(SatSub16(-1, -32768), 32767);
  EXPECT_EQ(SatSub16(-2, 32767), -32768);
}

TEST(Saturate, U8And64) {
  EXPECT_EQ(SatAddU8(255, 1), 255);
  EXPECT_EQ(SatAddU8(254, 1), 255);
  EXPECT_EQ(SatAddU8(253, 1), 254);
  EXPECT_EQ(SatSubU8(0, 1), 0);
  EXPECT_EQ(SatSubU8(1, 1), 0);
  EXPECT_EQ(SatSubU8(2, 1), 1);
  EXPECT_EQ(SatAdd64(kI64Max, 1), kI64Max);
  EXPECT_EQ(SatAdd64(kI64Max - 1, 1), kI64Max);
  EXPECT_EQ(SatAdd64(kI64Min, -1), kI64Min);
  EXPECT_EQ(SatSub64(kI64Min, 1), kI64Min);
  EXPECT_EQ(SatSub64(0, kI64Min), kI64Max);
  EXPECT_EQ(SatSub64(-1, kI64Min), kI64Max);
  EXPECT_EQ(SaturateCast<int8_t>(128), 127);
  EXPECT_EQ(SaturateCast<int8_t>(-129), -128);
  EXPECT_EQ(SaturateCast<uint16_t>(-1), 0);
  EXPECT_EQ(SaturateCast<uint16_t>(65536), 65535);
  EXPECT_EQ(SaturateCast<uint64_t>(-5), 0u);
  EXPECT_EQ(SaturateCast<uint64_t>(kI64Max), static_cast<uint64_t>(kI64Max));
}

TEST(MulShiftRound64, RoundsAndSaturatesThe128BitProduct) {
  EXPECT_EQ(MulShiftRound64(3, 5, 1), 8);    //  7.5
  EXPECT_EQ(MulShiftRound64(-3, 5, 1), -8);  // -7.5
  EXPECT_EQ(MulShiftRound64(3, 1, 2), 1);    //  0.75
  EXPECT_EQ(MulShiftRound64(-3, 1, 2), -1);
  EXPECT_EQ(MulShiftRound64(-2, 1, 2), -1);  // -0.5
  EXPECT_EQ(MulShiftRound64(2, 1, 2), 1);    //  0.5
  EXPECT_EQ(MulShiftRound64(-1, 1, 2), 0);   // -0.25
  EXPECT_EQ(MulShiftRound64(int64_t{1} << 40, int64_t{1} << 40, 64), 65536);
  EXPECT_EQ(MulShiftRound64(-(int64_t{1} << 40), int64_t{1} << 40, 66), -16384);
  EXPECT_EQ(MulShiftRound64(kI64Max, kI64Max, 0), kI64Max);
  EXPECT_EQ(MulShiftRound64(kI64Max, kI64Min, 0), kI64Min);
  EXPECT_EQ(MulShiftRound64(kI64Min, 1, 0), kI64Min);
  EXPECT_EQ(MulShiftRound64(kI64Min, -1, 0), kI64Max);
  EXPECT_EQ(MulShiftRound64(kI64Min, kI64Min, 126), 1);
  EXPECT_EQ(MulShiftRound64(kI64Max, kI64Max, 126), 1);  // (2^63-1)^2 / 2^126 = 0.99999...
  EXPECT_EQ(MulShiftRound64(0x123456789abcdefLL, 0x10000, 16), 0x123456789abcdefLL);
}

TEST(MultiplyByQuantizedMultiplier, MatchesTheDocumentedScale) {
  constexpr int32_t kHalf = 1 << 30;  // 0.5 in Q0.31
  EXPECT_EQ(MultiplyByQuantizedMultiplier(100, kHalf, 0), 50);
  EXPECT_EQ(MultiplyByQuantizedMultiplier(3, kHalf, 0), 2);    //  1.5
  EXPECT_EQ(MultiplyByQuantizedMultiplier(-3, kHalf, 0), -2);  // -1.5
  EXPECT_EQ(MultiplyByQuantizedMultiplier(1000, kHalf, -2), 125);
  EXPECT_EQ(MultiplyByQuantizedMultiplier(5, kHalf, -1), 1);    //  1.25
  EXPECT_EQ(MultiplyByQuantizedMultiplier(-5, kHalf, -1), -1);  // -1.25
  EXPECT_EQ(MultiplyByQuantizedMultiplier(-6, kHalf, -1), -2);  // -1.5
  EXPECT_EQ(MultiplyByQuantizedMultiplier(7, kHalf, 2), 14);    // 7 * 0.5 * 4
  EXPECT_EQ(MultiplyByQuantizedMultiplier(INT32_MAX, INT32_MAX, 30), INT32_MAX);
  EXPECT_EQ(MultiplyByQuantizedMultiplier(INT32_MIN, INT32_MAX, 30), INT32_MIN);
}

// MulShiftRound64 (128-bit where the target has it) is the portable limb code
// bit for bit: ties, signs, saturation, random operands of every size.
TEST(MulShiftRound64, EqualsThePortableLimbs) {
  const int64_t edge[] = {0, 1, -1, 2, -2, 3, -3, INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1,
                          int64_t{1} << 31, -(int64_t{1} << 31), int64_t{1} << 32, int64_t{3} << 61};
  for (int64_t a : edge) {
    for (int64_t b : edge) {
      for (int shift : {0, 1, 2, 24, 30, 32, 62, 63, 64, 100, 126, 127}) {
        ASSERT_EQ(MulShiftRound64(a, b, shift), MulShiftRound64Portable(a, b, shift)) << a << " " << b << " " << shift;
      }
    }
  }
  Pcg32 rng(99);
  for (int i = 0; i < 200'000; ++i) {
    const int bits_a = static_cast<int>(rng.NextBelow(64)), bits_b = static_cast<int>(rng.NextBelow(64));
    const uint64_t ua = ((uint64_t{rng.NextU32()} << 32) | rng.NextU32()) >> (63 - bits_a);
    const uint64_t ub = ((uint64_t{rng.NextU32()} << 32) | rng.NextU32()) >> (63 - bits_b);
    const int64_t a = static_cast<int64_t>(ua) * (rng.NextBelow(2) ? 1 : -1);
    const int64_t b = static_cast<int64_t>(ub) * (rng.NextBelow(2) ? 1 : -1);
    const int shift = 1 + static_cast<int>(rng.NextBelow(126));
    ASSERT_EQ(MulShiftRound64(a, b, shift), MulShiftRound64Portable(a, b, shift)) << a << " " << b << " " << shift;
  }
  EXPECT_EQ(MulShiftRound64(-3, 1, 1), -2);  // -1.5 -> -2: ties away from zero
  EXPECT_EQ(MulShiftRound64(3, 1, 1), 2);
}

}  // namespace
}  // namespace hpe
