// Quality regression on real Middlebury pairs (../shared/data/stereo), and the
// SIMD path against the scalar reference on the same real input. Thresholds
// are measured values plus a small margin (see the table below); the figures
// are printed so a change in quality shows in the log.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/stereo/stereo_matcher.h"
#include "engine/core/crc32.h"
#include "tests/support/golden.h"
#include "tests/support/shared_data.h"
#include "tools/lib/stereo/stereo_eval.h"

namespace hpe::stereo {
namespace {

using tools::stereo::StereoSet;

WithScratch<StereoMatcher> g_m;

// OpenCV 4.6.0 StereoBM on the same pairs, block 9 and disparity range (PREFILTER_XSOBEL, cap 31,
// texture 0, uniqueness 10, disp12MaxDiff 1, speckle 0; single thread), bad-1.0 nonocc with invalid
// pixels counted as bad, measured with hpe-bench-stereo 2026-12-13 (tools/stereo/README.md). Every
// engine figure below must be no worse than these.
constexpr double kStereoBmTsukuba = 0.1263;
constexpr double kStereoBmVenus = 0.1527;
constexpr double kStereoBmTeddy = 0.2687;

// Threshold table version: bump it (and say why here) whenever the figures move.
//   v1 2026-12-13: uniqueness 10, LrMode::kFull default, census of the raw images.
//   v2 2026-12-13: defaults uniqueness 5, LrMode::kWinners, census of 3x3-smoothed images
//                  (hpe-bench-stereo --sweep); thresholds = measured + ~0.002, never above StereoBM.
constexpr int kThresholdVersion = 2;

struct Case {
  const char* set;
  int num_disparities;
  CostKind cost;
  double max_bad1_nonocc;  // measured + margin, <= stereo_bm
  double stereo_bm;        // StereoBM's figure for the set
  LrMode lr_mode = MatcherParams{}.lr_mode;
};

// Engine defaults (MatcherParams{}), block 9; the measured value in the comment (census: of the
// 62-bit code of 2026-12-23; the sparse 32-bit census measures 0.1052, 0.1063, 0.2279 and, with
// LR full, 0.1136, 0.1096, 0.2309).
constexpr Case kCases[] = {
    {"tsukuba", 16, CostKind::kSad, 0.1170, kStereoBmTsukuba},                    // 0.1149
    {"tsukuba", 16, CostKind::kCensus, 0.1070, kStereoBmTsukuba},                 // 0.1048
    {"venus", 32, CostKind::kSad, 0.1380, kStereoBmVenus},                        // 0.1359
    {"venus", 32, CostKind::kCensus, 0.1080, kStereoBmVenus},                     // 0.1059
    {"teddy", 64, CostKind::kSad, 0.2600, kStereoBmTeddy},                        // 0.2583
    {"teddy", 64, CostKind::kCensus, 0.2290, kStereoBmTeddy},                     // 0.2273
    // The same with the full (SVS-style) left-right check.
    {"tsukuba", 16, CostKind::kSad, 0.1250, kStereoBmTsukuba, LrMode::kFull},     // 0.1231
    {"tsukuba", 16, CostKind::kCensus, 0.1150, kStereoBmTsukuba, LrMode::kFull},  // 0.1128
    {"venus", 32, CostKind::kSad, 0.1460, kStereoBmVenus, LrMode::kFull},         // 0.1440
    {"venus", 32, CostKind::kCensus, 0.1110, kStereoBmVenus, LrMode::kFull},      // 0.1093
    {"teddy", 64, CostKind::kSad, 0.2665, kStereoBmTeddy, LrMode::kFull},         // 0.2646
    {"teddy", 64, CostKind::kCensus, 0.2325, kStereoBmTeddy, LrMode::kFull},      // 0.2305
};
static_assert([] {
  for (const Case& c : kCases) {
    if (c.max_bad1_nonocc > c.stereo_bm) return false;
  }
  return true;
}(), "a threshold above StereoBM's figure");

MatcherParams QualityParams(const Case& c) {
  MatcherParams p;
  p.num_disparities = c.num_disparities;
  p.block_size = 9;
  p.cost = c.cost;
  p.lr_mode = c.lr_mode;
  return p;
}

std::vector<int16_t> RunSet(const StereoSet& s, const MatcherParams& p) {
  EXPECT_EQ(g_m.Init(p), Status::kOk);
  std::vector<int16_t> d(static_cast<size_t>(s.left.width) * s.left.height);
  const ConstGrayView lv(s.left.pixels.data(), s.left.width, s.left.height);
  const ConstGrayView rv(s.right.pixels.data(), s.right.width, s.right.height);
  EXPECT_EQ(g_m.Compute(lv, rv, ImageView<int16_t>(d.data(), s.left.width, s.left.height), GrayView()),
            Status::kOk);
  return d;
}

class Quality : public ::testing::TestWithParam<Case> {};

TEST_P(Quality, BadPixelRateNonocc) {
  const Case& c = GetParam();
  const std::string rel = std::string("stereo/") + c.set + "/left.pgm";
  HPE_REQUIRE_SHARED_DATA(rel);
  StereoSet s;
  std::string err;
  ASSERT_TRUE(tools::stereo::LoadStereoSet(hpe::test::SharedData(std::string("stereo/") + c.set), c.set, &s, &err))
      << err;
  const std::vector<int16_t> d = RunSet(s, QualityParams(c));
  const auto b1 = tools::stereo::EvaluateBad(d, kInvalidDisparity, s, s.mask_nonocc, 1.0);
  const auto b2 = tools::stereo::EvaluateBad(d, kInvalidDisparity, s, s.mask_nonocc, 2.0);
  std::printf("[quality v%d] %s %s lr %s D=%d: bad1.0 nonocc %.4f (StereoBM %.4f), bad2.0 nonocc %.4f, density %.3f\n",
              kThresholdVersion, c.set, c.cost == CostKind::kSad ? "sad" : "census",
              c.lr_mode == LrMode::kFull ? "full" : "winners", c.num_disparities, b1.rate(), c.stereo_bm, b2.rate(),
              b1.density());
  EXPECT_LE(b1.rate(), c.stereo_bm) << "worse than OpenCV StereoBM";
  EXPECT_LE(b1.rate(), c.max_bad1_nonocc);
}

INSTANTIATE_TEST_SUITE_P(Stereo, Quality, ::testing::ValuesIn(kCases), [](const auto& pinfo) {
  return std::string(pinfo.param.set) + (pinfo.param.cost == CostKind::kSad ? "Sad" : "Census") +
         (pinfo.param.lr_mode == LrMode::kFull ? "LrFull" : "");
});

TEST(StereoRealPair, SimdEqualsScalarReference) {
  HPE_REQUIRE_SHARED_DATA("stereo/tsukuba/left.pgm");
  StereoSet s;
  std::string err;
  ASSERT_TRUE(tools::stereo::LoadStereoSet(hpe::test::SharedData("stereo/tsukuba"), "tsukuba", &s, &err)) << err;
  for (CostKind cost : {CostKind::kSad, CostKind::kCensus}) {
    MatcherParams p;
    p.num_disparities = 32;
    p.cost = cost;
    p.texture_threshold = 20;
    p.speckle_window = 50;
    const std::vector<int16_t> simd = RunSet(s, p);
    p.reference_kernels = true;
    const std::vector<int16_t> ref = RunSet(s, p);
    EXPECT_EQ(simd, ref);
  }
}

}  // namespace
}  // namespace hpe::stereo

namespace hpe::stereo {
namespace {

// Same input bytes -> same output bytes on x86-64, aarch64 and armhf: CRC-32 of
// the disparity and confidence images of real pairs, against a golden file
// recorded on the host (HPE_GOLDEN_RECORD=1 ctest --preset host -R CrossArch).
TEST(StereoCrossArch, RealPairOutputHashes) {
  HPE_REQUIRE_SHARED_DATA("stereo/tsukuba/left.pgm");
  HPE_REQUIRE_SHARED_DATA("stereo/teddy/left.pgm");
  std::vector<int64_t> hashes;
  for (const char* set : {"tsukuba", "teddy"}) {
    StereoSet s;
    std::string err;
    ASSERT_TRUE(tools::stereo::LoadStereoSet(hpe::test::SharedData(std::string("stereo/") + set), set, &s, &err))
        << err;
    const int w = s.left.width, h = s.left.height;
    for (int variant = 0; variant < 4; ++variant) {
      MatcherParams p;
      p.num_disparities = 48;
      p.cost = variant % 2 ? CostKind::kCensus : CostKind::kSad;
      p.lr_mode = variant / 2 ? LrMode::kWinners : LrMode::kFull;
      p.texture_threshold = 10;
      p.speckle_window = 40;
      ASSERT_EQ(g_m.Init(p), Status::kOk);
      std::vector<int16_t> d(static_cast<size_t>(w) * h);
      std::vector<uint8_t> c(d.size());
      ASSERT_EQ(g_m.Compute(ConstGrayView(s.left.pixels.data(), w, h), ConstGrayView(s.right.pixels.data(), w, h),
                            ImageView<int16_t>(d.data(), w, h), GrayView(c.data(), w, h)),
                Status::kOk);
      std::vector<uint8_t> bytes;
      for (int16_t v : d) {
        bytes.push_back(static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xffu));
        bytes.push_back(static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8));
      }
      hashes.push_back(Crc32(bytes));
      hashes.push_back(Crc32(c));
    }
  }
  EXPECT_TRUE(hpe::test::MatchesGolden("stereo/matcher_real_pairs_crc", hashes,
                                       "tests/stereo/stereo_quality_test.cpp StereoCrossArch"));
}

}  // namespace
}  // namespace hpe::stereo
