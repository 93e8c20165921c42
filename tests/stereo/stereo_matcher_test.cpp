#include "engine/core/arena.h"
#include "engine/stereo/stereo_matcher.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/stereo/stereo_test_util.h"
#include "tests/support/heap_guard.h"

namespace hpe::stereo {
namespace {

using test::Pair;

WithScratch<StereoMatcher> g_m;  // 2.5 MB: static storage, as the engine wants
WithScratch<StereoMatcher> g_m2;

struct Out {
  std::vector<int16_t> d;
  std::vector<uint8_t> c;
};

Out Match(StereoMatcher& m, const Pair& p, const Rect* roi = nullptr) {
  Out o;
  o.d.assign(static_cast<size_t>(p.w) * p.h, 12345);
  o.c.assign(static_cast<size_t>(p.w) * p.h, 77);
  EXPECT_EQ(m.Compute(p.lv(), p.rv(), ImageView<int16_t>(o.d.data(), p.w, p.h), GrayView(o.c.data(), p.w, p.h), roi),
            Status::kOk);
  return o;
}

MatcherParams Base(CostKind cost) {
  MatcherParams p;
  p.num_disparities = 16;
  p.block_size = 7;
  p.cost = cost;
  return p;
}

class CostTest : public ::testing::TestWithParam<CostKind> {};

TEST_P(CostTest, ShiftedTextureGivesExactDisparity) {
  const int d = 7;
  const Pair p = test::ShiftedPair(80, 40, d, 1);
  MatcherParams mp = Base(GetParam());
  mp.subpixel = false;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  const int r = mp.block_size / 2;
  const int x_first = r + mp.num_disparities - 1;
  int checked = 0;
  for (int y = 0; y < p.h; ++y) {
    for (int x = 0; x < p.w; ++x) {
      const int16_t v = o.d[static_cast<size_t>(y) * p.w + x];
      const bool inside = y >= r && y < p.h - r && x >= x_first && x < p.w - r;
      if (!inside) {
        EXPECT_EQ(v, kInvalidDisparity) << x << "," << y;
        EXPECT_EQ(o.c[static_cast<size_t>(y) * p.w + x], 0);
        continue;
      }
      EXPECT_EQ(v, d * 16) << x << "," << y;
      EXPECT_GT(o.c[static_cast<size_t>(y) * p.w + x], 0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, (p.h - 2 * r) * (p.w - r - x_first));
}

TEST_P(CostTest, HoropterOffsetShiftsTheRange) {
  const int d = 21;
  const Pair p = test::ShiftedPair(96, 32, d, 2);
  MatcherParams mp = Base(GetParam());
  mp.subpixel = false;
  mp.min_disparity = 16;  // searches 16..31
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  const int r = mp.block_size / 2;
  for (int y = r; y < p.h - r; ++y) {
    for (int x = r + 31; x < p.w - r; ++x) EXPECT_EQ(o.d[static_cast<size_t>(y) * p.w + x], d * 16) << x << "," << y;
  }
}

TEST_P(CostTest, SubpixelStaysWithinHalfPixelOnIntegerShift) {
  const Pair p = test::ShiftedPair(80, 40, 9, 3);
  MatcherParams mp = Base(GetParam());
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  for (int y = 3; y < p.h - 3; ++y) {
    for (int x = 3 + 15; x < p.w - 3; ++x) {
      const int16_t v = o.d[static_cast<size_t>(y) * p.w + x];
      ASSERT_NE(v, kInvalidDisparity);
      EXPECT_LE(v - 9 * 16, 8);
      EXPECT_GE(v - 9 * 16, -8);
    }
  }
}

TEST_P(CostTest, LeftRightCheckInvalidatesOcclusions) {
  // Square at disparity 12 on a background at 4: an 8-px occluded strip.
  const Pair p = test::OcclusionPair(96, 64, 4, 12, 40, 79, 16, 47);
  MatcherParams mp = Base(GetParam());
  mp.uniqueness_ratio = 0;
  mp.lr_mode = GetParam() == CostKind::kSad ? LrMode::kFull : LrMode::kWinners;
  int valid_with = 0, valid_without = 0, total = 0;
  for (bool lr : {true, false}) {
    mp.lr_check = lr;
    ASSERT_EQ(g_m.Init(mp), Status::kOk);
    const Out o = Match(g_m, p);
    for (int y = 20; y <= 43; ++y) {
      for (int x = 32; x <= 39; ++x) {
        const bool valid = o.d[static_cast<size_t>(y) * p.w + x] != kInvalidDisparity;
        (lr ? valid_with : valid_without) += valid ? 1 : 0;
        if (lr) ++total;
      }
    }
    if (lr) {
      // Away from the strip, the two planes are found exactly (to +-0.5 px).
      for (int y = 20; y <= 43; ++y) {
        for (int x = 50; x <= 70; ++x) EXPECT_NEAR(o.d[static_cast<size_t>(y) * p.w + x], 12 * 16, 8);
        for (int x = 20; x <= 28; ++x) EXPECT_NEAR(o.d[static_cast<size_t>(y) * p.w + x], 4 * 16, 8);
      }
    }
  }
  EXPECT_EQ(valid_without, total);           // without the check every occluded pixel gets some match
  EXPECT_LE(valid_with * 4, total);          // with it, at least 3/4 of them are refused
}

TEST_P(CostTest, RoiEqualsFullFrameInsideRoi) {
  const Pair p = test::OcclusionPair(128, 80, 5, 13, 50, 95, 20, 60);
  for (int mode = 0; mode < 3; ++mode) {
    const bool lr = mode > 0;
    MatcherParams mp = Base(GetParam());
    mp.num_disparities = 32;
    mp.texture_threshold = GetParam() == CostKind::kSad ? 30 : 0;
    mp.lr_check = lr;
    mp.lr_mode = mode == 2 ? LrMode::kWinners : LrMode::kFull;
    ASSERT_EQ(g_m.Init(mp), Status::kOk);
    const Out full = Match(g_m, p);
    for (const Rect roi : {Rect{40, 10, 50, 40}, Rect{0, 0, 30, 20}, Rect{100, 60, 28, 20}, Rect{0, 0, 128, 80}}) {
      Out part;
      part.d.assign(full.d.size(), 999);
      part.c.assign(full.c.size(), 99);
      ASSERT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(part.d.data(), p.w, p.h),
                            GrayView(part.c.data(), p.w, p.h), &roi),
                Status::kOk);
      for (int y = 0; y < p.h; ++y) {
        for (int x = 0; x < p.w; ++x) {
          const size_t i = static_cast<size_t>(y) * p.w + x;
          const bool in = x >= roi.x && x < roi.x + roi.w && y >= roi.y && y < roi.y + roi.h;
          if (in) {
            ASSERT_EQ(part.d[i], full.d[i]) << x << "," << y << " lr " << lr;
            ASSERT_EQ(part.c[i], full.c[i]) << x << "," << y;
          } else {
            ASSERT_EQ(part.d[i], 999) << "written outside the ROI at " << x << "," << y;
            ASSERT_EQ(part.c[i], 99);
          }
        }
      }
    }
  }
}

// lr_claimants_inside_roi (the pipeline's region around a tracked head):
// only the ROI's own pixels claim right pixels. A pixel x with disparity d
// is checked against the claimants of right pixel x - d, the left pixels
// x - d .. x - d + nd - 1, so pixels at least nd - 1 columns inside the ROI's
// left and right edges are exactly the full frame's; nearer the edges a
// pixel may keep a disparity an outside claimant would have taken (never the
// other way: the claimants inside are the same), and nothing outside the ROI
// is written. The scalar reference and the SIMD kernels agree.
TEST_P(CostTest, RoiWithClaimantsInsideIsTheFullFrameAwayFromItsSides) {
  const Pair p = test::OcclusionPair(160, 80, 5, 13, 60, 110, 20, 60);
  MatcherParams mp = Base(GetParam());
  mp.num_disparities = 16;
  mp.lr_check = true;
  mp.lr_mode = LrMode::kWinners;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out full = Match(g_m, p);
  mp.lr_claimants_inside_roi = true;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  mp.reference_kernels = true;
  ASSERT_EQ(g_m2.Init(mp), Status::kOk);
  const Out whole = Match(g_m, p);
  EXPECT_EQ(whole.d, full.d);  // no ROI: the flag is ignored
  int edge_differences = 0, inner = 0;
  for (const Rect roi : {Rect{40, 10, 90, 50}, Rect{55, 0, 60, 80}}) {
    Out part, ref;
    part.d.assign(full.d.size(), 999);
    part.c.assign(full.c.size(), 99);
    ref = part;
    ASSERT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(part.d.data(), p.w, p.h),
                          GrayView(part.c.data(), p.w, p.h), &roi),
              Status::kOk);
    ASSERT_EQ(g_m2.Compute(p.lv(), p.rv(), ImageView<int16_t>(ref.d.data(), p.w, p.h),
                           GrayView(ref.c.data(), p.w, p.h), &roi),
              Status::kOk);
    EXPECT_EQ(part.d, ref.d);
    EXPECT_EQ(part.c, ref.c);
    for (int y = 0; y < p.h; ++y) {
      for (int x = 0; x < p.w; ++x) {
        const size_t i = static_cast<size_t>(y) * p.w + x;
        const bool in = x >= roi.x && x < roi.x + roi.w && y >= roi.y && y < roi.y + roi.h;
        if (!in) {
          ASSERT_EQ(part.d[i], 999) << "written outside the ROI at " << x << "," << y;
          continue;
        }
        if (x >= roi.x + mp.num_disparities - 1 && x <= roi.x + roi.w - mp.num_disparities) {
          ++inner;
          ASSERT_EQ(part.d[i], full.d[i]) << x << "," << y;
          ASSERT_EQ(part.c[i], full.c[i]) << x << "," << y;
        } else if (part.d[i] != full.d[i]) {
          ++edge_differences;
          EXPECT_EQ(full.d[i], kInvalidDisparity) << "near the edge only refusals are lost, at " << x << "," << y;
        }
      }
    }
  }
  EXPECT_GT(inner, 2000);
  std::printf("[ claimants inside: %d pixels differ near the ROI sides ]\n", edge_differences);
}

TEST_P(CostTest, ReferenceAndSimdMatchersAgree) {
  const Pair p = test::OcclusionPair(120, 72, 3, 17, 30, 90, 10, 50);
  MatcherParams mp = Base(GetParam());
  mp.num_disparities = 48;
  mp.block_size = 9;
  mp.speckle_window = 20;
  mp.subpixel_equiangular = GetParam() == CostKind::kCensus;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  mp.reference_kernels = true;
  ASSERT_EQ(g_m2.Init(mp), Status::kOk);
  EXPECT_STREQ(g_m2.kernel_name(), "scalar");
  const Out a = Match(g_m, p), b = Match(g_m2, p);
  EXPECT_EQ(a.d, b.d);
  EXPECT_EQ(a.c, b.c);
}

// The whole matcher, SIMD against the scalar reference kernels, at every
// disparity count (16..128), with and without the left-right check, over the
// whole frame and in ROI mode; and the matcher really runs the SIMD kernels.
TEST_P(CostTest, ReferenceAndSimdMatchersAgreeAtEveryRangeAndInRoiMode) {
  const Pair p = test::OcclusionPair(200, 48, 2, 21, 60, 150, 8, 40);
  for (int nd = 16; nd <= 128; nd += 16) {
    for (const bool lr : {false, true}) {
      MatcherParams mp = Base(GetParam());
      mp.num_disparities = nd;
      mp.block_size = nd % 32 == 0 ? 9 : 5;
      mp.lr_check = lr;
      ASSERT_EQ(g_m.Init(mp), Status::kOk);
      EXPECT_STRNE(g_m.kernel_name(), "scalar");
      mp.reference_kernels = true;
      ASSERT_EQ(g_m2.Init(mp), Status::kOk);
      ASSERT_STREQ(g_m2.kernel_name(), "scalar");
      const Out a = Match(g_m, p), b = Match(g_m2, p);
      ASSERT_EQ(a.d, b.d) << "nd " << nd << " lr " << lr;
      ASSERT_EQ(a.c, b.c) << "nd " << nd << " lr " << lr;
      const Rect roi{150 - nd / 2, 6, 44, 30};
      const Out ra = Match(g_m, p, &roi), rb = Match(g_m2, p, &roi);
      ASSERT_EQ(ra.d, rb.d) << "ROI, nd " << nd << " lr " << lr;
      ASSERT_EQ(ra.c, rb.c) << "ROI, nd " << nd << " lr " << lr;
    }
  }
}

TEST_P(CostTest, NoHeapDuringCompute) {
  const Pair p = test::ShiftedPair(64, 32, 5, 4);
  MatcherParams mp = Base(GetParam());
  mp.speckle_window = 10;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  std::vector<int16_t> d(static_cast<size_t>(p.w) * p.h);
  std::vector<uint8_t> c(d.size());
  const Rect roi{10, 5, 30, 20};
  hpe::test::HeapGuard guard;
  ASSERT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(d.data(), p.w, p.h), GrayView(c.data(), p.w, p.h)),
            Status::kOk);
  ASSERT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(d.data(), p.w, p.h), GrayView(), &roi), Status::kOk);
  EXPECT_EQ(guard.allocations(), 0) << "StereoMatcher::Compute allocated on the heap";
}

INSTANTIATE_TEST_SUITE_P(Stereo, CostTest, ::testing::Values(CostKind::kSad, CostKind::kCensus),
                         [](const auto& pinfo) { return pinfo.param == CostKind::kSad ? "Sad" : "Census"; });

// The documented smoothing (3x3 binomial [1 2 1]^T [1 2 1], (sum + 8) >> 4,
// replicated borders), written out here independently of the engine.
std::vector<uint8_t> Binomial3x3(const std::vector<uint8_t>& img, int w, int h) {
  std::vector<uint8_t> out(img.size());
  auto at = [&](int x, int y) {
    x = x < 0 ? 0 : (x >= w ? w - 1 : x);
    y = y < 0 ? 0 : (y >= h ? h - 1 : y);
    return static_cast<int>(img[static_cast<size_t>(y) * w + x]);
  };
  constexpr int k[3] = {1, 2, 1};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int s = 0;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) s += k[i] * k[j] * at(x + j - 1, y + i - 1);
      }
      out[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>((s + 8) >> 4);
    }
  }
  return out;
}

// census_smooth (the default) = census of the raw codes of the smoothed pair,
// bit for bit, full frame and ROI, SIMD and scalar kernels.
TEST(StereoMatcher, SmoothedCensusIsCensusOfTheSmoothedPair) {
  const Pair p = test::OcclusionPair(97, 45, 3, 9, 30, 60, 10, 32);
  Pair sm = p;
  sm.left = Binomial3x3(p.left, p.w, p.h);
  sm.right = Binomial3x3(p.right, p.w, p.h);
  ASSERT_NE(sm.left, p.left);
  for (bool reference : {false, true}) {
    MatcherParams mp = Base(CostKind::kCensus);
    mp.reference_kernels = reference;
    EXPECT_TRUE(mp.census_smooth);
    MatcherParams raw = mp;
    raw.census_smooth = false;
    ASSERT_EQ(g_m.Init(mp), Status::kOk);
    ASSERT_EQ(g_m2.Init(raw), Status::kOk);
    const Out a = Match(g_m, p);
    const Out b = Match(g_m2, sm);
    EXPECT_EQ(a.d, b.d);
    EXPECT_EQ(a.c, b.c);
    const Out unsmoothed = Match(g_m2, p);
    EXPECT_NE(a.d, unsmoothed.d);
    const Rect roi{20, 2, 50, 30};
    const Out ra = Match(g_m, p, &roi);
    const Out rb = Match(g_m2, sm, &roi);
    EXPECT_EQ(ra.d, rb.d);
    EXPECT_EQ(ra.c, rb.c);
  }
}

TEST(StereoMatcher, LogPrefilterFindsTheShift) {
  const Pair p = test::ShiftedPair(80, 40, 6, 5);
  MatcherParams mp = Base(CostKind::kSad);
  mp.prefilter = PrefilterKind::kLoG;
  mp.subpixel = false;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  for (int y = 3; y < p.h - 3; ++y) {
    for (int x = 18; x < p.w - 3; ++x) EXPECT_EQ(o.d[static_cast<size_t>(y) * p.w + x], 6 * 16);
  }
}

TEST(StereoMatcher, TextureThresholdRefusesFlatAreas) {
  Pair p = test::ShiftedPair(64, 32, 4, 6);
  for (int y = 0; y < p.h; ++y) {
    for (int x = 30; x < 64; ++x) {
      p.left[static_cast<size_t>(y) * p.w + x] = 128;
      p.right[static_cast<size_t>(y) * p.w + x] = 128;
    }
  }
  MatcherParams mp = Base(CostKind::kSad);
  mp.texture_threshold = 50;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  for (int y = 3; y < p.h - 3; ++y) {
    for (int x = 40; x < 61; ++x) EXPECT_EQ(o.d[static_cast<size_t>(y) * p.w + x], kInvalidDisparity) << x;
    EXPECT_NEAR(o.d[static_cast<size_t>(y) * p.w + 22], 64, 8);
  }
}

TEST(StereoMatcher, SpeckleFilterRemovesSmallIslands) {
  // Background plane at 4 px with a 3x3 patch at 12 px: the patch is a speckle.
  const Pair p = test::OcclusionPair(80, 48, 4, 12, 40, 48, 20, 28);
  MatcherParams mp = Base(CostKind::kSad);
  mp.block_size = 5;
  mp.lr_check = false;
  mp.uniqueness_ratio = 0;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out before = Match(g_m, p);
  int fg_before = 0;
  for (int16_t v : before.d) fg_before += (v != kInvalidDisparity && v > 10 * 16) ? 1 : 0;
  mp.speckle_window = 200;
  mp.speckle_range = 32;
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out after = Match(g_m, p);
  int fg_after = 0, bg_after = 0;
  for (int16_t v : after.d) {
    fg_after += (v != kInvalidDisparity && v > 10 * 16) ? 1 : 0;
    bg_after += (v != kInvalidDisparity && v < 6 * 16) ? 1 : 0;
  }
  EXPECT_GT(fg_before, 40);
  EXPECT_EQ(fg_after, 0);
  EXPECT_GT(bg_after, 1500);
}

TEST(StereoMatcher, BadParamsAreRefused) {
  const MatcherParams ok;
  EXPECT_EQ(ValidateParams(ok), Status::kOk);
  auto refused = [](auto mutate) {
    MatcherParams p;
    mutate(p);
    WithScratch<StereoMatcher>* m = &g_m;
    return m->Init(p) == Status::kInvalidArgument;
  };
  EXPECT_TRUE(refused([](MatcherParams& p) { p.num_disparities = 8; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.num_disparities = 144; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.num_disparities = 40; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.min_disparity = -129; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.min_disparity = 257; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.block_size = 3; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.block_size = 8; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.block_size = 23; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.prefilter_cap = 0; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.prefilter_cap = 32; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.texture_threshold = -1; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.uniqueness_ratio = 101; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.lr_max_diff = 17; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.speckle_window = -1; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.speckle_range = 5000; }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.cost = static_cast<CostKind>(7); }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.prefilter = static_cast<PrefilterKind>(7); }));
  EXPECT_TRUE(refused([](MatcherParams& p) { p.lr_mode = static_cast<LrMode>(2); }));
}

TEST(StereoMatcher, BadInputsAreRefused) {
  static WithScratch<StereoMatcher> fresh;
  const Pair p = test::ShiftedPair(64, 32, 4, 7);
  std::vector<int16_t> d(static_cast<size_t>(p.w) * p.h);
  std::vector<uint8_t> c(d.size());
  const ImageView<int16_t> dv(d.data(), p.w, p.h);
  EXPECT_EQ(fresh.Compute(p.lv(), p.rv(), dv, GrayView()), Status::kNotInitialised);
  ASSERT_EQ(g_m.Init(MatcherParams{}), Status::kOk);
  EXPECT_EQ(g_m.Compute(p.lv(), ConstGrayView(p.right.data(), p.w - 1, p.h), dv, GrayView()),
            Status::kInvalidArgument);
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(d.data(), p.w, p.h - 1), GrayView()),
            Status::kInvalidArgument);
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), dv, GrayView(c.data(), p.w, p.h - 2)), Status::kInvalidArgument);
  EXPECT_EQ(g_m.Compute(ConstGrayView(), p.rv(), dv, GrayView()), Status::kInvalidArgument);
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(d.data(), p.w, p.h - 1, 2 * p.w - 1 + 2), GrayView()),
            Status::kInvalidArgument);  // odd byte stride; also the wrong height
  std::vector<int16_t> padded(static_cast<size_t>(p.w + 3) * p.h);
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(padded.data(), p.w, p.h, 2 * p.w + 5), GrayView()),
            Status::kInvalidArgument);  // odd byte stride
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), ImageView<int16_t>(padded.data(), p.w, p.h, 2 * p.w + 6), GrayView()),
            Status::kOk);  // padded rows are fine
  const Rect outside{50, 0, 20, 10};
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), dv, GrayView(), &outside), Status::kOutOfRange);
  const Rect empty{0, 0, 0, 10};
  EXPECT_EQ(g_m.Compute(p.lv(), p.rv(), dv, GrayView(), &empty), Status::kOutOfRange);
  // Wider than the capacity (the view is never read).
  const ConstGrayView huge(p.left.data(), kMaxImageWidth + 1, 1, kMaxImageWidth + 1);
  EXPECT_EQ(g_m.Compute(huge, huge, ImageView<int16_t>(d.data(), kMaxImageWidth + 1, 1), GrayView()),
            Status::kCapacityExceeded);
}

TEST(StereoMatcher, TooNarrowImageIsAllInvalid) {
  const Pair p = test::ShiftedPair(60, 20, 4, 8);
  MatcherParams mp;  // 64 disparities: no pixel has its whole range inside 60 columns
  ASSERT_EQ(g_m.Init(mp), Status::kOk);
  const Out o = Match(g_m, p);
  for (int16_t v : o.d) EXPECT_EQ(v, kInvalidDisparity);
  for (uint8_t v : o.c) EXPECT_EQ(v, 0);
}

}  // namespace
}  // namespace hpe::stereo

namespace hpe::stereo {
namespace {

TEST(RangeForDepths, CoversTheWorkingDistanceWithTheFewestDisparities) {
  const CameraGeometry g{515 * 16, 90'000, 320 * 16, 240 * 16};  // f = 515 px, B = 90 mm
  MatcherParams p;
  // 0.6 to 4 m: d from 11.6 to 77.25 px, so 0..79 (hpe run's default).
  ASSERT_EQ(RangeForDepths(g, 600, 4000, &p), Status::kOk);
  EXPECT_EQ(p.min_disparity, 0);
  EXPECT_EQ(p.num_disparities, 80);
  EXPECT_EQ(NearestDepthMm(g, p), 587);  // 515 * 90 / 79
  EXPECT_EQ(ValidateParams(p), Status::kOk);
  // 1 to 3 m: 15.45..46.35 px fits 48 from 0.
  ASSERT_EQ(RangeForDepths(g, 1000, 3000, &p), Status::kOk);
  EXPECT_EQ(p.min_disparity, 0);
  EXPECT_EQ(p.num_disparities, 48);
  // 0.5 to 0.7 m: 66.2..92.7 px, 32 disparities from the horopter offset 62.
  ASSERT_EQ(RangeForDepths(g, 500, 700, &p), Status::kOk);
  EXPECT_EQ(p.min_disparity, 62);
  EXPECT_EQ(p.num_disparities, 32);
  EXPECT_LE(p.min_disparity, 515 * 90 / 700);
  EXPECT_GE(p.min_disparity + p.num_disparities - 1, (515 * 90 + 499) / 500);
  // 0.3 m needs 155 px: more than the matcher searches; p unchanged.
  const MatcherParams before = p;
  EXPECT_EQ(RangeForDepths(g, 300, 4000, &p), Status::kOutOfRange);
  EXPECT_EQ(p.num_disparities, before.num_disparities);
  EXPECT_EQ(RangeForDepths(g, 4000, 600, &p), Status::kInvalidArgument);
  EXPECT_EQ(RangeForDepths(CameraGeometry{}, 600, 4000, &p), Status::kInvalidArgument);
}

}  // namespace
}  // namespace hpe::stereo
