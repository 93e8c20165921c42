// Rectification remap (engine/stereo/rectify.h), the calibration blob
// (engine/stereo/calibration.h) and its host side (tools/calib/), and the
// `hpe calib` command.
#include "engine/stereo/rectify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/blob.h"
#include "engine/core/crc32.h"
#include "engine/core/prng.h"
#include "engine/stereo/calibration.h"
#include "engine/stereo/remap_kernels.h"
#include "tests/support/golden.h"
#include "tests/support/heap_guard.h"
#include "tests/support/shared_data.h"
#include "tools/common/blob_file.h"
#include "tools/lib/calib/remap.h"
#include "tools/lib/calib/svs_ini.h"
#include "tools/common/cli.h"
#include "tools/common/image_io.h"
#include "tools/hpe/commands.h"

#if defined(HPE_HAVE_OPENCV)
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

namespace hpe::stereo {
namespace {

std::vector<uint8_t> RandomImage(int w, int h, uint64_t seed) {
  Pcg32 rng(seed);
  std::vector<uint8_t> img(static_cast<size_t>(w) * h);
  for (uint8_t& p : img) p = static_cast<uint8_t>(rng.NextU32());
  return img;
}

// 128 + 100 sin(x / 23) cos(y / 31) + a gentle ramp: gradients below 5 gray/px.
std::vector<uint8_t> SmoothImage(int w, int h) {
  std::vector<uint8_t> img(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double v = 120 + 100 * std::sin(x / 23.0) * std::cos(y / 31.0) + 0.05 * (x - y);
      img[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  }
  return img;
}

void PutEntry(std::vector<uint8_t>* t, size_t i, int16_t sx, int16_t sy) {
  (*t)[4 * i] = static_cast<uint8_t>(static_cast<uint16_t>(sx));
  (*t)[4 * i + 1] = static_cast<uint8_t>(static_cast<uint16_t>(sx) >> 8);
  (*t)[4 * i + 2] = static_cast<uint8_t>(static_cast<uint16_t>(sy));
  (*t)[4 * i + 3] = static_cast<uint8_t>(static_cast<uint16_t>(sy) >> 8);
}

// The float reference: bilinear at the map's float coordinates, same border
// rule as the engine (outside [0, w-1] x [0, h-1] -> 0).
double FloatBilinear(const std::vector<uint8_t>& img, int w, int h, float fx, float fy) {
  if (std::isnan(fx) || std::isnan(fy) || fx < 0 || fy < 0 || fx > w - 1 || fy > h - 1) return 0;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double ax = fx - x0, ay = fy - y0;
  auto p = [&](int x, int y) { return static_cast<double>(img[static_cast<size_t>(y) * w + x]); };
  return (1 - ay) * ((1 - ax) * p(x0, y0) + ax * p(x1, y0)) + ay * ((1 - ax) * p(x0, y1) + ax * p(x1, y1));
}

TEST(CalibRectify, IdentityTableReproducesTheInputExactly) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {7, 5}, {64, 48}, {640, 480}}) {
    const std::vector<uint8_t> src = RandomImage(w, h, 11);
    const std::vector<uint8_t> table = calib::IdentityTable(w, h);
    std::vector<uint8_t> dst(src.size(), 0xAA);
    ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), w, h), RemapTable{table, w, h}, GrayView(dst.data(), w, h)),
              Status::kOk);
    EXPECT_EQ(dst, src) << w << "x" << h;
  }
}

TEST(CalibRectify, IntegerRemapMatchesGoldenVectorBitForBit) {
  // Table and image from the integer PRNG only (no float on the way), so the
  // golden values are the same on x86-64, aarch64 and armhf.
  const int w = 160, h = 120;
  Pcg32 rng(2026);
  std::vector<uint8_t> table(4 * w * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (rng.NextBelow(50) == 0) {
        PutEntry(&table, i, kRemapOutside, kRemapOutside);
        continue;
      }
      const int32_t dx = rng.NextInRange(-80, 80);  // sequenced: argument order is unspecified
      const int32_t dy = rng.NextInRange(-80, 80);
      PutEntry(&table, i, static_cast<int16_t>(x * 32 + dx), static_cast<int16_t>(y * 32 + dy));
    }
  }
  std::vector<uint8_t> src(static_cast<size_t>(w) * h), dst(src.size());
  for (uint8_t& p : src) p = static_cast<uint8_t>(rng.NextU32());
  ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), w, h), RemapTable{table, w, h}, GrayView(dst.data(), w, h)),
            Status::kOk);
  std::vector<int64_t> values = {static_cast<int64_t>(Crc32(dst))};
  for (size_t i = 0; i < dst.size(); i += 97) values.push_back(dst[i]);
  EXPECT_TRUE(test::MatchesGolden("stereo/rectify_remap", values, "tests/stereo/rectify_test.cpp"));
}

TEST(CalibRectify, IdentityCalibrationFromAnIniReproducesTheInput) {
  // No distortion, R = I, P = K: the host map is the identity, exactly.
  calib::SvsIni ini = calib::ExampleSvsIni();
  for (calib::SvsCamera* c : {&ini.left, &ini.right}) {
    c->kappa1 = c->kappa2 = c->kappa3 = c->tau1 = c->tau2 = 0;
    c->fy = -1;
    c->rect = calib::Mat33{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    c->proj = calib::Mat34{{{c->f, 0, c->Cx, 0}, {0, c->f, c->Cy, 0}, {0, 0, 1, 0}}};
  }
  const calib::FloatMap m = calib::MakeFloatMap(calib::CameraFromSvs(ini.left), 640, 480);
  const std::vector<uint8_t> table = calib::QuantizeMap(m);
  EXPECT_EQ(table, calib::IdentityTable(640, 480));
  const std::vector<uint8_t> src = RandomImage(640, 480, 5);
  std::vector<uint8_t> dst(src.size());
  ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), 640, 480), RemapTable{table, 640, 480},
                          GrayView(dst.data(), 640, 480)),
            Status::kOk);
  EXPECT_EQ(dst, src);
}

TEST(CalibRectify, BilinearWeightsAndBorderRuleAsDocumented) {
  // 2x2 source: 10 20 / 30 40.
  const uint8_t src[4] = {10, 20, 30, 40};
  std::vector<uint8_t> table(4 * 8);
  PutEntry(&table, 0, 16, 16);              // centre: (10+20+30+40)/4 = 25
  PutEntry(&table, 1, 8, 0);                // x 0.25: 10*0.75 + 20*0.25 = 12.5 -> 13 (ties away)
  PutEntry(&table, 2, 32, 32);              // exact last pixel: 40 (clamped neighbour, weight 0)
  PutEntry(&table, 3, 33, 0);               // 1/32 px beyond the last column: outside -> 0
  PutEntry(&table, 4, -1, 0);               // 1/32 px before the first column: outside -> 0
  PutEntry(&table, 5, kRemapOutside, kRemapOutside);
  PutEntry(&table, 6, 0, 32);               // (0, 1): 30
  PutEntry(&table, 7, 1, 1);                // 10*(31*31) + 20*(1*31) + 30*(31*1) + 40*1 = 10.625 * 1024 -> 11
  uint8_t dst[8];
  ASSERT_EQ(RemapBilinear(ConstGrayView(src, 2, 2), RemapTable{table, 8, 1}, GrayView(dst, 8, 1)), Status::kOk);
  const uint8_t want[8] = {25, 13, 40, 0, 0, 0, 30, 11};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(dst[i], want[i]) << i;
}

TEST(CalibRectify, WithDistortionMatchesTheFloatReferenceWithinOneGrayLevel) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  const int w = ini.width, h = ini.height;
  const std::vector<uint8_t> src = SmoothImage(w, h);
  int64_t compared = 0, exact = 0, border_skipped = 0;
  int worst = 0;
  for (const calib::SvsCamera* cam : {&ini.left, &ini.right}) {
    const calib::FloatMap m = calib::MakeFloatMap(calib::CameraFromSvs(*cam), w, h);
    const std::vector<uint8_t> table = calib::QuantizeMap(m);
    std::vector<uint8_t> dst(src.size());
    ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), w, h), RemapTable{table, w, h}, GrayView(dst.data(), w, h)),
              Status::kOk);
    for (size_t i = 0; i < dst.size(); ++i) {
      const float fx = m.x[i], fy = m.y[i];
      const double eps = 1.0 / 32;
      const bool near_border = !std::isnan(fx) && !std::isnan(fy) &&
                               (std::fabs(fx) < eps || std::fabs(fy) < eps || std::fabs(fx - (w - 1)) < eps ||
                                std::fabs(fy - (h - 1)) < eps);
      if (near_border) {
        ++border_skipped;
        continue;
      }
      const double ref = FloatBilinear(src, w, h, fx, fy);
      const double d = std::fabs(dst[i] - ref);
      worst = std::max(worst, static_cast<int>(std::ceil(d - 1e-9)));
      EXPECT_LE(d, 1.0) << "pixel " << i % w << "," << i / w << " engine " << int(dst[i]) << " float " << ref;
      if (d > 1.0) return;
      ++compared;
      exact += std::lround(ref) == dst[i];
    }
  }
  std::printf("[ distortion remap: %lld pixels compared, %.2f%% equal to the rounded float value, max |diff| "
              "<= %d, %lld border pixels skipped ]\n",
              static_cast<long long>(compared), 100.0 * exact / compared, worst,
              static_cast<long long>(border_skipped));
}

// The colour remap: each channel is the gray remap of that channel's plane
// (same weights, rounding, border), on the example camera's distortion table
// and with entries outside, on the edges and at every fraction.
TEST(CalibRectify, ColourRemapIsTheGrayRemapOfEachChannel) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  const int w = ini.width, h = ini.height;
  const calib::FloatMap m = calib::MakeFloatMap(calib::CameraFromSvs(ini.left), w, h);
  std::vector<uint8_t> table = calib::QuantizeMap(m);
  Pcg32 rng(77);
  for (int i = 0; i < 2000; ++i) {  // random entries, many outside or on the last row/column
    const size_t at = rng.NextU32() % (static_cast<size_t>(w) * h);
    PutEntry(&table, at, static_cast<int16_t>(static_cast<int>(rng.NextU32() % (32 * (w + 64))) - 32 * 32),
             static_cast<int16_t>(static_cast<int>(rng.NextU32() % (32 * (h + 64))) - 32 * 32));
  }
  PutEntry(&table, 0, kRemapOutside, 0);
  std::vector<uint8_t> planes[3];
  std::vector<Rgb888> src(static_cast<size_t>(w) * h);
  for (int c = 0; c < 3; ++c) planes[c] = RandomImage(w, h, 100 + c);
  for (size_t i = 0; i < src.size(); ++i) src[i] = Rgb888{planes[0][i], planes[1][i], planes[2][i]};
  std::vector<Rgb888> dst(src.size());
  const RemapTable t{table, w, h};
  {
    test::HeapGuard guard;
    ASSERT_EQ(RemapBilinearRgb(ConstRgbView(src.data(), w, h), t, RgbView(dst.data(), w, h)), Status::kOk);
    EXPECT_EQ(guard.allocations(), 0);
  }
  int64_t mismatches = 0, zeros = 0;
  for (int c = 0; c < 3; ++c) {
    std::vector<uint8_t> ref(planes[c].size());
    ASSERT_EQ(RemapBilinear(ConstGrayView(planes[c].data(), w, h), t, GrayView(ref.data(), w, h)), Status::kOk);
    for (size_t i = 0; i < ref.size(); ++i) {
      const uint8_t v = c == 0 ? dst[i].r : c == 1 ? dst[i].g : dst[i].b;
      mismatches += v != ref[i];
      zeros += c == 0 && v == 0;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(dst[0], (Rgb888{0, 0, 0}));
  EXPECT_GT(zeros, 100);  // the distorted corners and the random outside entries
  // Bad arguments, checked once.
  EXPECT_EQ(RemapBilinearRgb(ConstRgbView(src.data(), w, h), RemapTable{table, w, h - 1}, RgbView(dst.data(), w, h)),
            Status::kInvalidArgument);
  EXPECT_EQ(RemapBilinearRgb(ConstRgbView(), t, RgbView(dst.data(), w, h)), Status::kInvalidArgument);
}

TEST(CalibRectify, RealImagesIntegerRemapAgreesWithFloatRemap) {
  // Real textures (sharp edges): the Q11.5 coordinates move a sample by at
  // most 1/64 px, so the error can exceed 1 gray level only at steep edges.
  int64_t total = 0, within1 = 0;
  int worst = 0;
  for (const char* set : {"tsukuba", "teddy", "art"}) {
    const std::string rel = std::string("stereo/") + set + "/left.pgm";
    HPE_REQUIRE_SHARED_DATA(rel);
    io::Image img;
    std::string err;
    ASSERT_TRUE(io::ReadPnm(test::SharedData(rel), &img, &err, 1)) << err;
    if (img.width > kMaxImageWidth || img.height > kMaxImageHeight) continue;
    calib::SvsIni ini = calib::ExampleSvsIni();
    ASSERT_TRUE(calib::ScaleSvsIni(&ini, img.width, img.height));
    const calib::FloatMap m = calib::MakeFloatMap(calib::CameraFromSvs(ini.left), img.width, img.height);
    const std::vector<uint8_t> table = calib::QuantizeMap(m);
    std::vector<uint8_t> dst(img.pixels.size());
    ASSERT_EQ(RemapBilinear(ConstGrayView(img.pixels.data(), img.width, img.height),
                            RemapTable{table, img.width, img.height}, GrayView(dst.data(), img.width, img.height)),
              Status::kOk);
    for (size_t i = 0; i < dst.size(); ++i) {
      const double ref = FloatBilinear(img.pixels, img.width, img.height, m.x[i], m.y[i]);
      const double d = std::fabs(dst[i] - ref);
      worst = std::max(worst, static_cast<int>(std::ceil(d - 1e-9)));
      within1 += d <= 1.0;
      ++total;
    }
  }
  ASSERT_GT(total, 0);
  std::printf("[ real images: %lld pixels, %.3f%% within 1 gray level of the float remap, max |diff| <= %d ]\n",
              static_cast<long long>(total), 100.0 * within1 / total, worst);
  EXPECT_GE(within1, total * 990 / 1000);  // measured 99.37% (tsukuba, teddy, art)
  EXPECT_LE(worst, 8);                      // 1/64 px at a 255-level edge; measured 4
}

TEST(CalibRectify, HostMapMatchesClosedFormAtThePrincipalPoint) {
  // With R = I the rectified principal point maps to the camera's (distortion is 0 there).
  calib::SvsIni ini = calib::ExampleSvsIni();
  ini.left.rect = calib::Mat33{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const calib::CameraModel cam = calib::CameraFromSvs(ini.left);
  double sx = 0, sy = 0;
  ASSERT_TRUE(calib::RectifiedToSource(cam, cam.P[0][2], cam.P[1][2], &sx, &sy));
  EXPECT_NEAR(sx, ini.left.Cx, 1e-9);
  EXPECT_NEAR(sy, ini.left.Cy, 1e-9);
  // Barrel distortion (kappa1 < 0): a corner of the rectified image samples inside the corner.
  ASSERT_TRUE(calib::RectifiedToSource(cam, 0, 0, &sx, &sy));
  EXPECT_GT(sx, 0);
  EXPECT_GT(sy, 0);
}

TEST(CalibRectify, ScaledCalibrationIsTheSameCamerasAtHalfSize) {
  const calib::SvsIni full = calib::ExampleSvsIni();
  calib::SvsIni half = full;
  ASSERT_TRUE(calib::ScaleSvsIni(&half, 320, 240));
  const calib::CameraModel a = calib::CameraFromSvs(full.right), b = calib::CameraFromSvs(half.right);
  for (double v = 0; v < 240; v += 17.5) {
    for (double u = 0; u < 320; u += 13.25) {
      double sx = 0, sy = 0, fx = 0, fy = 0;
      ASSERT_TRUE(calib::RectifiedToSource(b, u, v, &sx, &sy));
      ASSERT_TRUE(calib::RectifiedToSource(a, 2 * u + 0.5, 2 * v + 0.5, &fx, &fy));
      EXPECT_NEAR(sx, 0.5 * (fx + 0.5) - 0.5, 1e-9);
      EXPECT_NEAR(sy, 0.5 * (fy + 0.5) - 0.5, 1e-9);
    }
  }
  // The baseline does not change; the focal length halves.
  EXPECT_NEAR(-half.right.proj[0][3] / half.right.proj[0][0], -full.right.proj[0][3] / full.right.proj[0][0], 1e-9);
  EXPECT_NEAR(half.left.proj[0][0], full.left.proj[0][0] / 2, 1e-9);
  calib::CalibrationPayload p;
  std::string err;
  EXPECT_TRUE(calib::BuildCalibration(half, false, 320, 240, &p, &err)) << err;
  // Changing only [image] width/height leaves the principal point far outside.
  calib::SvsIni wrong = full;
  wrong.width = 16;
  wrong.height = 12;
  EXPECT_FALSE(calib::BuildCalibration(wrong, false, 640, 480, &p, &err));
  EXPECT_NE(err.find("far outside the 16x12 image"), std::string::npos) << err;
}

#if defined(HPE_HAVE_OPENCV)
TEST(CalibRectify, HostMapAgreesWithOpenCvInitUndistortRectifyMap) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  double worst = 0;
  for (const calib::SvsCamera* c : {&ini.left, &ini.right}) {
    const calib::CameraModel m = calib::CameraFromSvs(*c);
    const cv::Matx33d K(m.fx, m.skew, m.cx, 0, m.fy, m.cy, 0, 0, 1);
    const cv::Matx<double, 1, 5> D(m.k1, m.k2, m.p1, m.p2, m.k3);
    cv::Matx33d R, P;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        R(i, j) = m.R[i][j];
        P(i, j) = m.P[i][j];
      }
    cv::Mat mx, my;
    cv::initUndistortRectifyMap(K, D, R, P, cv::Size(ini.width, ini.height), CV_32FC1, mx, my);
    const calib::FloatMap ours = calib::MakeFloatMap(m, ini.width, ini.height);
    for (int y = 0; y < ini.height; ++y)
      for (int x = 0; x < ini.width; ++x) {
        const size_t i = static_cast<size_t>(y) * ini.width + x;
        worst = std::max(worst, static_cast<double>(std::fabs(ours.x[i] - mx.at<float>(y, x))));
        worst = std::max(worst, static_cast<double>(std::fabs(ours.y[i] - my.at<float>(y, x))));
      }
  }
  std::printf("[ host map vs cv::initUndistortRectifyMap: max |diff| %.2g px ]\n", worst);
  EXPECT_LT(worst, 0.01);
}

TEST(CalibRectify, RectifyFromExtrinsicsAgreesWithOpenCvStereoRectify) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  const calib::CameraModel l = calib::CameraFromSvs(ini.left), r = calib::CameraFromSvs(ini.right);
  const cv::Matx33d K1(l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1), K2(r.fx, 0, r.cx, 0, r.fy, r.cy, 0, 0, 1);
  const cv::Matx<double, 1, 5> D1(l.k1, l.k2, l.p1, l.p2, l.k3), D2(r.k1, r.k2, r.p1, r.p2, r.k3);
  cv::Mat Rm;
  cv::Rodrigues(cv::Vec3d(ini.Rx, ini.Ry, ini.Rz), Rm);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, cv::Size(ini.width, ini.height), Rm, cv::Vec3d(ini.Tx, ini.Ty, ini.Tz), R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, -1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(ini.left.rect[i][j], R1.at<double>(i, j), 1e-9);
      EXPECT_NEAR(ini.right.rect[i][j], R2.at<double>(i, j), 1e-9);
    }
  // Baselines agree (OpenCV chooses its own f and principal point).
  EXPECT_NEAR(-ini.right.proj[0][3] / ini.right.proj[0][0], -P2.at<double>(0, 3) / P2.at<double>(0, 0), 1e-6);
}
#endif

TEST(CalibRectify, RefusesBadArgumentsOnce) {
  std::vector<uint8_t> img(64 * 48), out(64 * 48);
  const std::vector<uint8_t> table = calib::IdentityTable(64, 48);
  const ConstGrayView src(img.data(), 64, 48);
  const GrayView dst(out.data(), 64, 48);
  EXPECT_EQ(RemapBilinear(ConstGrayView(), RemapTable{table, 64, 48}, dst), Status::kInvalidArgument);
  EXPECT_EQ(RemapBilinear(src, RemapTable{table, 64, 48}, GrayView()), Status::kInvalidArgument);
  EXPECT_EQ(RemapBilinear(src, RemapTable{table, 64, 47}, dst), Status::kInvalidArgument);  // size != bytes
  EXPECT_EQ(RemapBilinear(src, RemapTable{std::span<const uint8_t>(table).first(100), 64, 48}, dst),
            Status::kInvalidArgument);
  EXPECT_EQ(RemapBilinear(src, RemapTable{table, 48, 64}, GrayView(out.data(), 64, 48)), Status::kInvalidArgument);
  std::vector<uint8_t> wide(static_cast<size_t>(kMaxImageWidth + 1) * 2);
  EXPECT_EQ(RemapBilinear(ConstGrayView(wide.data(), kMaxImageWidth + 1, 2), RemapTable{table, 64, 48}, dst),
            Status::kCapacityExceeded);
}

TEST(CalibRectify, StridedViewsWork) {
  const int w = 20, h = 10, stride = 32;
  std::vector<uint8_t> src(stride * h), dst(stride * h, 7);
  Pcg32 rng(3);
  for (uint8_t& p : src) p = static_cast<uint8_t>(rng.NextU32());
  const std::vector<uint8_t> table = calib::IdentityTable(w, h);
  ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), w, h, stride), RemapTable{table, w, h},
                          GrayView(dst.data(), w, h, stride)),
            Status::kOk);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < stride; ++x) {
      EXPECT_EQ(dst[y * stride + x], x < w ? src[y * stride + x] : 7) << x << "," << y;
    }
  }
}

// The SIMD remap row (SSE2 / NEON) equals the scalar reference bit for bit:
// random coordinates around and across every border (negative, 0, the last
// pixel exactly, one step past it, kRemapOutside, far outside), every
// fraction, row lengths that are and are not multiples of 8, sources from
// 2 px wide, unaligned table bytes and padded rows.
TEST(CalibRectify, SimdRemapRowEqualsScalarReference) {
  // The twin compared is a SIMD row on every target built for (no silent scalar fallback).
#if defined(__SSE2__)
  EXPECT_STREQ(remap::SimdRemapName(), "sse2");
#elif defined(__ARM_NEON)
  EXPECT_STREQ(remap::SimdRemapName(), "neon");
#else
  FAIL() << "no SIMD remap row on this target: " << remap::SimdRemapName();
#endif
  Pcg32 rng(2024);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int sw = 2 + static_cast<int>(rng.NextBelow(trial < 20 ? 6 : 90));
    const int sh = 1 + static_cast<int>(rng.NextBelow(trial < 20 ? 4 : 60));
    const int stride = sw + static_cast<int>(rng.NextBelow(9));
    const int n = 1 + static_cast<int>(rng.NextBelow(70));
    std::vector<uint8_t> src(static_cast<size_t>(stride) * sh);
    for (uint8_t& p : src) p = static_cast<uint8_t>(rng.NextU32());
    const int off = static_cast<int>(rng.NextBelow(4));  // table bytes at any alignment
    std::vector<uint8_t> table(static_cast<size_t>(off) + 4 * static_cast<size_t>(n));
    auto coord = [&](int size) -> int16_t {
      const int max = 32 * (size - 1);
      switch (rng.NextBelow(8)) {
        case 0: return 0;
        case 1: return static_cast<int16_t>(max);
        case 2: return static_cast<int16_t>(max + 1);
        case 3: return static_cast<int16_t>(-1 - static_cast<int>(rng.NextBelow(40)));
        case 4: return kRemapOutside;
        case 5: return static_cast<int16_t>(rng.NextU32());
        case 6: return static_cast<int16_t>(max - static_cast<int>(rng.NextBelow(32)));
        default: return static_cast<int16_t>(rng.NextBelow(static_cast<uint32_t>(max + 1)));
      }
    };
    for (int i = 0; i < n; ++i) {
      const int16_t sx = coord(sw), sy = coord(sh);
      const size_t b = static_cast<size_t>(off) + 4 * static_cast<size_t>(i);
      table[b] = static_cast<uint8_t>(static_cast<uint16_t>(sx));
      table[b + 1] = static_cast<uint8_t>(static_cast<uint16_t>(sx) >> 8);
      table[b + 2] = static_cast<uint8_t>(static_cast<uint16_t>(sy));
      table[b + 3] = static_cast<uint8_t>(static_cast<uint16_t>(sy) >> 8);
    }
    std::vector<uint8_t> ref(static_cast<size_t>(n), 1), simd(static_cast<size_t>(n), 2);
    remap::ScalarRemapRow()(src.data(), stride, sw, sh, table.data() + off, n, ref.data());
    ASSERT_TRUE(remap::SimdRowApplies(sw, stride));
    remap::SimdRemapRow()(src.data(), stride, sw, sh, table.data() + off, n, simd.data());
    ASSERT_EQ(simd, ref) << remap::SimdRemapName() << " trial " << trial << ": " << sw << "x" << sh << " stride "
                         << stride << " n " << n;
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

// RemapBilinear on a full-size smooth table (a rotation, scale and shift) and
// real-looking content equals the scalar rows, and falls back to them where
// the SIMD row does not apply (1 px wide source, stride above 32767).
TEST(CalibRectify, RemapBilinearEqualsScalarRowsOnAWholeImage) {
  const int w = 640 > kMaxImageWidth ? kMaxImageWidth : 640, h = 480 > kMaxImageHeight ? kMaxImageHeight : 480;
  const std::vector<uint8_t> src = SmoothImage(w, h);
  std::vector<uint8_t> table(4 * static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double c = std::cos(0.02), s = std::sin(0.02);
      const double sx = 1.01 * (c * (x - w / 2.0) - s * (y - h / 2.0)) + w / 2.0 + 0.3;
      const double sy = 1.01 * (s * (x - w / 2.0) + c * (y - h / 2.0)) + h / 2.0 - 0.7;
      PutEntry(&table, static_cast<size_t>(y) * w + x, static_cast<int16_t>(std::lround(32 * sx)),
               static_cast<int16_t>(std::lround(32 * sy)));
    }
  }
  std::vector<uint8_t> out(static_cast<size_t>(w) * h), ref(out.size());
  ASSERT_EQ(RemapBilinear(ConstGrayView(src.data(), w, h), RemapTable{table, w, h}, GrayView(out.data(), w, h)),
            Status::kOk);
  for (int y = 0; y < h; ++y) {
    remap::ScalarRemapRow()(src.data(), w, w, h, table.data() + 4 * static_cast<size_t>(y) * w, w,
                            ref.data() + static_cast<size_t>(y) * w);
  }
  EXPECT_EQ(out, ref);
  // A 1-pixel-wide source and a source row stride of 40000 bytes take the scalar rows.
  const int th = 3, tw = 16;
  std::vector<uint8_t> wide(40000 * static_cast<size_t>(th));
  for (size_t i = 0; i < wide.size(); ++i) wide[i] = static_cast<uint8_t>(i * 7 + i / 40000);
  std::vector<uint8_t> t2(4 * static_cast<size_t>(tw) * th);
  for (int i = 0; i < tw * th; ++i) PutEntry(&t2, static_cast<size_t>(i), static_cast<int16_t>(i * 9 % 70),
                                             static_cast<int16_t>(i * 5 % 80));
  for (int src_w : {1, 3}) {
    EXPECT_FALSE(remap::SimdRowApplies(src_w, 40000));
    std::vector<uint8_t> o2(static_cast<size_t>(tw) * th), r2(o2.size());
    ASSERT_EQ(RemapBilinear(ConstGrayView(wide.data(), src_w, th, 40000), RemapTable{t2, tw, th},
                            GrayView(o2.data(), tw, th)),
              Status::kOk);
    for (int y = 0; y < th; ++y) {
      remap::ScalarRemapRow()(wide.data(), 40000, src_w, th, t2.data() + 4 * static_cast<size_t>(y) * tw, tw,
                              r2.data() + static_cast<size_t>(y) * tw);
    }
    EXPECT_EQ(o2, r2);
  }
}

// ---- calibration blob -------------------------------------------------------

calib::CalibrationPayload SmallPayload(int w, int h, bool rectified) {
  calib::CalibrationPayload p;
  p.width = w;
  p.height = h;
  p.rectified_input = rectified;
  p.focal_px = 515.25;
  p.baseline_mm = 89.125;
  p.cx_left = w / 2.0;
  p.cy = h / 2.0;
  p.cx_right = w / 2.0 + 1.5;
  if (!rectified) {
    p.left_table = calib::IdentityTable(w, h);
    p.right_table = calib::IdentityTable(w, h);
    PutEntry(&p.right_table, 0, kRemapOutside, kRemapOutside);
  }
  return p;
}

void PutU32(std::vector<uint8_t>* b, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[off + i] = static_cast<uint8_t>(v >> (8 * i));
}

TEST(CalibBlob, PayloadLayoutIsAsDocumented) {
  const std::vector<uint8_t> b = calib::EncodeCalibrationPayload(SmallPayload(16, 12, false));
  ASSERT_EQ(b.size(), 32u + 2 * 4 * 16 * 12);
  EXPECT_EQ(b[0], 16);
  EXPECT_EQ(b[2], 12);
  EXPECT_EQ(b[4], 0);  // flags
  EXPECT_EQ(b[5], 5);  // frac bits
  auto u32 = [&](size_t o) {
    return static_cast<uint32_t>(b[o] | (b[o + 1] << 8) | (b[o + 2] << 16) | (static_cast<uint32_t>(b[o + 3]) << 24));
  };
  EXPECT_EQ(u32(8), 515u * 65536 + 16384);  // focal Q16.16
  EXPECT_EQ(u32(12), 89125u);               // baseline um
  EXPECT_EQ(u32(16), 8u << 16);             // cx left
  EXPECT_EQ(u32(20), 6u << 16);             // cy
  EXPECT_EQ(u32(24), (9u << 16) + 32768);   // cx right
  EXPECT_EQ(u32(28), 4u * 16 * 12);         // table bytes
  EXPECT_EQ(u32(32 + 4 * 17), (1u << 5) | (1u << (5 + 16)));  // left entry (1, 1) = (32, 32)
}

TEST(CalibBlob, RoundTripFromTheExampleIni) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  calib::CalibrationPayload p;
  std::string err;
  ASSERT_TRUE(calib::BuildCalibration(ini, false, kMaxImageWidth, kMaxImageHeight, &p, &err)) << err;
  const std::vector<uint8_t> blob =
      tools::MakeBlob(BlobKind::kCalibration, kCalibrationPayloadVersion, calib::EncodeCalibrationPayload(p));
  ASSERT_FALSE(blob.empty());
  Calibration c;
  ASSERT_EQ(ParseCalibrationBlob(blob, &c), Status::kOk);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_FALSE(c.rectified_input);
  EXPECT_FALSE(c.swap_inputs);
  EXPECT_EQ(c.focal_q16, std::lround(ini.left.proj[0][0] * 65536));
  EXPECT_EQ(c.cx_left_q16, std::lround(ini.left.proj[0][2] * 65536));
  EXPECT_EQ(c.cy_q16, std::lround(ini.left.proj[1][2] * 65536));
  EXPECT_EQ(c.cx_right_q16, std::lround(ini.right.proj[0][2] * 65536));
  EXPECT_NEAR(c.baseline_um, 89120, 20);  // |T| = 89.12 mm
  // Tables are views into the blob, equal to the host's.
  ASSERT_EQ(c.left.bytes.size(), p.left_table.size());
  EXPECT_GE(c.left.bytes.data(), blob.data());
  EXPECT_LE(c.right.bytes.data() + c.right.bytes.size(), blob.data() + blob.size());
  EXPECT_TRUE(std::equal(c.left.bytes.begin(), c.left.bytes.end(), p.left_table.begin()));
  EXPECT_TRUE(std::equal(c.right.bytes.begin(), c.right.bytes.end(), p.right_table.begin()));
  // Wrong kind or version is refused by the container.
  const std::vector<uint8_t> other =
      tools::MakeBlob(BlobKind::kMlp, kCalibrationPayloadVersion, calib::EncodeCalibrationPayload(p));
  EXPECT_EQ(ParseCalibrationBlob(other, &c), Status::kBlobBadKind);
  const std::vector<uint8_t> v2 = tools::MakeBlob(BlobKind::kCalibration, 2, calib::EncodeCalibrationPayload(p));
  EXPECT_EQ(ParseCalibrationBlob(v2, &c), Status::kBlobBadVersion);
}

TEST(CalibBlob, RectifiedInputHasNoTablesAndSwapExchangesStreams) {
  calib::CalibrationPayload p = SmallPayload(16, 12, true);
  p.swap_inputs = true;
  const std::vector<uint8_t> payload = calib::EncodeCalibrationPayload(p);
  ASSERT_EQ(payload.size(), 32u);
  Calibration c;
  ASSERT_EQ(ParseCalibrationPayload(payload, &c), Status::kOk);
  EXPECT_TRUE(c.rectified_input);
  EXPECT_TRUE(c.swap_inputs);
  EXPECT_TRUE(c.left.bytes.empty());
  const std::vector<uint8_t> a = RandomImage(16, 12, 1), b = RandomImage(16, 12, 2);
  std::vector<uint8_t> ol(a.size()), orr(a.size());
  ASSERT_EQ(RectifyStereo(c, ConstGrayView(a.data(), 16, 12), ConstGrayView(b.data(), 16, 12),
                          GrayView(ol.data(), 16, 12), GrayView(orr.data(), 16, 12)),
            Status::kOk);
  EXPECT_EQ(ol, b);
  EXPECT_EQ(orr, a);
  EXPECT_EQ(RectifyStereo(c, ConstGrayView(a.data(), 16, 11), ConstGrayView(b.data(), 16, 12),
                          GrayView(ol.data(), 16, 12), GrayView(orr.data(), 16, 12)),
            Status::kInvalidArgument);
}

TEST(CalibBlob, RectifyStereoAppliesBothTablesWithoutHeap) {
  const calib::CalibrationPayload p = SmallPayload(16, 12, false);
  const std::vector<uint8_t> payload = calib::EncodeCalibrationPayload(p);
  Calibration c;
  ASSERT_EQ(ParseCalibrationPayload(payload, &c), Status::kOk);
  const std::vector<uint8_t> a = RandomImage(16, 12, 1), b = RandomImage(16, 12, 2);
  std::vector<uint8_t> ol(a.size()), orr(a.size());
  {
    test::HeapGuard guard;
    ASSERT_EQ(RectifyStereo(c, ConstGrayView(a.data(), 16, 12), ConstGrayView(b.data(), 16, 12),
                            GrayView(ol.data(), 16, 12), GrayView(orr.data(), 16, 12)),
              Status::kOk);
    Calibration again;
    ASSERT_EQ(ParseCalibrationPayload(payload, &again), Status::kOk);
    EXPECT_EQ(guard.allocations(), 0) << "engine allocated on the heap";
  }
  EXPECT_EQ(ol, a);
  EXPECT_EQ(orr[0], 0);  // the right table's (0, 0) entry is "outside"
  EXPECT_TRUE(std::equal(orr.begin() + 1, orr.end(), b.begin() + 1));
}

TEST(CalibBlob, RectifyColourUsesTheLeftTableAndCopiesRectifiedInput) {
  const std::vector<uint8_t> a = RandomImage(16 * 3, 12, 9);
  std::vector<Rgb888> src(16 * 12), out(16 * 12);
  for (size_t i = 0; i < src.size(); ++i) src[i] = Rgb888{a[3 * i], a[3 * i + 1], a[3 * i + 2]};
  for (const bool rectified : {false, true}) {
    calib::CalibrationPayload p = SmallPayload(16, 12, rectified);
    if (!rectified) PutEntry(&p.left_table, 5, kRemapOutside, kRemapOutside);
    const std::vector<uint8_t> payload = calib::EncodeCalibrationPayload(p);
    Calibration c;
    ASSERT_EQ(ParseCalibrationPayload(payload, &c), Status::kOk);
    ASSERT_EQ(RectifyColour(c, ConstRgbView(src.data(), 16, 12), RgbView(out.data(), 16, 12)), Status::kOk);
    for (size_t i = 0; i < src.size(); ++i) {
      const Rgb888 want = !rectified && i == 5 ? Rgb888{0, 0, 0} : src[i];
      EXPECT_EQ(out[i], want) << i << (rectified ? " rectified" : "");
    }
    EXPECT_EQ(RectifyColour(c, ConstRgbView(src.data(), 15, 12), RgbView(out.data(), 16, 12)),
              Status::kInvalidArgument);
  }
}

TEST(CalibBlob, NoHeapInTheFullSizeRemap) {
  const calib::SvsIni ini = calib::ExampleSvsIni();
  const std::vector<uint8_t> table =
      calib::QuantizeMap(calib::MakeFloatMap(calib::CameraFromSvs(ini.left), ini.width, ini.height));
  const std::vector<uint8_t> src = SmoothImage(ini.width, ini.height);
  std::vector<uint8_t> dst(src.size());
  const int64_t n = test::CountAllocations([&] {
    EXPECT_EQ(RemapBilinear(ConstGrayView(src.data(), 640, 480), RemapTable{table, 640, 480},
                            GrayView(dst.data(), 640, 480)),
              Status::kOk);
  });
  EXPECT_EQ(n, 0);
}

TEST(CalibBlob, RefusesEveryTruncation) {
  for (bool rectified : {false, true}) {
    const std::vector<uint8_t> payload = calib::EncodeCalibrationPayload(SmallPayload(16, 12, rectified));
    const std::vector<uint8_t> blob = tools::MakeBlob(BlobKind::kCalibration, 1, payload);
    for (size_t n = 0; n < payload.size(); ++n) {
      Calibration c;
      c.width = -7;
      const Status s = ParseCalibrationPayload(std::span<const uint8_t>(payload).first(n), &c);
      EXPECT_EQ(s, Status::kBlobTruncated) << n;
      EXPECT_EQ(c.width, -7) << "output touched on failure";
    }
    for (size_t n = 0; n < blob.size(); n += 13) {
      Calibration c;
      EXPECT_NE(ParseCalibrationBlob(std::span<const uint8_t>(blob).first(n), &c), Status::kOk) << n;
    }
  }
}

TEST(CalibBlob, RefusesEachMalformedField) {
  const std::vector<uint8_t> good = calib::EncodeCalibrationPayload(SmallPayload(16, 12, false));
  Calibration c;
  ASSERT_EQ(ParseCalibrationPayload(good, &c), Status::kOk);
  struct Case {
    const char* name;
    size_t offset;
    uint32_t value;
    int bytes;
    Status want;
    const char* field;  // the field the refusal names (Refusal)
  };
  const Case cases[] = {
      {"width 0", 0, 0, 2, Status::kMalformed, "width"},
      {"height 0", 2, 0, 2, Status::kMalformed, "height"},
      {"width above capacity", 0, static_cast<uint32_t>(kMaxImageWidth + 1), 2, Status::kCapacityExceeded, "width"},
      {"height above capacity", 2, static_cast<uint32_t>(kMaxImageHeight + 1), 2, Status::kCapacityExceeded, "height"},
      {"width changed (table size)", 0, 15, 2, Status::kMalformed, "table_bytes"},
      {"unknown flag", 4, 4, 1, Status::kMalformed, "flags (unknown bits)"},
      {"frac bits", 5, 4, 1, Status::kMalformed, "frac_bits"},
      {"reserved", 6, 1, 2, Status::kMalformed, "reserved"},
      {"focal 0", 8, 0, 4, Status::kMalformed, "focal_q16"},
      {"focal negative", 8, 0x80000000u, 4, Status::kMalformed, "focal_q16"},
      {"focal too large", 8, 16384u << 16, 4, Status::kMalformed, "focal_q16"},
      {"baseline 0", 12, 0, 4, Status::kMalformed, "baseline_um"},
      {"baseline 11 m", 12, 11000000, 4, Status::kMalformed, "baseline_um"},
      {"cx far outside", 16, 100u << 16, 4, Status::kMalformed, "cx_left_q16 (outside the image)"},
      {"cy negative far", 20, static_cast<uint32_t>(-(13 << 16)), 4, Status::kMalformed, "cy_q16 (outside the image)"},
      {"cx right far outside", 24, 33u << 16, 4, Status::kMalformed, "cx_right_q16 (outside the image)"},
      {"table bytes", 28, 4 * 16 * 12 - 4, 4, Status::kMalformed, "table_bytes"},
      {"rectified flag with tables", 4, 1, 1, Status::kMalformed, "table_bytes"},
  };
  for (const Case& k : cases) {
    std::vector<uint8_t> b = good;
    for (int i = 0; i < k.bytes; ++i) b[k.offset + i] = static_cast<uint8_t>(k.value >> (8 * i));
    Refusal why;
    EXPECT_EQ(ParseCalibrationPayload(b, &c, &why), k.want) << k.name;
    ASSERT_NE(why.field, nullptr) << k.name;
    EXPECT_STREQ(why.field, k.field) << k.name;
  }
  // With its value and range where it has one.
  {
    std::vector<uint8_t> b = good;
    PutU32(&b, 12, 11000000);
    Refusal why;
    ASSERT_EQ(ParseCalibrationPayload(b, &c, &why), Status::kMalformed);
    EXPECT_TRUE(why.has_range);
    EXPECT_EQ(why.value, 11000000);
    EXPECT_EQ(why.min, 1);
    EXPECT_EQ(why.max, kCalibMaxBaselineUm);
  }
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(ParseCalibrationPayload(longer, &c), Status::kMalformed);
  // A table_bytes that would overflow 32 + 2 * t if it were trusted.
  std::vector<uint8_t> huge = good;
  PutU32(&huge, 28, 0xffffffffu);
  EXPECT_EQ(ParseCalibrationPayload(huge, &c), Status::kMalformed);
}

TEST(CalibBlob, RandomGarbageIsRefused) {
  Pcg32 rng(99);
  int accepted = 0;
  for (int r = 0; r < 2000; ++r) {
    std::vector<uint8_t> b(rng.NextBelow(200));
    for (uint8_t& x : b) x = static_cast<uint8_t>(rng.NextU32());
    Calibration c;
    accepted += ParseCalibrationPayload(b, &c) == Status::kOk;
    accepted += ParseCalibrationBlob(b, &c) == Status::kOk;
  }
  EXPECT_EQ(accepted, 0);
}

TEST(CalibBlob, BuildRefusesInconsistentFiles) {
  calib::CalibrationPayload p;
  std::string err;
  calib::SvsIni ini = calib::ExampleSvsIni();
  EXPECT_FALSE(calib::BuildCalibration(ini, false, 320, 240, &p, &err));
  EXPECT_NE(err.find("larger than the engine's capacity 320x240"), std::string::npos) << err;
  std::swap(ini.left, ini.right);
  EXPECT_FALSE(calib::BuildCalibration(ini, false, 640, 480, &p, &err));
  ini = calib::ExampleSvsIni();
  ini.right.proj[0][3] = -ini.right.proj[0][3];
  EXPECT_FALSE(calib::BuildCalibration(ini, false, 640, 480, &p, &err));
  EXPECT_NE(err.find("not positive"), std::string::npos) << err;
  ini = calib::ExampleSvsIni();
  ini.right.proj[1][2] += 3;
  EXPECT_FALSE(calib::BuildCalibration(ini, false, 640, 480, &p, &err));
  EXPECT_NE(err.find("not a rectified pair"), std::string::npos) << err;
}

// ---- hpe calib ----------------------------------------------------------------

int Calib(std::vector<std::string> args) {
  args.insert(args.begin(), "calib");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return tools::RunCalib(static_cast<int>(args.size()), argv.data());
}

TEST(CalibCli, ExampleIniToBlobAndCheck) {
  const std::string dir = ::testing::TempDir();
  const std::string ini = dir + "/calib_cli_example.ini", blob = dir + "/calib_cli.blob",
                    cpp = dir + "/calib_cli.cpp";
  ASSERT_EQ(Calib({"--write-example", ini}), 0);
  ASSERT_EQ(Calib({ini, "-o", blob, "--cpp", cpp}), 0);
  std::vector<uint8_t> bytes;
  std::string err;
  ASSERT_TRUE(cli::ReadFile(blob, &bytes, &err)) << err;
  Calibration c;
  ASSERT_EQ(ParseCalibrationBlob(bytes, &c), Status::kOk);
  EXPECT_EQ(c.width, 640);
  std::vector<uint8_t> src;
  ASSERT_TRUE(cli::ReadFile(cpp, &src, &err)) << err;
  EXPECT_NE(std::string(src.begin(), src.end()).find("hpe_calibration_blob"), std::string::npos);
  EXPECT_EQ(Calib({"--check", blob}), 0);
  ASSERT_EQ(Calib({ini, "-o", blob, "--left-right-swap"}), 0);
  ASSERT_TRUE(cli::ReadFile(blob, &bytes, &err)) << err;
  ASSERT_EQ(ParseCalibrationBlob(bytes, &c), Status::kOk);
  EXPECT_TRUE(c.swap_inputs);
}

TEST(CalibCli, ApplyRectifiesAPairLikeTheEngine) {
  const std::string dir = ::testing::TempDir();
  const std::string ini = dir + "/calib_apply.ini", blob = dir + "/calib_apply.blob";
  ASSERT_EQ(Calib({"--write-example", ini, "--scale-to", "320x240"}), 0);
  ASSERT_EQ(Calib({ini, "-o", blob, "--left-right-swap"}), 0);
  io::Image a, b;
  a.width = b.width = 320;
  a.height = b.height = 240;
  a.pixels = SmoothImage(320, 240);
  b.pixels = RandomImage(320, 240, 4);
  std::string err;
  ASSERT_TRUE(io::WritePnm(dir + "/calib_apply_a.pgm", a, &err)) << err;
  ASSERT_TRUE(io::WritePnm(dir + "/calib_apply_b.pgm", b, &err)) << err;
  ASSERT_EQ(Calib({"--apply", blob, dir + "/calib_apply_a.pgm", dir + "/calib_apply_b.pgm", "-o", dir + "/calib_apply"}),
            0);
  io::Image l, r;
  ASSERT_TRUE(io::ReadPnm(dir + "/calib_apply-left.pgm", &l, &err)) << err;
  ASSERT_TRUE(io::ReadPnm(dir + "/calib_apply-right.pgm", &r, &err)) << err;
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(cli::ReadFile(blob, &bytes, &err)) << err;
  Calibration c;
  ASSERT_EQ(ParseCalibrationBlob(bytes, &c), Status::kOk);
  std::vector<uint8_t> want(320 * 240);
  // Swapped: the second stream (b) is the left camera.
  ASSERT_EQ(RemapBilinear(ConstGrayView(b.pixels.data(), 320, 240), c.left, GrayView(want.data(), 320, 240)),
            Status::kOk);
  EXPECT_EQ(l.pixels, want);
  ASSERT_EQ(RemapBilinear(ConstGrayView(a.pixels.data(), 320, 240), c.right, GrayView(want.data(), 320, 240)),
            Status::kOk);
  EXPECT_EQ(r.pixels, want);
  EXPECT_EQ(Calib({"--apply", blob, dir + "/calib_apply_a.pgm", "-o", dir + "/x"}), 2);
  EXPECT_EQ(Calib({"--apply", blob, dir + "/calib_apply_a.pgm", dir + "/calib_apply_b.pgm"}), 2);
  EXPECT_EQ(Calib({"--apply", blob, dir + "/nope.pgm", dir + "/calib_apply_b.pgm", "-o", dir + "/x"}), 1);
}

TEST(CalibCli, ExitCodes) {
  const std::string dir = ::testing::TempDir();
  const std::string bad = dir + "/calib_cli_bad.ini";
  const std::string text = "# SVS Engine v 4.4\n[image]\nwidth 640\n";
  std::string err;
  ASSERT_TRUE(cli::WriteFileAtomic(bad, text.data(), text.size(), &err)) << err;
  EXPECT_EQ(Calib({"--help"}), 0);
  EXPECT_EQ(Calib({}), 2);                                   // no input
  EXPECT_EQ(Calib({bad}), 2);                                // no -o
  EXPECT_EQ(Calib({bad, "-o", dir + "/x.blob", "--frob"}), 2);  // unknown option
  EXPECT_EQ(Calib({bad, "-o", dir + "/x.blob"}), 1);        // malformed file
  EXPECT_EQ(Calib({dir + "/does_not_exist.ini", "-o", dir + "/x.blob"}), 1);
  EXPECT_EQ(Calib({"--check", bad}), 1);                     // not a blob
  EXPECT_EQ(Calib({"--check", bad, "-o", "y"}), 2);
}

}  // namespace
}  // namespace hpe::stereo
