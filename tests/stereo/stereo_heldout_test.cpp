// Quality on the Middlebury pairs that no parameter was tuned on (the
// defaults were swept on tsukuba, venus and teddy: stereo_quality_test.cpp):
// sawtooth, barn1, barn2, bull, poster, map (2001) and art (2005). Bad-1.0
// (invalid counted bad) over every pixel with known ground truth (these sets
// have no occlusion masks), engine defaults, block 9. Thresholds: the first
// measurement (2026-12-23, table below) plus 0.002. Where OpenCV is built in
// (host), StereoBM runs on the same pair at equal settings in the same test
// (x-Sobel cap 31, block 9, the same range, texture 0, uniqueness 5, LR max
// diff 1, no speckle filter), and the engine's census must not be worse (by
// more than 0.0005: on sawtooth they tie). The engine's SAD is 0.0004-0.0015
// worse than StereoBM's on these pairs.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/stereo/stereo_matcher.h"
#include "tests/support/shared_data.h"
#include "tools/lib/stereo/stereo_eval.h"

#if HPE_HELDOUT_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

namespace hpe::stereo {
namespace {

WithScratch<StereoMatcher> g_m;

struct HeldOut {
  const char* set;
  int nd;
  double max_sad, max_census;  // measured + 0.002
};

// Measured 2026-12-23 (engine defaults, block 9), bad-1.0 known GT: sad / census / StereoBM at equal settings.
// The census of then had 62-bit codes; the sparse 32-bit census (2026-12-24) measures sawtooth 0.1559,
// barn1 0.1533, barn2 0.1595, bull 0.1313, poster 0.1717, map 0.2306, art 0.4745: the thresholds stay.
constexpr HeldOut kSets[] = {
    {"sawtooth", 32, 0.1583, 0.1579},  // 0.1563 / 0.1559 / 0.1559
    {"barn1", 32, 0.1650, 0.1550},     // 0.1630 / 0.1530 / 0.1619
    {"barn2", 32, 0.1817, 0.1614},     // 0.1797 / 0.1594 / 0.1788
    {"bull", 32, 0.1417, 0.1333},      // 0.1397 / 0.1313 / 0.1393
    {"poster", 32, 0.1938, 0.1736},    // 0.1918 / 0.1716 / 0.1903
    {"map", 32, 0.2375, 0.2326},       // 0.2355 / 0.2306 / 0.2345
    {"art", 80, 0.4895, 0.4763},       // 0.4875 / 0.4743 / 0.4866
};

std::vector<int16_t> RunEngine(const tools::stereo::StereoSet& s, int nd, CostKind cost) {
  MatcherParams p;
  p.num_disparities = nd;
  p.block_size = 9;
  p.cost = cost;
  EXPECT_EQ(g_m.Init(p), Status::kOk);
  std::vector<int16_t> d(static_cast<size_t>(s.left.width) * s.left.height);
  EXPECT_EQ(g_m.Compute(ConstGrayView(s.left.pixels.data(), s.left.width, s.left.height),
                        ConstGrayView(s.right.pixels.data(), s.right.width, s.right.height),
                        ImageView<int16_t>(d.data(), s.left.width, s.left.height), GrayView()),
            Status::kOk);
  return d;
}

#if HPE_HELDOUT_OPENCV
std::vector<int16_t> RunStereoBm(const tools::stereo::StereoSet& s, int nd) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(nd, 9);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterCap(31);
  bm->setTextureThreshold(0);
  bm->setUniquenessRatio(MatcherParams{}.uniqueness_ratio);
  bm->setDisp12MaxDiff(MatcherParams{}.lr_max_diff);
  bm->setSpeckleWindowSize(0);
  bm->setMinDisparity(0);
  cv::setNumThreads(1);
  const cv::Mat l(s.left.height, s.left.width, CV_8UC1, const_cast<uint8_t*>(s.left.pixels.data()));
  const cv::Mat r(s.right.height, s.right.width, CV_8UC1, const_cast<uint8_t*>(s.right.pixels.data()));
  cv::Mat out;
  bm->compute(l, r, out);
  std::vector<int16_t> d(static_cast<size_t>(s.left.width) * s.left.height);
  for (int y = 0; y < s.left.height; ++y)
    for (int x = 0; x < s.left.width; ++x) {
      const int16_t v = out.at<int16_t>(y, x);
      d[static_cast<size_t>(y) * s.left.width + x] = v < 0 ? kInvalidDisparity : v;
    }
  return d;
}
#endif

class StereoHeldOut : public ::testing::TestWithParam<HeldOut> {};

TEST_P(StereoHeldOut, BadPixelRateOnAPairNeverTunedOn) {
  const HeldOut& c = GetParam();
  const std::string dir = std::string("stereo/") + c.set;
  HPE_REQUIRE_SHARED_DATA(dir + "/left.pgm");
  tools::stereo::StereoSet s;
  std::string err;
  ASSERT_TRUE(tools::stereo::LoadStereoSet(hpe::test::SharedData(dir), c.set, &s, &err)) << err;
  const auto rate = [&](const std::vector<int16_t>& d) {
    return tools::stereo::EvaluateBad(d, kInvalidDisparity, s, s.mask_all, 1.0).rate();
  };
  const double sad = rate(RunEngine(s, c.nd, CostKind::kSad));
  const double census = rate(RunEngine(s, c.nd, CostKind::kCensus));
  double bm = -1;
#if HPE_HELDOUT_OPENCV
  bm = rate(RunStereoBm(s, c.nd));
#endif
  std::printf("[held-out] %s D=%d: bad1.0 known-GT sad %.4f census %.4f StereoBM %.4f\n", c.set, c.nd, sad, census,
              bm);
  EXPECT_LE(sad, c.max_sad);
  EXPECT_LE(census, c.max_census);
  // Census is the better cost on 6 of the 7; on sawtooth the two tie (0.15588 and 0.15585).
  if (bm >= 0) EXPECT_LE(census, bm + 0.0005) << "census worse than OpenCV StereoBM at equal settings";
}

INSTANTIATE_TEST_SUITE_P(Stereo, StereoHeldOut, ::testing::ValuesIn(kSets),
                         [](const auto& info) { return std::string(info.param.set); });

}  // namespace
}  // namespace hpe::stereo
