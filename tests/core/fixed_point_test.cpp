#include "engine/core/fixed_point.h"

#include <gtest/gtest.h>

namespace hpe {
namespace {

TEST(Q1_15, LimitsAndOneStep) {
  EXPECT_EQ(Q1_15::Max().raw(), 32767);
  EXPECT_EQ(Q1_15::Min().raw(), -32768);
  EXPECT_EQ(Q1_15::Epsilon().raw(), 1);
  EXPECT_EQ((Q1_15::Max() - Q1_15::Epsilon()).raw(), 32766);
  EXPECT_EQ((Q1_15::Min() + Q1_15::Epsilon()).raw(), -32767);
  EXPECT_EQ((Q1_15::Max() + Q1_15::Epsilon()).raw(), 32767);   // saturates
  EXPECT_EQ((Q1_15::Min() - Q1_15::Epsilon()).raw(), -32768);  // saturates
  EXPECT_EQ((-Q1_15::Min()).raw(), 32767);                     // -(-1) saturates to 1 - 2^-15
  EXPECT_EQ((-Q1_15::Max()).raw(), -32767);
  EXPECT_EQ(Q1_15::FromInt(1).raw(), 32767);  // 1.0 is not representable: saturates
  EXPECT_EQ(Q1_15::FromInt(-1).raw(), -32768);
  EXPECT_EQ(Q1_15::FromInt(0).raw(), 0);
}

TEST(Q1_15, FromRatioRoundsNegativesAwayFromZero) {
  EXPECT_EQ(Q1_15::FromRatio(1, 2).raw(), 16384);
  EXPECT_EQ(Q1_15::FromRatio(-1, 2).raw(), -16384);
  EXPECT_EQ(Q1_15::FromRatio(1, 3).raw(), 10923);   // 10922.67
  EXPECT_EQ(Q1_15::FromRatio(-1, 3).raw(), -10923);
  EXPECT_EQ(Q1_15::FromRatio(1, 65536).raw(), 1);   // 0.5 step: tie, away from zero
  EXPECT_EQ(Q1_15::FromRatio(-1, 65536).raw(), -1);
  EXPECT_EQ(Q1_15::FromRatio(1, 131072).raw(), 0);  // 0.25 step
  EXPECT_EQ(Q1_15::FromRatio(-1, 131072).raw(), 0);
  EXPECT_EQ(Q1_15::FromRatio(3, 2).raw(), 32767);   // saturates
  EXPECT_EQ(Q1_15::FromRatio(-3, 2).raw(), -32768);
}

TEST(Q1_15, MultiplyRoundsAndSaturates) {
  EXPECT_EQ((Q1_15::Min() * Q1_15::Min()).raw(), 32767);  // (-1)(-1) = 1 saturates
  EXPECT_EQ((Q1_15::Min() * Q1_15::Max()).raw(), -32767);
  EXPECT_EQ((Q1_15::FromRaw(16384) * Q1_15::FromRaw(16384)).raw(), 8192);
  EXPECT_EQ((Q1_15::Epsilon() * Q1_15::Epsilon()).raw(), 0);
  EXPECT_EQ((Q1_15::FromRaw(1) * Q1_15::FromRaw(16384)).raw(), 1);     //  0.5 step
  EXPECT_EQ((Q1_15::FromRaw(-1) * Q1_15::FromRaw(16384)).raw(), -1);   // -0.5 step
  EXPECT_EQ((Q1_15::FromRaw(3) * Q1_15::FromRaw(16384)).raw(), 2);     //  1.5 steps
  EXPECT_EQ((Q1_15::FromRaw(-3) * Q1_15::FromRaw(16384)).raw(), -2);   // -1.5 steps
  EXPECT_EQ((Q1_15::FromRaw(-5) * Q1_15::FromRaw(8192)).raw(), -1);    // -1.25 steps
}

TEST(Q16_16, IntegerRangeAndConversions) {
  EXPECT_EQ(Q16_16::FromInt(32767).raw(), 2147418112);
  EXPECT_EQ(Q16_16::FromInt(32768).raw(), INT32_MAX);
  EXPECT_EQ(Q16_16::FromInt(-32768).raw(), INT32_MIN);
  EXPECT_EQ(Q16_16::FromInt(-32769).raw(), INT32_MIN);
  EXPECT_EQ(Q16_16::FromRaw(0x18000).RoundToInt(), 2);    //  1.5
  EXPECT_EQ(Q16_16::FromRaw(-0x18000).RoundToInt(), -2);  // -1.5
  EXPECT_EQ(Q16_16::FromRaw(-0x8000).RoundToInt(), -1);   // -0.5
  EXPECT_EQ(Q16_16::FromRaw(0x7fff).RoundToInt(), 0);
  EXPECT_EQ(Q16_16::FromRaw(-0x7fff).RoundToInt(), 0);
  EXPECT_EQ(Q16_16::FromRaw(-0x8000).FloorToInt(), -1);
  EXPECT_EQ(Q16_16::FromRaw(0x18000).FloorToInt(), 1);
  EXPECT_EQ(Q16_16::Max().RoundToInt(), 32768);
  EXPECT_EQ(Q16_16::Min().RoundToInt(), -32768);
}

TEST(Q16_16, DivisionRoundsAndSaturates) {
  EXPECT_EQ((Q16_16::FromInt(1) / Q16_16::FromInt(3)).raw(), 21845);   // 21845.33
  EXPECT_EQ((Q16_16::FromInt(-2) / Q16_16::FromInt(3)).raw(), -43691);  // -43690.67
  EXPECT_EQ((Q16_16::FromInt(1) / Q16_16::FromRaw(0)).raw(), INT32_MAX);
  EXPECT_EQ((Q16_16::FromInt(-1) / Q16_16::FromRaw(0)).raw(), INT32_MIN);
  EXPECT_EQ((Q16_16::FromInt(30000) / Q16_16::FromRatio(1, 2)).raw(), INT32_MAX);
  EXPECT_EQ((Q16_16::FromInt(-30000) / Q16_16::FromRatio(1, 2)).raw(), INT32_MIN);
  EXPECT_EQ((Q16_16::FromRaw(1) / Q16_16::FromInt(2)).raw(), 1);    //  0.5 step
  EXPECT_EQ((Q16_16::FromRaw(-1) / Q16_16::FromInt(2)).raw(), -1);  // -0.5 step
}

TEST(FixedConvert, RoundsWhenBitsDropSaturatesAlways) {
  EXPECT_EQ(Q16_16::FromRaw(0x18000).As<Q8_8>().raw(), 384);
  EXPECT_EQ(Q16_16::FromRaw(1).As<Q8_8>().raw(), 0);
  EXPECT_EQ(Q16_16::FromRaw(128).As<Q8_8>().raw(), 1);     //  0.5 step
  EXPECT_EQ(Q16_16::FromRaw(-128).As<Q8_8>().raw(), -1);   // -0.5 step
  EXPECT_EQ(Q16_16::FromRaw(-127).As<Q8_8>().raw(), 0);
  EXPECT_EQ(Q16_16::FromRaw(-129).As<Q8_8>().raw(), -1);
  EXPECT_EQ(Q16_16::FromInt(200).As<Q8_8>().raw(), 32767);  // saturates
  EXPECT_EQ(Q16_16::FromInt(-200).As<Q8_8>().raw(), -32768);
  EXPECT_EQ(Q8_8::Max().As<Q1_15>().raw(), 32767);
  EXPECT_EQ(Q1_15::Min().As<Q16_16>().raw(), -65536);
  EXPECT_EQ(Q1_15::Max().As<Q1_31>().raw(), 2147418112);
}

TEST(AngleQ8, ThesisRange) {
  EXPECT_EQ(AngleQ8::FromRatio(90, 1).raw(), 23040);
  EXPECT_EQ(AngleQ8::FromRatio(-90, 1).raw(), -23040);
  EXPECT_EQ(AngleQ8::FromInt(200).raw(), 32767);
  EXPECT_EQ(AngleQ8::FromRatio(-1, 512).raw(), -1);  // -0.5 step
  EXPECT_EQ(AngleQ8::FromRatio(1, 1024).raw(), 0);
}

TEST(Q32_32, WideProductsThroughThe128BitPath) {
  EXPECT_EQ((Q32_32::FromInt(3) * Q32_32::FromRatio(1, 2)).raw(), 6442450944);
  EXPECT_EQ((Q32_32::FromInt(-3) * Q32_32::FromRatio(1, 2)).raw(), -6442450944);
  EXPECT_EQ((Q32_32::FromInt(2147483647) * Q32_32::FromInt(2)).raw(), INT64_MAX);
  EXPECT_EQ((Q32_32::FromInt(-2147483647) * Q32_32::FromInt(2)).raw(), INT64_MIN);
  EXPECT_EQ((Q32_32::Epsilon() * Q32_32::FromRatio(1, 2)).raw(), 1);
  EXPECT_EQ((-Q32_32::Epsilon() * Q32_32::FromRatio(1, 2)).raw(), -1);
  EXPECT_EQ((Q32_32::Max() + Q32_32::Epsilon()).raw(), INT64_MAX);
  EXPECT_EQ((Q32_32::Min() - Q32_32::Epsilon()).raw(), INT64_MIN);
}

TEST(MulAs, MixedFormats) {
  EXPECT_EQ(MulAs<Q16_16>(Q1_15::FromRatio(1, 2), Q16_16::FromInt(3)).raw(), 98304);
  EXPECT_EQ(MulAs<Q16_16>(Q1_15::FromRatio(-1, 2), Q16_16::FromInt(3)).raw(), -98304);
  EXPECT_EQ(MulAs<Q8_8>(Q16_16::FromInt(100), Q16_16::FromInt(2)).raw(), 32767);
  EXPECT_EQ(MulAs<Q8_8>(Q16_16::FromRaw(1), Q16_16::FromRaw(32768)).raw(), 0);
}

static_assert(Q1_15::kIntBits == 0 && Q8_8::kIntBits == 7 && Q16_16::kIntBits == 15);
static_assert((Q16_16::FromInt(2) * Q16_16::FromInt(3)).raw() == 6 << 16, "usable in constant expressions");

}  // namespace
}  // namespace hpe
