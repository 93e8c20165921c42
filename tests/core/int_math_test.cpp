#include "engine/core/int_math.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/prng.h"

namespace hpe {
namespace {

TEST(Isqrt64, KnownValuesAndLimits) {
  EXPECT_EQ(Isqrt64(0), 0u);
  EXPECT_EQ(Isqrt64(1), 1u);
  EXPECT_EQ(Isqrt64(2), 1u);
  EXPECT_EQ(Isqrt64(3), 1u);
  EXPECT_EQ(Isqrt64(4), 2u);
  EXPECT_EQ(Isqrt64(15), 3u);
  EXPECT_EQ(Isqrt64(16), 4u);
  EXPECT_EQ(Isqrt64(UINT64_MAX), 4294967295u);
  EXPECT_EQ(Isqrt64(18446744065119617025ull), 4294967295u);  // (2^32 - 1)^2
  EXPECT_EQ(Isqrt64(18446744065119617024ull), 4294967294u);
  EXPECT_EQ(Isqrt32(UINT32_MAX), 65535u);
  EXPECT_EQ(IsqrtRound64(2), 1u);   // 1.414
  EXPECT_EQ(IsqrtRound64(3), 2u);   // 1.732
  EXPECT_EQ(IsqrtRound64(6), 2u);   // 2.449
  EXPECT_EQ(IsqrtRound64(7), 3u);   // 2.646
  EXPECT_EQ(IsqrtRound64(12), 3u);  // 3.464
  EXPECT_EQ(IsqrtRound64(13), 4u);  // 3.606
}

TEST(Isqrt64, IsTheFloorEverywhere) {
  for (uint64_t x = 0; x < 70000; ++x) {
    const uint64_t r = Isqrt64(x);
    ASSERT_TRUE(r * r <= x && (r + 1) * (r + 1) > x) << x;
  }
  Pcg32 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const uint64_t x = (static_cast<uint64_t>(rng.NextU32()) << 32) | rng.NextU32();
    const uint64_t r = Isqrt64(x);
    ASSERT_LE(r * r, x);
    ASSERT_TRUE(r == 0xffffffffu || (r + 1) * (r + 1) > x) << x;
  }
}

TEST(ReciprocalQ16, RoundedAndSaturated) {
  EXPECT_EQ(ReciprocalQ16(131072), 32768);  // 1/2
  EXPECT_EQ(ReciprocalQ16(65536), 65536);
  EXPECT_EQ(ReciprocalQ16(3 << 16), 21845);  // 21845.33
  EXPECT_EQ(ReciprocalQ16(-65536), -65536);
  EXPECT_EQ(ReciprocalQ16(-(3 << 16)), -21845);
  EXPECT_EQ(ReciprocalQ16(0), INT32_MAX);
  EXPECT_EQ(ReciprocalQ16(1), INT32_MAX);  // 65536.0 saturates
  EXPECT_EQ(ReciprocalQ16(2), INT32_MAX);  // 32768.0 saturates (max is 32767.99998)
  EXPECT_EQ(ReciprocalQ16(3), 1431655765);
}

TEST(Log2Q16, ExactOnPowersOfTwo) {
  EXPECT_EQ(Log2Q16(0), INT32_MIN);
  EXPECT_EQ(Log2Q16(1), 0);
  EXPECT_EQ(Log2Q16(2), 65536);
  EXPECT_EQ(Log2Q16(1024), 655360);
  EXPECT_EQ(Log2Q16(0x80000000u), 31 << 16);
  EXPECT_EQ(Log2Q16(UINT32_MAX), 2097151);
}

TEST(Log2Q16, WithinTwoStepsOfTheRealValue) {
  Pcg32 rng(11);
  for (int i = 0; i < 20000; ++i) {
    const uint32_t x = 1u + (rng.NextU32() >> rng.NextBelow(31));
    const double want = std::log2(static_cast<double>(x)) * 65536.0;
    ASSERT_NEAR(static_cast<double>(Log2Q16(x)), want, 2.0) << x;
  }
}

TEST(Exp2Q16, KnownValuesAndSaturation) {
  EXPECT_EQ(Exp2Q16(0), 65536u);
  EXPECT_EQ(Exp2Q16(1 << 16), 131072u);
  EXPECT_EQ(Exp2Q16(-(1 << 16)), 32768u);
  EXPECT_EQ(Exp2Q16(15 << 16), 2147483648u);
  EXPECT_EQ(Exp2Q16(16 << 16), UINT32_MAX);
  EXPECT_EQ(Exp2Q16(-(18 << 16)), 0u);
  EXPECT_NEAR(static_cast<double>(Exp2Q16(0x8000)), 92681.9, 1.0);  // sqrt(2)
}

TEST(Exp2Q16, RelativeErrorBelowTwoToTheMinus14) {
  for (int32_t x = -(16 << 16); x < (15 << 16); x += 977) {
    const double want = std::exp2(static_cast<double>(x) / 65536.0) * 65536.0;
    const double got = static_cast<double>(Exp2Q16(x));
    ASSERT_LE(std::fabs(got - want), std::max(1.0, want / 16384.0)) << x;
  }
}

}  // namespace
}  // namespace hpe
