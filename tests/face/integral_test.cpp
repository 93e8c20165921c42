// Integral images and the pyramid resize (engine/face/integral_image.h,
// detect_resize.h): exact values.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "engine/core/prng.h"

#include "engine/face/detect_resize.h"
#include "engine/face/integral_image.h"

namespace hpe::face {
namespace {

IntegralImage g_ii;

// The SIMD row twin against the scalar reference: every length 1..70 and a
// full row of 255s, above rows near the integrals' largest values.
TEST(Integral, RowTwinMatchesTheReference) {
  Pcg32 rng(2024);
  for (int w : [] {
         std::vector<int> v;
         for (int i = 1; i <= 70; ++i) v.push_back(i);
         v.push_back(kMaxImageWidth);
         return v;
       }()) {
    for (int round = 0; round < 4; ++round) {
      std::vector<uint8_t> src(static_cast<size_t>(w));
      for (auto& v : src) v = static_cast<uint8_t>(round == 0 ? 255 : rng.NextBelow(256));
      std::vector<uint32_t> above_sum(static_cast<size_t>(w) + 1);
      std::vector<uint64_t> above_sq(static_cast<size_t>(w) + 1);
      for (int x = 0; x <= w; ++x) {
        above_sum[static_cast<size_t>(x)] = (1u << 27) - 1 - rng.NextBelow(1u << 20);
        above_sq[static_cast<size_t>(x)] = (uint64_t{1} << 35) - 1 - rng.NextBelow(1u << 30);
      }
      std::vector<uint32_t> s0(static_cast<size_t>(w) + 2, 7), s1(static_cast<size_t>(w) + 2, 7);
      std::vector<uint64_t> q0(static_cast<size_t>(w) + 2, 7), q1(static_cast<size_t>(w) + 2, 7);
      kernels::scalar::IntegralRow(src.data(), w, above_sum.data(), above_sq.data(), s0.data(), q0.data());
      kernels::SimdIntegralRow()(src.data(), w, above_sum.data(), above_sq.data(), s1.data(), q1.data());
      ASSERT_EQ(s0, s1) << "w " << w;
      ASSERT_EQ(q0, q1) << "w " << w;
      uint64_t rs = 0, rq = 0;
      for (int x = 0; x < w; ++x) {
        rs += src[static_cast<size_t>(x)];
        rq += uint64_t{src[static_cast<size_t>(x)]} * src[static_cast<size_t>(x)];
        ASSERT_EQ(s0[static_cast<size_t>(x) + 1], above_sum[static_cast<size_t>(x) + 1] + rs);
        ASSERT_EQ(q0[static_cast<size_t>(x) + 1], above_sq[static_cast<size_t>(x) + 1] + rq);
      }
      ASSERT_EQ(s0[0], 7u);
      ASSERT_EQ(s0[static_cast<size_t>(w) + 1], 7u);
    }
  }
}

TEST(Integral, ExactValuesSmallImage) {
  const uint8_t px[6] = {1, 2, 3, 4, 5, 6};  // 3 x 2
  ASSERT_EQ(ComputeIntegral(ConstGrayView(px, 3, 2), &g_ii), Status::kOk);
  EXPECT_EQ(g_ii.width, 3);
  EXPECT_EQ(g_ii.height, 2);
  const uint32_t sum[3][4] = {{0, 0, 0, 0}, {0, 1, 3, 6}, {0, 5, 12, 21}};
  const uint64_t sq[3][4] = {{0, 0, 0, 0}, {0, 1, 5, 14}, {0, 17, 46, 91}};
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(g_ii.sum[y * kIntegralStride + x], sum[y][x]) << x << "," << y;
      EXPECT_EQ(g_ii.sqsum[y * kIntegralStride + x], sq[y][x]) << x << "," << y;
    }
  }
  EXPECT_EQ(RectSum(g_ii, 1, 0, 2, 2), 2u + 3 + 5 + 6);
  EXPECT_EQ(RectSqSum(g_ii, 1, 1, 2, 1), 25u + 36);
}

TEST(Integral, StrideAndFullSizeMaximum) {
  static uint8_t img[kMaxImageWidth * kMaxImageHeight];
  for (auto& p : img) p = 255;
  ASSERT_EQ(ComputeIntegral(ConstGrayView(img, kMaxImageWidth, kMaxImageHeight), &g_ii), Status::kOk);
  const uint64_t n = static_cast<uint64_t>(kMaxImageWidth) * kMaxImageHeight;
  EXPECT_EQ(g_ii.sum[static_cast<size_t>(kMaxImageHeight) * kIntegralStride + kMaxImageWidth], n * 255);
  EXPECT_EQ(g_ii.sqsum[static_cast<size_t>(kMaxImageHeight) * kIntegralStride + kMaxImageWidth], n * 255 * 255);
  // A view with padding (stride 5 for width 3).
  const uint8_t padded[10] = {1, 2, 3, 99, 99, 4, 5, 6, 99, 99};
  ASSERT_EQ(ComputeIntegral(ConstGrayView(padded, 3, 2, 5), &g_ii), Status::kOk);
  EXPECT_EQ(g_ii.sum[2 * kIntegralStride + 3], 21u);
}

TEST(Integral, RefusesBadInput) {
  static uint8_t img[(kMaxImageWidth + 1) * 2];
  EXPECT_EQ(ComputeIntegral(ConstGrayView(img, kMaxImageWidth + 1, 2), &g_ii), Status::kCapacityExceeded);
  EXPECT_EQ(ComputeIntegral(ConstGrayView(), &g_ii), Status::kInvalidArgument);
  EXPECT_EQ(ComputeIntegral(ConstGrayView(img, 2, 2), nullptr), Status::kInvalidArgument);
}

TEST(Resize, SameSizeIsCopyAndHalvingInterpolates) {
  const uint8_t src[4] = {0, 100, 200, 255};
  uint8_t dst[4] = {};
  ASSERT_EQ(ResizeBilinearU8(ConstGrayView(src, 4, 1), GrayView(dst, 4, 1)), Status::kOk);
  EXPECT_EQ(dst[0], 0);
  EXPECT_EQ(dst[3], 255);
  // sx = 0.5 and 2.5: (0 + 100) / 2 and (200 + 255) / 2 = 227.5 -> 228.
  ASSERT_EQ(ResizeBilinearU8(ConstGrayView(src, 4, 1), GrayView(dst, 2, 1)), Status::kOk);
  EXPECT_EQ(dst[0], 50);
  EXPECT_EQ(dst[1], 228);
  // Upscale: edges clamp, sx = -0.25 -> pixel 0.
  uint8_t up[8] = {};
  ASSERT_EQ(ResizeBilinearU8(ConstGrayView(src, 4, 1), GrayView(up, 8, 1)), Status::kOk);
  EXPECT_EQ(up[0], 0);
  EXPECT_EQ(up[7], 255);
  EXPECT_EQ(up[1], 25);  // sx = 0.25: 0.75 * 0 + 0.25 * 100
}

TEST(Resize, ConstantStaysConstant) {
  static uint8_t src[100 * 80], dst[73 * 59];
  for (auto& p : src) p = 77;
  ASSERT_EQ(ResizeBilinearU8(ConstGrayView(src, 100, 80), GrayView(dst, 73, 59)), Status::kOk);
  for (uint8_t p : dst) ASSERT_EQ(p, 77);
  EXPECT_EQ(ResizeBilinearU8(ConstGrayView(), GrayView(dst, 73, 59)), Status::kInvalidArgument);
}

}  // namespace
}  // namespace hpe::face

#include "engine/core/int_math.h"
#include "engine/core/prng.h"
#include "engine/face/detect.h"

namespace hpe::face {
namespace {

// Both ways of the fast square root (and the one this target uses) against
// the bit-by-bit reference.
TEST(CascadeIsqrt, FastSquareRootEqualsReference) {
  for (uint32_t (*f)(uint64_t) : {IsqrtFast64, IsqrtFast64Newton, IsqrtFast64Search}) {
    for (uint64_t x = 0; x < 70000; ++x) ASSERT_EQ(f(x), Isqrt64(x)) << x;
    for (uint64_t r = 1; r < (uint64_t{1} << 31); r = r * 3 + 1) {
      for (const uint64_t x : {r * r - 1, r * r, r * r + 1, r * r + 2 * r, r * r + 2 * r + 1}) {
        if (x < (uint64_t{1} << 62)) {
          ASSERT_EQ(f(x), Isqrt64(x)) << x;
        }
      }
    }
    // Every square and its neighbours near each power of two (the table's ends).
    for (int e = 6; e <= 30; ++e) {
      for (uint64_t r = (uint64_t{1} << e) - 40; r <= (uint64_t{1} << e) + 40; ++r) {
        for (const uint64_t x : {r * r - 1, r * r, r * r + 2 * r}) {
          if (x < (uint64_t{1} << 62)) ASSERT_EQ(f(x), Isqrt64(x)) << x;
        }
      }
    }
    Pcg32 rng(7);
    for (int i = 0; i < 200000; ++i) {
      const uint64_t x = ((static_cast<uint64_t>(rng.NextU32()) << 32) | rng.NextU32()) >> rng.NextBelow(64);
      ASSERT_EQ(f(x), Isqrt64(x)) << x;
    }
    EXPECT_EQ(f(UINT64_MAX), Isqrt64(UINT64_MAX));
  }
}

}  // namespace
}  // namespace hpe::face
