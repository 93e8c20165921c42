// engine/core/angle_math.h and looking.h against double geometry written
// here (the face direction of tools/synth HeadRotation), the thesis-free
// geometry cases of issue 11, hysteresis, minimum frames and flicker.
#include "engine/filter/looking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/core/angle_math.h"
#include "tests/support/heap_guard.h"

namespace hpe::filter {
namespace {

constexpr double kPi = 3.14159265358979323846;
double Rad(double d) { return d * kPi / 180.0; }
double Deg(double r) { return r * 180.0 / kPi; }

AngleQ8 Q8(double deg) { return AngleQ8::FromRaw(static_cast<int16_t>(std::lround(deg * 256.0))); }

// The face direction of R = RotY(-pan) RotX(-tilt) RotZ(roll) applied to the
// head frame's face axis (0, 0, -1), multiplied out by hand.
void FaceDirection(double pan, double tilt, double d[3]) {
  const double p = Rad(pan), t = Rad(tilt);
  // RotX(-t) (0,0,-1) = (0, -sin t, -cos t); RotY(-p) (x,y,z) = (x cos p - z sin p, y, x sin p + z cos p).
  const double x = 0, y = -std::sin(t), z = -std::cos(t);
  d[0] = x * std::cos(p) - z * std::sin(p);
  d[1] = y;
  d[2] = x * std::sin(p) + z * std::cos(p);
}

double RefOffAxis(double pan, double tilt, double x, double y, double z) {
  double d[3];
  FaceDirection(pan, tilt, d);
  const double n = std::sqrt(x * x + y * y + z * z);
  const double v[3] = {-x / n, -y / n, -z / n};
  const double dot = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
  const double c[3] = {d[1] * v[2] - d[2] * v[1], d[2] * v[0] - d[0] * v[2], d[0] * v[1] - d[1] * v[0]};
  return Deg(std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot));
}

double OffAxis(double pan, double tilt, int x, int y, int z) {
  GazeInput in;
  in.pan = Q8(pan);
  in.tilt = Q8(tilt);
  in.x_mm = x;
  in.y_mm = y;
  in.z_mm = z;
  return OffAxisDegQ8(in) / 256.0;
}

TEST(AngleMath, SinAndCosAgainstStdOnEveryQ8Angle) {
  double max_err = 0;
  for (int32_t a = -400 * 256; a <= 400 * 256; ++a) {
    const double s = SinDegQ30(a) / 1073741824.0, c = CosDegQ30(a) / 1073741824.0;
    max_err = std::max(max_err, std::fabs(s - std::sin(Rad(a / 256.0))));
    max_err = std::max(max_err, std::fabs(c - std::cos(Rad(a / 256.0))));
    ASSERT_EQ(SinDegQ30(-a), -SinDegQ30(a)) << a;
    ASSERT_EQ(CosDegQ30(-a), CosDegQ30(a)) << a;
  }
  EXPECT_LE(max_err, 1.2e-5);
  EXPECT_EQ(SinDegQ30(90 * 256), 1 << 30);
  EXPECT_EQ(SinDegQ30(0), 0);
  EXPECT_EQ(CosDegQ30(0), 1 << 30);
  EXPECT_EQ(SinDegQ30(30 * 256), 1 << 29);  // sin 30 = 1/2 exactly at a table node
  EXPECT_EQ(CosDegQ30(90 * 256), 0);
  std::printf("sin/cos max error %.3g\n", max_err);
}

TEST(AngleMath, TablesMatchStdToTheLastBit) {
  for (int k = 0; k <= 180; ++k) {
    EXPECT_NEAR(detail::kSinHalfDeg.v[k], std::round(std::sin(Rad(k * 0.5)) * 1073741824.0), 1.0) << k;
  }
  for (int j = 0; j <= 128; ++j) {
    EXPECT_NEAR(detail::kAtan.v[j], std::round(Deg(std::atan(j / 128.0)) * 65536.0), 1.0) << j;
  }
  EXPECT_EQ(detail::kAtan.v[128], 45 * 65536);
}

TEST(AngleMath, Atan2AgainstStd) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int64_t> small(-5000, 5000), big(-(int64_t{1} << 61), int64_t{1} << 61);
  double max_err = 0;
  for (int i = 0; i < 200'000; ++i) {
    const int64_t y = i % 2 ? small(rng) : big(rng), x = i % 2 ? small(rng) : big(rng);
    if (x == 0 && y == 0) continue;
    const double got = Atan2DegQ16(y, x) / 65536.0;
    const double want = Deg(std::atan2(static_cast<double>(y), static_cast<double>(x)));
    double err = std::fabs(got - want);
    if (err > 180) err = 360 - err;  // +-180 on the negative x axis
    max_err = std::max(max_err, err);
    if (y != 0) {
      ASSERT_EQ(Atan2DegQ16(-y, x), -Atan2DegQ16(y, x));
    }
  }
  EXPECT_LE(max_err, 0.0004);
  EXPECT_EQ(Atan2DegQ16(0, 0), 0);
  EXPECT_EQ(Atan2DegQ16(0, 5), 0);
  EXPECT_EQ(Atan2DegQ16(5, 0), 90 * 65536);
  EXPECT_EQ(Atan2DegQ16(0, -5), 180 * 65536);
  EXPECT_EQ(Atan2DegQ16(-7, -7), -135 * 65536);
  std::printf("atan2 max error %.3g deg\n", max_err);
}

TEST(Looking, OffAxisAgainstDoubleGeometry) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-90, 90), xy(-3000, 3000), z(300, 6000);
  double max_err = 0;
  for (int i = 0; i < 100'000; ++i) {
    const double pan = std::round(ang(rng) * 256) / 256, tilt = std::round(ang(rng) * 256) / 256;
    const int x = static_cast<int>(xy(rng)), y = static_cast<int>(xy(rng)), zz = static_cast<int>(z(rng));
    max_err = std::max(max_err, std::fabs(OffAxis(pan, tilt, x, y, zz) - RefOffAxis(pan, tilt, x, y, zz)));
  }
  EXPECT_LE(max_err, 0.01);
  std::printf("off-axis max error %.4f deg\n", max_err);
}

TEST(Looking, GeometryCases) {
  // Straight ahead, facing the camera.
  EXPECT_NEAR(OffAxis(0, 0, 0, 0, 2000), 0.0, 0.005);
  // 1 m to the right at 2 m, facing straight ahead (along -z): off by atan(0.5).
  const double a = Deg(std::atan(0.5));  // 26.565
  EXPECT_NEAR(OffAxis(0, 0, 1000, 0, 2000), a, 0.01);
  // It must turn toward the camera, i.e. toward image left: pan = -26.6.
  EXPECT_NEAR(OffAxis(-a, 0, 1000, 0, 2000), 0.0, 0.01);
  EXPECT_NEAR(OffAxis(+a, 0, 1000, 0, 2000), 2 * a, 0.01);  // the wrong way
  // On the left, the other way round.
  EXPECT_NEAR(OffAxis(a, 0, -1000, 0, 2000), 0.0, 0.01);
  // 1 m above the camera (y up is negative): it must look down (tilt < 0).
  EXPECT_NEAR(OffAxis(0, -a, 0, -1000, 2000), 0.0, 0.01);
  EXPECT_NEAR(OffAxis(0, a, 0, -1000, 2000), 2 * a, 0.01);
  // Facing away.
  EXPECT_NEAR(OffAxis(90, 0, 0, 0, 2000), 90.0, 0.01);
  // Behind the camera plane: never.
  EXPECT_EQ(OffAxis(0, 0, 0, 0, 0), 180.0);
  EXPECT_EQ(OffAxis(0, 0, 0, 0, -100), 180.0);
  // Huge coordinates are clamped, not overflowed.
  EXPECT_NEAR(OffAxis(0, 0, 0, 0, INT32_MAX), 0.0, 0.005);
  EXPECT_GE(OffAxis(0, 0, INT32_MIN, INT32_MAX, INT32_MAX), 0.0);

  LookingDetector det;
  ASSERT_EQ(det.Init(LookingParams{}), Status::kOk);
  GazeInput side;
  side.x_mm = 1000;
  side.z_mm = 2000;
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(det.Update(side)) << "facing ahead 1 m to the side";
  side.pan = Q8(-a);
  for (int i = 0; i < 3; ++i) det.Update(side);
  EXPECT_TRUE(det.looking()) << "turned toward the camera";
  side.pan = Q8(-a + 14);  // still inside 15 degrees
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(det.Update(side));
  det.Reset();
  GazeInput ahead;
  ahead.z_mm = 2000;
  det.Update(ahead);
  det.Update(ahead);
  EXPECT_FALSE(det.looking()) << "two frames are fewer than min_frames";
  EXPECT_TRUE(det.Update(ahead));
}

TEST(Looking, HysteresisAndMinimumFrames) {
  LookingParams p;
  p.cone_deg_q8 = 15 * 256;
  p.exit_margin_deg_q8 = 5 * 256;
  p.min_frames = 4;
  LookingDetector det;
  ASSERT_EQ(det.Init(p), Status::kOk);
  auto at = [](double off) {  // head straight ahead, off-axis angle = pan
    GazeInput in;
    in.pan = Q8(off);
    in.z_mm = 1500;
    return in;
  };
  // 17 degrees is outside the cone: never enters.
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(det.Update(at(17)));
  // 14 degrees: enters after 4 frames.
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(det.Update(at(14)));
  EXPECT_TRUE(det.Update(at(14)));
  // 18 and 19.9 degrees stay inside cone + margin: stays.
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(det.Update(at(i % 2 ? 18 : 19.9)));
  // Three frames at 25 then one at 10: the run is broken, still looking.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(det.Update(at(25)));
  EXPECT_TRUE(det.Update(at(10)));
  // Frames without a pose count as not looking, with the same minimum.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(det.UpdateNoPose());
  EXPECT_FALSE(det.UpdateNoPose());
  EXPECT_EQ(det.last_off_axis_deg_q8(), 180 * 256);
  // Back in; then 21 degrees for 4 frames drops it.
  for (int i = 0; i < 4; ++i) det.Update(at(0));
  EXPECT_TRUE(det.looking());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(det.Update(at(21)));
  EXPECT_FALSE(det.Update(at(21)));

  // min_frames = 1 changes at once.
  p.min_frames = 1;
  ASSERT_EQ(det.Init(p), Status::kOk);
  EXPECT_TRUE(det.Update(at(3)));
  EXPECT_FALSE(det.Update(at(20.5)));
}

TEST(Looking, NoFlickerOnANoisyBoundary) {
  // Filtered pan wandering around the cone edge (15 +- noise of 1.5 degrees std).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.5);
  LookingDetector det;
  ASSERT_EQ(det.Init(LookingParams{}), Status::kOk);
  int changes = 0, naive_changes = 0;
  bool last = false, naive_last = false;
  for (int i = 0; i < 3000; ++i) {
    GazeInput in;
    const double off = 15.0 + noise(rng);
    in.pan = Q8(off);
    in.tilt = Q8(0);
    in.x_mm = 0;
    in.z_mm = 2000;
    const bool f = det.Update(in);
    changes += f != last ? 1 : 0;
    last = f;
    const bool naive = off <= 15.0;
    naive_changes += naive != naive_last ? 1 : 0;
    naive_last = naive;
  }
  EXPECT_LE(changes, 1);          // enters once and stays
  EXPECT_GT(naive_changes, 500);  // a bare threshold flickers
  std::printf("noisy boundary: %d flag changes (a bare threshold: %d) in 3000 frames\n", changes, naive_changes);
}

TEST(Looking, ParamsAndInit) {
  EXPECT_EQ(LookingParams{}.Validate(), Status::kOk);
  LookingDetector det;
  GazeInput ahead;
  ahead.z_mm = 1000;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(det.Update(ahead)) << "not initialised";
  auto bad = [&](auto edit) {
    LookingParams p;
    edit(p);
    return det.Init(p);
  };
  EXPECT_EQ(bad([](LookingParams& p) { p.cone_deg_q8 = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.cone_deg_q8 = 90 * 256 + 1; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.exit_margin_deg_q8 = -1; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.exit_margin_deg_q8 = 30 * 256 + 1; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.min_frames = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.min_frames = 1001; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](LookingParams& p) { p.min_frames = 1000; }), Status::kOk);
}

TEST(Looking, NoHeapAllocations) {
  LookingDetector det;
  const int64_t n = hpe::test::CountAllocations([&] {
    if (det.Init(LookingParams{}) != Status::kOk) return;
    for (int i = 0; i < 1000; ++i) {
      GazeInput in;
      in.pan = AngleQ8::FromRaw(static_cast<int16_t>((i * 97) % 8000 - 4000));
      in.x_mm = i - 500;
      in.z_mm = 1500;
      (void)det.Update(in);
      if (i % 50 == 0) (void)det.UpdateNoPose();
    }
  });
  EXPECT_EQ(n, 0);
}

}  // namespace
}  // namespace hpe::filter
