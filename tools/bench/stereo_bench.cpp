// hpe-bench-stereo: the engine's block matcher against OpenCV's StereoBM
// (single thread, same images, same block size and disparity range; the
// engine with its defaults and with StereoBM's post-filter settings).
//
//   hpe-bench-stereo [--data DIR] [--repeat N] [--sweep]
//
// 1. Quality on the Middlebury pairs with masks (tsukuba, venus, teddy):
//    bad-1.0 and bad-2.0 rates on nonocc and all pixels (invalid counts as bad)
//    and density, for engine SAD and census (defaults and variants) and StereoBM.
// 2. Speed at 640x480 (a crop of reindeer_half), 64 disparities, block 9,
//    left-right check on: median ms of N runs each, and the ratio engine / StereoBM;
//    also the ROI mode with a 160x200 window.
// --sweep: instead, bad-1.0 nonocc of both costs over a grid of post-filter
//    settings (LR mode, uniqueness, prefilter, LR max diff) next to StereoBM's,
//    the measurement behind the engine's defaults.
// A program, never a test: nothing here asserts on time.
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/stereo/rectify.h"
#include "engine/stereo/remap_kernels.h"
#include "engine/stereo/stereo_matcher.h"
#include "hal/clock/clock.h"
#include "tools/common/cli.h"
#include "tools/lib/stereo/stereo_eval.h"

namespace {

hpe::hal::ClockPosix g_clock;  // the clock of hal/clock, as on the board

using hpe::stereo::CostKind;
using hpe::stereo::kInvalidDisparity;
using hpe::stereo::MatcherParams;
using hpe::stereo::StereoMatcher;
using hpe::tools::stereo::StereoSet;

hpe::WithScratch<StereoMatcher> g_matcher;

// The engine's defaults (MatcherParams{}) at block 9 and the set's range.
MatcherParams EngineParams(int nd, CostKind cost) {
  MatcherParams p;
  p.num_disparities = nd;
  p.block_size = 9;
  p.cost = cost;
  return p;
}

// StereoBM's post-filter settings as configured in MakeBm (uniqueness 10, its
// winners-only left-right check with max diff 1); the costs as the defaults.
MatcherParams BmLikeParams(int nd, CostKind cost) {
  MatcherParams p = EngineParams(nd, cost);
  p.uniqueness_ratio = 10;
  p.lr_mode = hpe::stereo::LrMode::kWinners;
  p.lr_max_diff = 1;
  return p;
}

MatcherParams WithLr(MatcherParams p, hpe::stereo::LrMode lr) {
  p.lr_mode = lr;
  return p;
}

cv::Ptr<cv::StereoBM> MakeBm(int nd, int uniqueness = 10) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(nd, 9);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterCap(31);
  bm->setTextureThreshold(0);
  bm->setUniquenessRatio(uniqueness);
  bm->setDisp12MaxDiff(1);
  bm->setSpeckleWindowSize(0);
  bm->setMinDisparity(0);
  return bm;
}

std::vector<int16_t> RunEngine(const hpe::io::Image& l, const hpe::io::Image& r, const MatcherParams& p,
                               const hpe::Rect* roi = nullptr) {
  if (!hpe::Ok(g_matcher.Init(p))) std::abort();
  std::vector<int16_t> d(static_cast<size_t>(l.width) * l.height, kInvalidDisparity);
  const hpe::Status s = g_matcher.Compute(hpe::ConstGrayView(l.pixels.data(), l.width, l.height),
                                          hpe::ConstGrayView(r.pixels.data(), r.width, r.height),
                                          hpe::ImageView<int16_t>(d.data(), l.width, l.height), hpe::GrayView(), roi);
  if (!hpe::Ok(s)) std::abort();
  return d;
}

std::vector<int16_t> RunBm(cv::StereoBM& bm, const hpe::io::Image& l, const hpe::io::Image& r) {
  const cv::Mat lm(l.height, l.width, CV_8UC1, const_cast<uint8_t*>(l.pixels.data()));
  const cv::Mat rm(r.height, r.width, CV_8UC1, const_cast<uint8_t*>(r.pixels.data()));
  cv::Mat out;
  bm.compute(lm, rm, out);
  std::vector<int16_t> d(static_cast<size_t>(l.width) * l.height);
  const int16_t bm_invalid = static_cast<int16_t>((bm.getMinDisparity() - 1) * 16);
  for (int y = 0; y < l.height; ++y) {
    for (int x = 0; x < l.width; ++x) {
      const int16_t v = out.at<int16_t>(y, x);
      d[static_cast<size_t>(y) * l.width + x] = v <= bm_invalid ? kInvalidDisparity : v;
    }
  }
  return d;
}

template <typename Fn>
double MedianMs(int n, Fn&& fn) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    const int64_t a = g_clock.NowMicros();
    fn();
    t.push_back(static_cast<double>(g_clock.NowMicros() - a) / 1000.0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Median over n rounds of time(a) / time(b), a and b run back to back in each
// round: steadier than two separate medians on a loaded machine.
template <typename A, typename B>
double PairedRatio(int n, A&& a, B&& b) {
  std::vector<double> r;
  for (int i = 0; i < n; ++i) {
    const int64_t t0 = g_clock.NowMicros();
    a();
    const int64_t t1 = g_clock.NowMicros();
    b();
    const int64_t t2 = g_clock.NowMicros();
    r.push_back(static_cast<double>(t1 - t0) / static_cast<double>(t2 - t1 > 0 ? t2 - t1 : 1));
  }
  std::sort(r.begin(), r.end());
  return r[r.size() / 2];
}

hpe::io::Image Crop(const hpe::io::Image& src, int w, int h) {
  hpe::io::Image out;
  out.width = w;
  out.height = h;
  out.channels = 1;
  out.pixels.resize(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) std::memcpy(out.row(y), src.row(y), static_cast<size_t>(w));
  return out;
}


// Bad-1.0 nonocc over a grid of settings, both costs, the three masked sets.
int Sweep(const std::string& data) {
  struct SetCase {
    const char* name;
    int nd;
  };
  const SetCase sets[] = {{"tsukuba", 16}, {"venus", 32}, {"teddy", 64}};
  StereoSet loaded[3];
  double bm_rate[3];
  for (int i = 0; i < 3; ++i) {
    std::string err;
    if (!hpe::tools::stereo::LoadStereoSet(data + "/" + sets[i].name, sets[i].name, &loaded[i], &err)) {
      std::fprintf(stderr, "hpe-bench-stereo: %s\n", err.c_str());
      return 1;
    }
    cv::Ptr<cv::StereoBM> bm = MakeBm(sets[i].nd);
    bm_rate[i] = hpe::tools::stereo::EvaluateBad(RunBm(*bm, loaded[i].left, loaded[i].right), kInvalidDisparity,
                                                 loaded[i], loaded[i].mask_nonocc, 1.0)
                     .rate();
  }
  std::printf("bad-1.0 nonocc (invalid = bad), block 9; margin = min over sets of (StereoBM - engine)\n");
  std::printf("%-7s %-8s %5s %-6s %4s %9s %9s %9s %8s\n", "cost", "lr", "uniq", "pref", "lrd", "tsukuba", "venus",
              "teddy", "margin");
  std::printf("%-7s %-8s %5d %-6s %4d %9.4f %9.4f %9.4f\n", "bm", "disp12", 10, "xsobel", 1, bm_rate[0], bm_rate[1],
              bm_rate[2]);
  using hpe::stereo::LrMode;
  using hpe::stereo::PrefilterKind;
  for (int variant = 0; variant < 3; ++variant) {  // sad, census (smoothed), census of the raw images
    const CostKind cost = variant == 0 ? CostKind::kSad : CostKind::kCensus;
    const bool smooth = variant != 2;
    for (LrMode lr : {LrMode::kFull, LrMode::kWinners}) {
      for (int uniq : {0, 2, 3, 4, 5, 6, 7, 8, 10}) {
        for (PrefilterKind pf : {PrefilterKind::kSobelX, PrefilterKind::kLoG}) {
          if (cost == CostKind::kCensus && pf != PrefilterKind::kSobelX) continue;  // census ignores it
          for (int lrd : {1, 2}) {
            double rate[3];
            double margin = 1.0;
            for (int i = 0; i < 3; ++i) {
              MatcherParams p = WithLr(EngineParams(sets[i].nd, cost), lr);
              p.uniqueness_ratio = uniq;
              p.prefilter = pf;
              p.lr_max_diff = lrd;
              p.census_smooth = smooth;
              rate[i] = hpe::tools::stereo::EvaluateBad(RunEngine(loaded[i].left, loaded[i].right, p),
                                                        kInvalidDisparity, loaded[i], loaded[i].mask_nonocc, 1.0)
                            .rate();
              margin = std::min(margin, bm_rate[i] - rate[i]);
            }
            std::printf("%-7s %-8s %5d %-6s %4d %9.4f %9.4f %9.4f %+8.4f\n",
                        variant == 0 ? "sad" : (smooth ? "census" : "cen-raw"),
                        lr == LrMode::kFull ? "full" : "winners", uniq, pf == PrefilterKind::kSobelX ? "sobel" : "log",
                        lrd, rate[0], rate[1], rate[2], margin);
          }
        }
      }
    }
  }
  return 0;
}

}  // namespace

namespace {
int BenchMain(int argc, char** argv) {
  std::string data = std::string(HPE_SOURCE_DIR_FOR_BENCH) + "/../shared/data/stereo";
  int32_t repeat = 15;
  bool sweep = false;
  hpe::cli::Args args("hpe-bench-stereo", "[--data DIR] [--repeat N] [--sweep]",
                      "The engine's block matcher against OpenCV's StereoBM on the Middlebury pairs, one\n"
                      "thread, in the same run: median times, their ratio, bad-pixel rates. (hpe bench stereo)");
  args.Option("--data", "DIR", "the Middlebury sets (tsukuba, venus, teddy)", &data);
  args.Option("--repeat", "N", "timed runs per pair and matcher (median)", &repeat, 1, 10000);
  args.Flag("--sweep", "bad-pixel rates over costs, LR modes, uniqueness and texture instead", &sweep);
  if (auto rc = args.Parse(argc, argv)) return *rc;
  cv::setNumThreads(1);
  if (sweep) return Sweep(data);
  std::printf("engine kernels: %s; OpenCV %s, threads %d\n\n", hpe::stereo::kernels::SimdKernels().name,
              CV_VERSION, cv::getNumThreads());

  struct SetCase {
    const char* name;
    int nd;
  };
  const SetCase sets[] = {{"tsukuba", 16}, {"venus", 32}, {"teddy", 64}};
  {
    const MatcherParams d;
    std::printf("Quality: block 9; engine defaults: uniqueness %d, LR check %s (max diff %d), census %s,\n"
                "no texture threshold, no speckle filter; invalid pixels count as bad.\n",
                d.uniqueness_ratio, d.lr_mode == hpe::stereo::LrMode::kFull ? "full" : "winners", d.lr_max_diff,
                d.census_smooth ? "of 3x3-smoothed images" : "of raw images");
  }
  std::printf("(*/lrfull: defaults with LrMode::kFull; */bmset: StereoBM's settings: uniqueness 10, winners, max diff 1;\n"
              " census/raw: census of the raw images; bm u5: StereoBM at uniqueness 5)\n");
  std::printf("%-8s %3s %-14s %10s %10s %10s %10s %8s\n", "set", "D", "method", "bad1 noocc", "bad2 noocc",
              "bad1 all", "bad2 all", "density");
  for (const SetCase& sc : sets) {
    StereoSet s;
    std::string err;
    if (!hpe::tools::stereo::LoadStereoSet(data + "/" + sc.name, sc.name, &s, &err)) {
      std::fprintf(stderr, "hpe-bench-stereo: %s\n", err.c_str());
      return 1;
    }
    auto report = [&](const char* method, const std::vector<int16_t>& d) {
      using hpe::tools::stereo::EvaluateBad;
      const auto n1 = EvaluateBad(d, kInvalidDisparity, s, s.mask_nonocc, 1.0);
      const auto n2 = EvaluateBad(d, kInvalidDisparity, s, s.mask_nonocc, 2.0);
      const auto a1 = EvaluateBad(d, kInvalidDisparity, s, s.mask_all, 1.0);
      const auto a2 = EvaluateBad(d, kInvalidDisparity, s, s.mask_all, 2.0);
      std::printf("%-8s %3d %-14s %10.4f %10.4f %10.4f %10.4f %8.3f\n", sc.name, sc.nd, method, n1.rate(), n2.rate(),
                  a1.rate(), a2.rate(), n1.density());
    };
    using hpe::stereo::LrMode;
    const MatcherParams sad = EngineParams(sc.nd, CostKind::kSad), census = EngineParams(sc.nd, CostKind::kCensus);
    MatcherParams census_raw = census;
    census_raw.census_smooth = false;
    report("engine sad", RunEngine(s.left, s.right, sad));
    report("engine census", RunEngine(s.left, s.right, census));
    report("sad/lrfull", RunEngine(s.left, s.right, WithLr(sad, LrMode::kFull)));
    report("census/lrfull", RunEngine(s.left, s.right, WithLr(census, LrMode::kFull)));
    report("census/raw", RunEngine(s.left, s.right, census_raw));
    report("sad/bmset", RunEngine(s.left, s.right, BmLikeParams(sc.nd, CostKind::kSad)));
    report("census/bmset", RunEngine(s.left, s.right, BmLikeParams(sc.nd, CostKind::kCensus)));
    report("opencv bm u5", RunBm(*MakeBm(sc.nd, 5), s.left, s.right));
    cv::Ptr<cv::StereoBM> bm = MakeBm(sc.nd);
    report("opencv bm", RunBm(*bm, s.left, s.right));
  }

  // Speed.
  hpe::io::Image big_l, big_r;
  std::string err;
  if (!hpe::io::ReadPnm(data + "/reindeer_half/left.pgm", &big_l, &err, 1) ||
      !hpe::io::ReadPnm(data + "/reindeer_half/right.pgm", &big_r, &err, 1)) {
    std::fprintf(stderr, "hpe-bench-stereo: %s\n", err.c_str());
    return 1;
  }
  const hpe::io::Image l = Crop(big_l, 640, 480), r = Crop(big_r, 640, 480);
  cv::Ptr<cv::StereoBM> bm = MakeBm(64);
  const double bm_ms = MedianMs(repeat, [&] { (void)RunBm(*bm, l, r); });
  const MatcherParams sad = EngineParams(64, CostKind::kSad);
  const MatcherParams census = EngineParams(64, CostKind::kCensus);
  const MatcherParams sad_full = WithLr(sad, hpe::stereo::LrMode::kFull);
  const MatcherParams census_full = WithLr(census, hpe::stereo::LrMode::kFull);
  MatcherParams sad_ref = sad;
  sad_ref.reference_kernels = true;
  std::vector<int16_t> d(640 * 480);
  const hpe::ConstGrayView lv(l.pixels.data(), 640, 480), rv(r.pixels.data(), 640, 480);
  const hpe::ImageView<int16_t> dv(d.data(), 640, 480);
  auto time_engine = [&](const MatcherParams& p, const hpe::Rect* roi) {
    if (!hpe::Ok(g_matcher.Init(p))) std::abort();
    return MedianMs(repeat, [&] { (void)g_matcher.Compute(lv, rv, dv, hpe::GrayView(), roi); });
  };
  const hpe::Rect roi{240, 140, 160, 200};
  const double sad_ms = time_engine(sad, nullptr);
  const double census_ms = time_engine(census, nullptr);
  const double sad_full_ms = time_engine(sad_full, nullptr);
  const double census_full_ms = time_engine(census_full, nullptr);
  const double ref_ms = time_engine(sad_ref, nullptr);
  const double roi_ms = time_engine(sad, &roi);
  const double roi_full_ms = time_engine(sad_full, &roi);
  const char* kn = hpe::stereo::kernels::SimdKernels().name;
  std::printf("\nSpeed: 640x480 (reindeer_half crop), 64 disparities, block 9, LR check, single thread, median of %d\n",
              repeat);
  std::printf("opencv StereoBM            %8.2f ms\n", bm_ms);
  std::printf("engine sad (%s)          %8.2f ms   ratio engine/bm %.2f   (defaults: LR winners)\n", kn, sad_ms,
              sad_ms / bm_ms);
  std::printf("engine census (%s)       %8.2f ms   ratio engine/bm %.2f   (defaults: LR winners)\n", kn, census_ms,
              census_ms / bm_ms);
  std::printf("engine sad, LR full        %8.2f ms   ratio engine/bm %.2f\n", sad_full_ms, sad_full_ms / bm_ms);
  std::printf("engine census, LR full     %8.2f ms   ratio engine/bm %.2f\n", census_full_ms, census_full_ms / bm_ms);
  std::printf("engine sad (scalar)        %8.2f ms   ratio engine/bm %.2f\n", ref_ms, ref_ms / bm_ms);
  std::printf("engine sad ROI 160x200     %8.2f ms   fraction of full frame %.2f\n", roi_ms, roi_ms / sad_ms);
  std::printf("engine sad ROI, LR full    %8.2f ms   fraction of full frame %.2f\n", roi_full_ms,
              roi_full_ms / sad_full_ms);
  // Paired (interleaved) ratios.
  auto paired = [&](const MatcherParams& p) {
    if (!hpe::Ok(g_matcher.Init(p))) std::abort();
    return PairedRatio(
        repeat, [&] { (void)g_matcher.Compute(lv, rv, dv, hpe::GrayView(), nullptr); }, [&] { (void)RunBm(*bm, l, r); });
  };
  std::printf("\nPaired ratios (engine then StereoBM in each round, median of %d rounds):\n", repeat);
  std::printf("engine sad (defaults)      / bm  %.2f\n", paired(sad));
  std::printf("engine sad, LR full        / bm  %.2f\n", paired(sad_full));
  std::printf("engine census (defaults)   / bm  %.2f\n", paired(census));

  // Rectification: the integer remap at 640x480 through a smooth table (1 degree rotation, 1% scale,
  // subpixel shift), SIMD rows against the scalar reference rows.
  std::vector<uint8_t> table(4 * 640 * 480);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double c = std::cos(0.0175), sn = std::sin(0.0175);
      const double sx = 1.01 * (c * (x - 320) - sn * (y - 240)) + 320.3;
      const double sy = 1.01 * (sn * (x - 320) + c * (y - 240)) + 239.6;
      const auto q = [](double v) { return static_cast<uint16_t>(static_cast<int16_t>(std::lround(32 * v))); };
      uint8_t* e = &table[4 * (static_cast<size_t>(y) * 640 + x)];
      e[0] = static_cast<uint8_t>(q(sx));
      e[1] = static_cast<uint8_t>(q(sx) >> 8);
      e[2] = static_cast<uint8_t>(q(sy));
      e[3] = static_cast<uint8_t>(q(sy) >> 8);
    }
  }
  std::vector<uint8_t> rect(640 * 480), rect_ref(640 * 480);
  const hpe::stereo::RemapTable rt{table, 640, 480};
  const double remap_ms =
      MedianMs(repeat, [&] { (void)hpe::stereo::RemapBilinear(lv, rt, hpe::GrayView(rect.data(), 640, 480)); });
  const double remap_ref_ms = MedianMs(repeat, [&] {
    for (int y = 0; y < 480; ++y) {
      hpe::stereo::remap::ScalarRemapRow()(l.pixels.data(), 640, 640, 480, table.data() + 4 * 640 * y, 640,
                                           rect_ref.data() + 640 * y);
    }
  });
  std::printf("\nRemap 640x480 (one image): %s %.3f ms, scalar %.3f ms, speed-up %.2f, same bytes: %s\n",
              hpe::stereo::remap::SimdRemapName(), remap_ms, remap_ref_ms, remap_ref_ms / remap_ms,
              rect == rect_ref ? "yes" : "NO");
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hpe::cli::GuardedMain("hpe-bench-stereo", BenchMain, argc, argv); }
