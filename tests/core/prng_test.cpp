#include "engine/core/prng.h"

#include <gtest/gtest.h>

#include <array>

namespace hpe {
namespace {

// The reference sequence of pcg32_srandom(42, 54) printed by the PCG
// authors' pcg32-demo.
TEST(Pcg32, MatchesThePcgReferenceSequence) {
  Pcg32 rng(42, 54);
  const uint32_t want[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (uint32_t w : want) EXPECT_EQ(rng.NextU32(), w);
}

TEST(Pcg32, SameSeedSameSequenceOtherSeedOther) {
  Pcg32 a(1234), b(1234), c(1235);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint32_t x = a.NextU32();
    ASSERT_EQ(x, b.NextU32());
    differ += x != c.NextU32();
  }
  EXPECT_GT(differ, 990);
}

TEST(Pcg32, NextBelowStaysInRangeAndCoversIt) {
  Pcg32 rng(99);
  std::array<int, 7> hist{};
  for (int i = 0; i < 70000; ++i) {
    const uint32_t v = rng.NextBelow(7);
    ASSERT_LT(v, 7u);
    ++hist[v];
  }
  for (int h : hist) EXPECT_NEAR(h, 10000, 500);  // > 5 sigma
  EXPECT_EQ(rng.NextBelow(0), 0u);
  EXPECT_EQ(rng.NextBelow(1), 0u);
}

TEST(Pcg32, NextInRangeIsInclusive) {
  Pcg32 rng(5);
  bool lo = false, hi = false;
  for (int i = 0; i < 2000; ++i) {
    const int32_t v = rng.NextInRange(-3, 3);
    ASSERT_GE(v, -3);
    ASSERT_LE(v, 3);
    lo |= v == -3;
    hi |= v == 3;
  }
  EXPECT_TRUE(lo && hi);
  EXPECT_EQ(rng.NextInRange(10, 2), 10);
  const int32_t full = rng.NextInRange(INT32_MIN, INT32_MAX);
  (void)full;  // any value; must not overflow (UBSan)
}

}  // namespace
}  // namespace hpe
