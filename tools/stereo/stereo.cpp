// hpe stereo LEFT RIGHT -o DISP.pfm: disparity of a rectified pair by the
// engine's block matcher (engine/stereo/stereo_matcher.h).
#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/arena.h"
#include "engine/stereo/calibration.h"
#include "engine/stereo/stereo_matcher.h"
#include "hal/clock/clock.h"
#include "tools/common/blob_file.h"
#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"
#include "tools/lib/calib/calib_file.h"
#include "tools/lib/stereo/stereo_eval.h"

namespace hpe::tools {

namespace {

hpe::hal::ClockPosix g_clock;  // the clock of hal/clock, as on the board
// 2.5 MB of workspace: static storage, as on the board.
hpe::WithScratch<hpe::stereo::StereoMatcher> g_matcher;
// Reads the calibration blob at path and replaces *first / *second (the
// camera's streams, as read) by the rectified left and right views. Prints the
// reason and returns kExitFailure on a bad blob or a size mismatch.
int RectifyThroughCalib(const std::string& path, const std::string& prefix, const std::string& first_path,
                        const std::string& second_path, io::Image* first, io::Image* second) {
  std::vector<uint8_t> bytes;
  std::string error;
  // A blob, or SVS .ini text converted as hpe calib does (as run and detect take it).
  if (!hpe::calib::LoadCalibrationFileAsBlob(path, &bytes, &error)) {
    std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  hpe::stereo::Calibration c;
  hpe::Refusal why;
  const hpe::Status st = hpe::stereo::ParseCalibrationBlob(bytes, &c, &why);
  if (!hpe::Ok(st)) {
    std::fprintf(stderr, "hpe stereo: %s is not a valid calibration blob for this build (%dx%d at most): %s\n",
                 path.c_str(), kMaxImageWidth, kMaxImageHeight, hpe::tools::RefusalText(st, why).c_str());
    return cli::kExitFailure;
  }
  const io::Image* in[2] = {first, second};
  const std::string* names[2] = {&first_path, &second_path};
  for (int k = 0; k < 2; ++k) {
    if (in[k]->width != c.width || in[k]->height != c.height) {
      std::fprintf(stderr, "hpe stereo: %s is %dx%d but the calibration %s is for %dx%d\n", names[k]->c_str(),
                   in[k]->width, in[k]->height, path.c_str(), c.width, c.height);
      return cli::kExitFailure;
    }
  }
  if (c.rectified_input) {
    // Nothing to remap; only the stream order may differ.
    if (c.swap_inputs) std::swap(*first, *second);
  } else {
    io::Image out[2] = {*first, *second};
    const hpe::Status rs = hpe::stereo::RectifyStereo(
        c, ConstGrayView(first->pixels.data(), c.width, c.height),
        ConstGrayView(second->pixels.data(), c.width, c.height), GrayView(out[0].pixels.data(), c.width, c.height),
        GrayView(out[1].pixels.data(), c.width, c.height));
    if (!hpe::Ok(rs)) {
      std::fprintf(stderr, "hpe stereo: rectification through %s failed: %s\n", path.c_str(), hpe::StatusName(rs));
      return cli::kExitFailure;
    }
    *first = std::move(out[0]);
    *second = std::move(out[1]);
  }
  if (!prefix.empty()) {
    const io::Image* views[2] = {first, second};
    const char* suffix[2] = {"-left.pgm", "-right.pgm"};
    for (int k = 0; k < 2; ++k) {
      if (!io::WritePnm(prefix + suffix[k], *views[k], &error)) {
        std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
        return cli::kExitFailure;
      }
    }
  }
  return cli::kExitOk;
}

}  // namespace

int RunStereo(int argc, char** argv) {
  // The engine's defaults are the command's: the options write straight into MatcherParams.
  hpe::stereo::MatcherParams p;
  std::string left_path, right_path, output, png, calib_path, rectified_prefix;
  std::vector<int32_t> roi_values;
  int32_t repeat = 0;
  bool no_lr = false, no_subpixel = false, census_raw = false;
  cli::Args args("hpe stereo", "LEFT RIGHT -o DISP.pfm [options]",
                 "Disparity of a rectified stereo pair (8-bit PGM/PPM; colour is converted to gray)\n"
                 "with the engine's integer block matcher, or of a raw pair rectified first through\n"
                 "a calibration blob (--calib). Writes the left-view disparity in pixels as PFM\n"
                 "(Middlebury's format, +inf where invalid). Defaults are the engine's (MatcherParams).");
  args.Positional("LEFT", "left image (PGM/PPM)", &left_path);
  args.Positional("RIGHT", "right image, same size", &right_path);
  args.Option("--output", "DISP.pfm", "disparity output (required)", &output);
  args.Alias("-o", "--output");
  args.Option("--disparities", "N", "number of disparities, multiple of 16", &p.num_disparities, 16, 128);
  args.Option("--min-disparity", "N", "horopter offset: smallest disparity searched", &p.min_disparity, -128, 256);
  args.Option("--block", "N", "window side, odd", &p.block_size, 5, 21);
  args.Choice("--cost", "matching cost", &p.cost,
              {{"sad", hpe::stereo::CostKind::kSad}, {"census", hpe::stereo::CostKind::kCensus}});
  args.Flag("--census-raw", "census of the raw images instead of the 3x3-smoothed ones", &census_raw);
  args.Choice("--prefilter", "prefilter for SAD and texture", &p.prefilter,
              {{"sobel", hpe::stereo::PrefilterKind::kSobelX}, {"log", hpe::stereo::PrefilterKind::kLoG}});
  args.Option("--prefilter-cap", "N", "prefilter clamp", &p.prefilter_cap, 1, 31);
  args.Option("--texture", "N", "texture threshold, window sum", &p.texture_threshold, 0,
              hpe::stereo::kMaxWindowCost);
  args.Option("--uniqueness", "PCT", "uniqueness ratio in percent", &p.uniqueness_ratio, 0, 100);
  args.Option("--speckle", "N", "speckle filter: smallest region kept in pixels", &p.speckle_window, 0, 65536);
  args.Option("--speckle-range", "N", "speckle filter: neighbour difference, 1/16 px", &p.speckle_range, 0, 2048);
  args.Flag("--no-lr", "switch the left-right check off", &no_lr);
  args.Choice("--lr", "left-right check: full right-view search, or left winners only", &p.lr_mode,
              {{"full", hpe::stereo::LrMode::kFull}, {"winners", hpe::stereo::LrMode::kWinners}});
  args.Option("--lr-max-diff", "N", "left-right check: largest difference kept, pixels", &p.lr_max_diff, 0, 16);
  args.Flag("--no-subpixel", "whole-pixel disparities", &no_subpixel);
  args.Flag("--equiangular", "equiangular (V) subpixel fit instead of the parabola", &p.subpixel_equiangular);
  args.Flag("--reference", "use the scalar reference kernels instead of the SIMD path", &p.reference_kernels);
  args.List("--roi", "x,y,w,h", "compute only inside this rectangle (others are +inf)", &roi_values, 4, 0,
            kMaxImageWidth > kMaxImageHeight ? kMaxImageWidth : kMaxImageHeight);
  args.Option("--calib", "FILE",
              "calibration blob (hpe calib) or SVS .ini: rectify LEFT, RIGHT (the camera's streams) first "
              "(a rectified-input calibration: swap only)",
              &calib_path);
  args.Option("--write-rectified", "PREFIX", "with --calib: also write the rectified pair as PREFIX-left.pgm, "
              "PREFIX-right.pgm", &rectified_prefix);
  args.Option("--png", "FILE", "also write a colour-mapped picture (near warm, far cool, invalid black)", &png);
  args.Option("--repeat", "N", "compute N times, print the median time as stereo_ms=VALUE on stderr", &repeat,
              0, 100000);
  args.Epilog("exit codes: 0 success, 1 failure (files, sizes, calibration blob), 2 bad usage");
  if (auto rc = args.Parse(argc, argv)) return *rc;
  if (output.empty()) return args.UsageError("-o DISP.pfm is required");
  if (no_lr && args.Given("--lr")) return args.UsageError("--lr and --no-lr contradict each other");
  p.lr_check = !no_lr;
  p.census_smooth = !census_raw;
  p.subpixel = !no_subpixel;
  if (p.num_disparities % 16 != 0) return args.UsageError("--disparities must be a multiple of 16");
  if (p.block_size % 2 == 0) return args.UsageError("--block must be odd");

  io::Image left, right;
  std::string error;
  if (!io::ReadPnm(left_path, &left, &error, 1)) {
    std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  if (!io::ReadPnm(right_path, &right, &error, 1)) {
    std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  if (!rectified_prefix.empty() && calib_path.empty()) return args.UsageError("--write-rectified needs --calib");
  if (!calib_path.empty()) {
    const int rc = RectifyThroughCalib(calib_path, rectified_prefix, left_path, right_path, &left, &right);
    if (rc != cli::kExitOk) return rc;
  }
  if (left.width != right.width || left.height != right.height) {
    std::fprintf(stderr, "hpe stereo: %s is %dx%d but %s is %dx%d: the pair must be the same size\n",
                 left_path.c_str(), left.width, left.height, right_path.c_str(), right.width, right.height);
    return cli::kExitFailure;
  }
  if (left.width > kMaxImageWidth || left.height > kMaxImageHeight) {
    std::fprintf(stderr, "hpe stereo: %dx%d is larger than this build's capacity %dx%d\n", left.width,
                 left.height, kMaxImageWidth, kMaxImageHeight);
    return cli::kExitFailure;
  }
  hpe::Rect roi;
  const bool use_roi = args.Given("--roi");
  if (use_roi) {
    roi = {roi_values[0], roi_values[1], roi_values[2], roi_values[3]};
    if (roi.w <= 0 || roi.h <= 0 || roi.x + roi.w > left.width || roi.y + roi.h > left.height) {
      std::fprintf(stderr, "hpe stereo: --roi %d,%d,%d,%d is not inside the %dx%d image\n", roi.x, roi.y, roi.w,
                   roi.h, left.width, left.height);
      return cli::kExitFailure;
    }
  }
  const hpe::Status init = g_matcher.Init(p);
  if (!hpe::Ok(init)) {
    std::fprintf(stderr, "hpe stereo: parameters refused: %s\n", hpe::StatusName(init));
    return cli::kExitUsage;
  }
  const int w = left.width, h = left.height;
  std::vector<int16_t> disp(static_cast<size_t>(w) * h, hpe::stereo::kInvalidDisparity);
  std::vector<uint8_t> conf(static_cast<size_t>(w) * h, 0);
  const ConstGrayView lv(left.pixels.data(), w, h), rv(right.pixels.data(), w, h);
  const ImageView<int16_t> dv(disp.data(), w, h);
  const GrayView cv(conf.data(), w, h);
  const int runs = repeat > 0 ? static_cast<int>(repeat) : 1;
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const int64_t t0 = g_clock.NowMicros();
    const hpe::Status s = g_matcher.Compute(lv, rv, dv, cv, use_roi ? &roi : nullptr);
    const int64_t t1 = g_clock.NowMicros();
    if (!hpe::Ok(s)) {
      std::fprintf(stderr, "hpe stereo: compute failed: %s\n", hpe::StatusName(s));
      return cli::kExitFailure;
    }
    ms.push_back(static_cast<double>(t1 - t0) / 1000.0);
  }
  if (repeat > 0) {
    std::sort(ms.begin(), ms.end());
    const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
    std::fprintf(stderr, "stereo_ms=%.3f\n", median);
  }
  const io::FloatImage f = stereo::DisparityToFloat(disp, w, h, hpe::stereo::kInvalidDisparity);
  // Both outputs or neither.
  cli::OutputSet outputs;
  std::vector<uint8_t> bytes;
  if (!io::EncodePfm(output, f, &bytes, &error) || !outputs.Add(output, std::move(bytes), &error)) {
    std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  if (!png.empty()) {
    const float max_d = static_cast<float>(p.min_disparity + p.num_disparities);
    if (!io::EncodePng(png, io::ColorizeDisparity(f, max_d), &bytes, &error) ||
        !outputs.Add(png, std::move(bytes), &error)) {
      std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
      return cli::kExitFailure;
    }
  }
  if (!outputs.Commit(&error)) {
    std::fprintf(stderr, "hpe stereo: %s\n", error.c_str());
    return cli::kExitFailure;
  }
  return cli::kExitOk;
}

}  // namespace hpe::tools
