// engine/filter/kalman.h against the double reference (kalman_reference.h),
// over noisy constant-velocity and minimum-jerk motions with gaps, for 10^4
// and 10^6 frames; the documented rules for gaps, restarts and timestamps;
// mirror symmetry; zero heap; and a CRC of 10^5 outputs that must be the same
// on x86-64, aarch64 and armhf.
#include "engine/filter/kalman.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "engine/core/crc32.h"
#include "engine/core/prng.h"
#include "engine/core/rounding.h"
#include "tests/filter/kalman_reference.h"
#include "tests/support/heap_guard.h"

namespace hpe::filter {
namespace {

using test::RefKalman;

constexpr int64_t kFrameUs = 66'667;  // 15 frames per second

struct Frame {
  int64_t t_us = 0;
  bool measured = false;
  int16_t z_raw = 0;  // AngleQ8 raw
  double truth = 0;
};

AngleQ8 Q8(double deg) {
  const double v = std::round(deg * 256.0);
  return AngleQ8::FromRaw(static_cast<int16_t>(std::clamp(v, -32767.0, 32767.0)));
}

// The reference's angle in the output's range, +-(128 - 1/256) degrees.
double Saturated(double deg) { return std::clamp(deg, -32767.0 / 256, 32767.0 / 256); }

double MinJerk(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

// Noisy head motion: alternating constant-velocity stretches and
// minimum-jerk gaze shifts with fixations, timestamps with jitter and
// dropped frames, runs of frames without a measurement (some longer than the
// filter's reset), Gaussian measurement noise of `sigma` degrees.
std::vector<Frame> MakeSequence(int n, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Frame> out;
  out.reserve(static_cast<size_t>(n));
  int64_t t = 1'000'000;
  double angle = 0, from = 0, to = 0, vel = 0, seg_t = 0, seg_len = 0;
  int mode = 0;  // 0 constant velocity, 1 minimum jerk shift, 2 fixation
  int gap_left = 0;
  double prev_t = 0;
  for (int i = 0; i < n; ++i) {
    const int64_t step = kFrameUs + static_cast<int64_t>((u(rng) - 0.5) * 10'000) + (u(rng) < 0.03 ? kFrameUs : 0);
    t += step;
    const double dt = (t - prev_t) * 1e-6;
    prev_t = static_cast<double>(t);
    seg_t += i == 0 ? 0 : dt;
    if (seg_t >= seg_len) {
      seg_t = 0;
      mode = (mode + 1) % 3;
      from = angle;
      if (mode == 0) {
        vel = (u(rng) - 0.5) * 120;  // +-60 deg/s
        seg_len = 0.5 + 2 * u(rng);
      } else if (mode == 1) {
        to = -80 + 160 * u(rng);
        seg_len = 0.3 + std::fabs(to - from) / (80 + 80 * u(rng));
      } else {
        seg_len = 0.2 + 1.2 * u(rng);
      }
    }
    if (mode == 0) {
      angle += vel * (i == 0 ? 0 : dt);
      if (angle > 85 || angle < -85) {
        vel = -vel;
        angle = std::clamp(angle, -85.0, 85.0);
      }
    } else if (mode == 1) {
      angle = from + (to - from) * MinJerk(std::min(1.0, seg_t / seg_len));
    }
    if (gap_left == 0 && u(rng) < 0.02) gap_left = 1 + static_cast<int>(u(rng) * 24);  // up to 24 frames
    Frame f;
    f.t_us = t;
    f.truth = angle;
    f.measured = gap_left == 0;
    if (gap_left > 0) --gap_left;
    f.z_raw = Q8(angle + noise(rng)).raw();
    out.push_back(f);
  }
  return out;
}

struct Errors {
  double max_out = 0;    // |AngleQ8 output - reference|, degrees
  double max_state = 0;  // |Q32 state - reference|, degrees
  double max_vel = 0;    // deg/s
  int valid_mismatch = 0;
  int valid_frames = 0;
  double filtered_abs = 0, raw_abs = 0;
  int scored = 0;
};

Errors RunAgainstReference(const KalmanParams& p, const std::vector<Frame>& seq) {
  AngleKalman k;
  EXPECT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  Errors e;
  for (const Frame& f : seq) {
    if (f.measured) {
      EXPECT_EQ(k.Update(f.t_us, AngleQ8::FromRaw(f.z_raw)), Status::kOk);
      ref.Update(f.t_us, f.z_raw / 256.0);
    } else {
      EXPECT_EQ(k.Predict(f.t_us), Status::kOk);
      ref.Predict(f.t_us);
    }
    if (k.valid() != ref.valid()) {
      ++e.valid_mismatch;
      continue;
    }
    if (!k.valid()) continue;
    ++e.valid_frames;
    e.max_out = std::max(e.max_out, std::fabs(k.angle().raw() / 256.0 - Saturated(ref.angle())));
    e.max_state = std::max(e.max_state, std::fabs(std::ldexp(static_cast<double>(k.angle_q32()), -32) - ref.angle()));
    e.max_vel = std::max(e.max_vel, std::fabs(std::ldexp(static_cast<double>(k.velocity_q32()), -32) - ref.velocity()));
    if (f.measured) {
      e.filtered_abs += std::fabs(k.angle().raw() / 256.0 - f.truth);
      e.raw_abs += std::fabs(f.z_raw / 256.0 - f.truth);
      ++e.scored;
    }
  }
  return e;
}

KalmanParams TestParams() {
  KalmanParams p;
  p.q_q8 = 3000u * 256u;
  p.r_q8 = 64u * 256u;  // 8 degrees
  p.reset_after_frames = 15;
  return p;
}

TEST(KalmanParams, DefaultsAreValidAndBadValuesRefused) {
  EXPECT_EQ(KalmanParams{}.Validate(), Status::kOk);
  auto bad = [](auto edit) {
    KalmanParams p;
    edit(p);
    AngleKalman k;
    const Status s = k.Init(p);
    EXPECT_EQ(k.Update(0, AngleQ8::FromInt(1)), s == Status::kOk ? Status::kOk : Status::kNotInitialised);
    return s;
  };
  EXPECT_EQ(bad([](KalmanParams& p) { p.q_q8 = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.q_q8 = 256'000'001u; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.q_q8 = 256'000'000u; }), Status::kOk);
  EXPECT_EQ(bad([](KalmanParams& p) { p.r_q8 = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.r_q8 = 8'294'401u; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.reset_after_frames = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.reset_after_frames = 10001; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.init_angle_var_q8 = 8'294'401u; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.init_velocity_var_q8 = 0; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.init_velocity_var_q8 = 256'000'001u; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.max_gap_us = 999; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.max_gap_us = 10'000'001; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.fade_gate_q8 = 255; }), Status::kInvalidArgument);
  EXPECT_EQ(bad([](KalmanParams& p) { p.fade_gate_q8 = 256; }), Status::kOk);
  EXPECT_EQ(bad([](KalmanParams& p) { p.fade_gate_q8 = 16384; }), Status::kOk);
  EXPECT_EQ(bad([](KalmanParams& p) { p.fade_gate_q8 = 16385; }), Status::kInvalidArgument);

  PoseFilterParams pp;
  PoseFilter pf;
  EXPECT_EQ(pf.Init(pp), Status::kOk);
  pp.roll.r_q8 = 0;
  EXPECT_EQ(pf.Init(pp), Status::kInvalidArgument);
  EXPECT_EQ(PoseFilter{}.Predict(0), Status::kNotInitialised);
}

TEST(Kalman, CallsBeforeInitAreRefused) {
  AngleKalman k;
  EXPECT_EQ(k.Update(0, AngleQ8::FromInt(3)), Status::kNotInitialised);
  EXPECT_EQ(k.Predict(0), Status::kNotInitialised);
  EXPECT_FALSE(k.valid());
}

TEST(Kalman, FirstMeasurementStartsTheState) {
  AngleKalman k;
  ASSERT_EQ(k.Init(TestParams()), Status::kOk);
  EXPECT_FALSE(k.valid());
  EXPECT_EQ(k.Predict(0), Status::kOk);  // nothing to predict
  EXPECT_FALSE(k.valid());
  ASSERT_EQ(k.Update(5'000'000, AngleQ8::FromRatio(-755, 20)), Status::kOk);  // -37.75 deg
  EXPECT_TRUE(k.valid());
  EXPECT_EQ(k.angle().raw(), -37 * 256 - 192);
  EXPECT_EQ(k.velocity_q8(), 0);
  EXPECT_EQ(k.angle_variance_q8(), 64u * 256u);  // init_angle_var 0 = r
}

// Issue 11 must-show: fixed point against the float reference within 0.05
// degrees over a 10 000-frame sequence.
TEST(Kalman, FixedPointMatchesTheDoubleReferenceOver10000Frames) {
  const std::vector<Frame> seq = MakeSequence(10'000, 8.0, 11);
  const int measured = static_cast<int>(std::count_if(seq.begin(), seq.end(), [](const Frame& f) { return f.measured; }));
  ASSERT_LT(measured, 9'700);  // the sequence has gaps
  const Errors e = RunAgainstReference(TestParams(), seq);
  EXPECT_EQ(e.valid_mismatch, 0);
  EXPECT_GT(e.valid_frames, 9'400);  // the rest: forgotten after gaps of 15 frames or more
  EXPECT_LE(e.max_out, 0.05);
  // The output is rounded to 1/256 degree; the Q32 state itself is far closer.
  EXPECT_LE(e.max_out, 1.0 / 512 + 1e-6);
  EXPECT_LE(e.max_state, 1e-5);
  EXPECT_LE(e.max_vel, 1e-3);
  // The filter helps on this motion (8 degree noise): an independent sanity check.
  EXPECT_LT(e.filtered_abs / e.scored, 0.8 * e.raw_abs / e.scored);
  std::printf("10k frames: max |fixed - double| %.6f deg (state %.3g deg, velocity %.3g deg/s); mean abs error raw %.3f, "
              "filtered %.3f deg\n",
              e.max_out, e.max_state, e.max_vel, e.raw_abs / e.scored, e.filtered_abs / e.scored);
}

// The fading step for fast turns (fade_gate_q8): fixed point against the
// reference within 0.05 degrees over 10 000 frames where it acts often, and
// over the parameter corners.
TEST(Kalman, FadingMatchesTheDoubleReference) {
  KalmanParams p = TestParams();
  p.fade_gate_q8 = 4u * 256u;
  const std::vector<Frame> seq = MakeSequence(10'000, 8.0, 11);
  const Errors e = RunAgainstReference(p, seq);
  EXPECT_EQ(e.valid_mismatch, 0);
  EXPECT_LE(e.max_out, 0.05);
  EXPECT_LE(e.max_state, 1e-3);
  RefKalman ref(p);
  for (const Frame& f : seq) f.measured ? ref.Update(f.t_us, f.z_raw / 256.0) : ref.Predict(f.t_us);
  EXPECT_GT(ref.fades(), 100);  // the step is exercised
  std::printf("fading, 10k frames: %d fades, max |fixed - double| %.6f deg (state %.3g deg); mean abs error raw %.3f, "
              "filtered %.3f deg\n",
              ref.fades(), e.max_out, e.max_state, e.raw_abs / e.scored, e.filtered_abs / e.scored);
  for (uint32_t gate : {256u, 9u * 256u, 16384u}) {
    for (uint32_t r : {1u, 256u, 400u * 256u, 8'294'400u}) {
      KalmanParams c = TestParams();
      c.fade_gate_q8 = gate;
      c.r_q8 = r;
      const Errors ce = RunAgainstReference(c, MakeSequence(3'000, 5.0, gate ^ r));
      EXPECT_EQ(ce.valid_mismatch, 0) << gate << " " << r;
      EXPECT_LE(ce.max_out, 0.05) << "gate " << gate << " r_q8 " << r;
    }
  }
}

// What the step is for: quick turns as the demo's person makes them (0 ->
// +60 -> -60 -> 0 degrees in 6, 9 and 7 frames at 15 frames/s: up to 375
// deg/s)
// measured with about 6 degrees of noise by a filter that expects a steady
// head (the default model's r = 293 deg^2, q = 3738 deg^2/s^3). Without
// fading it lags behind each turn (mean error twice the raw one); with it,
// the error is clearly smaller; on a head that holds still it smooths as
// before.
TEST(Kalman, FadingFollowsAFastTurn) {
  KalmanParams p;
  p.q_q8 = 3738u * 256u;
  p.r_q8 = 293u * 256u;
  KalmanParams f = p;
  f.fade_gate_q8 = 4u * 256u;
  struct Run {
    double err = 0, raw = 0, overshoot = 0;
  };
  auto run = [&](const KalmanParams& kp, bool turning) {
    AngleKalman k;
    EXPECT_EQ(k.Init(kp), Status::kOk);
    Run out;
    Pcg32 noise(5);
    const int n = 70;
    for (int i = 0; i < n; ++i) {
      auto shift = [&](int start, int frames) { return MinJerk(std::clamp((i - start) / double(frames), 0.0, 1.0)); };
      const double truth = turning ? 60 * shift(10, 6) - 120 * shift(18, 9) + 60 * shift(29, 7) : 20.0;
      double z = truth;
      for (int j = 0; j < 3; ++j) z += (static_cast<int32_t>(noise.NextBelow(2049)) - 1024) / 256.0 * 1.44;
      EXPECT_EQ(k.Update(int64_t{i} * kFrameUs, Q8(z)), Status::kOk);
      const double a = k.angle().raw() / 256.0;
      out.err += std::fabs(a - truth) / n;
      out.raw += std::fabs(z - truth) / n;
      out.overshoot = std::max(out.overshoot, std::fabs(a) - 60.0);
    }
    return out;
  };
  const Run plain = run(p, true), fading = run(f, true);
  const Run plain_still = run(p, false), fading_still = run(f, false);
  std::printf("fast turns: raw %.2f, filtered %.2f (overshoot %.1f), with fading %.2f (overshoot %.1f) deg; still head: "
              "raw %.2f, filtered %.2f, with fading %.2f deg\n",
              plain.raw, plain.err, plain.overshoot, fading.err, fading.overshoot, plain_still.raw, plain_still.err,
              fading_still.err);
  EXPECT_LT(fading.err, 0.9 * plain.err);
  EXPECT_LT(fading_still.err, 1.2 * plain_still.err + 0.2);
}

// Other parameter corners: tiny and huge q and r, long resets.
TEST(Kalman, MatchesTheReferenceAcrossTheParameterRange) {
  const uint32_t qs[] = {1u, 256u, 3000u * 256u, 256'000'000u};
  const uint32_t rs[] = {1u, 256u, 400u * 256u, 8'294'400u};
  for (uint32_t q : qs) {
    for (uint32_t r : rs) {
      KalmanParams p = TestParams();
      p.q_q8 = q;
      p.r_q8 = r;
      p.reset_after_frames = 30;
      const Errors e = RunAgainstReference(p, MakeSequence(3'000, 5.0, q ^ r));
      EXPECT_EQ(e.valid_mismatch, 0) << q << " " << r;
      EXPECT_LE(e.max_out, 0.05) << "q_q8 " << q << " r_q8 " << r;
      EXPECT_LE(e.max_state, 1e-4) << "q_q8 " << q << " r_q8 " << r;
    }
  }
}

// 10^6 frames (about 18.5 hours at 15 frames/s): no drift, no overflow (the
// host-asan build runs this under UBSan), the covariance settles to the
// reference's steady state.
TEST(Kalman, AMillionFramesWithoutDriftOrOverflow) {
  KalmanParams p = TestParams();
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  Pcg32 rng(2026);
  double max_err = 0, max_state = 0;
  int64_t t = 0;
  double max_p00 = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    t += kFrameUs + rng.NextInRange(-3000, 3000);
    // A slow sine of +-70 degrees plus uniform noise of +-12 degrees, gaps of 3 frames every 997.
    const double truth = 70.0 * std::sin(i * 0.0021);
    const double z = truth + (static_cast<int32_t>(rng.NextBelow(6145)) - 3072) / 256.0;
    if (i % 997 < 3 && i > 10) {
      ASSERT_EQ(k.Predict(t), Status::kOk);
      ref.Predict(t);
    } else {
      const AngleQ8 zq = Q8(z);
      ASSERT_EQ(k.Update(t, zq), Status::kOk);
      ref.Update(t, zq.raw() / 256.0);
    }
    ASSERT_TRUE(k.valid());
    max_err = std::max(max_err, std::fabs(k.angle().raw() / 256.0 - ref.angle()));
    max_state = std::max(max_state, std::fabs(std::ldexp(static_cast<double>(k.angle_q32()), -32) - ref.angle()));
    if (i % 997 >= 3) max_p00 = std::max(max_p00, std::ldexp(static_cast<double>(k.p00_q32()), -32));
  }
  EXPECT_LE(max_err, 0.05);
  EXPECT_LE(max_state, 1e-5);
  EXPECT_LE(max_p00, 64.0);  // after a measurement never above r
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p00_q32()), -32), ref.p00(), 1e-5 * ref.p00() + 1e-6);
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p01_q32()), -32), ref.p01(), 1e-5 * std::fabs(ref.p01()) + 1e-6);
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p11_q32()), -32), ref.p11(), 1e-5 * ref.p11() + 1e-6);
  std::printf("10^6 frames: max |fixed - double| %.6f deg (state %.3g deg), steady P00 %.4f deg^2\n", max_err,
              max_state, ref.p00());

  // A constant measurement for 10^6 frames stays exactly where it is.
  AngleKalman c;
  ASSERT_EQ(c.Init(p), Status::kOk);
  const AngleQ8 z = AngleQ8::FromRatio(751, 20);  // 37.55 -> raw 9613
  for (int i = 0; i < 1'000'000; ++i) ASSERT_EQ(c.Update(int64_t{i} * kFrameUs, z), Status::kOk);
  EXPECT_EQ(c.angle(), z);
  EXPECT_EQ(c.angle_q32(), int64_t{z.raw()} << 24);
  EXPECT_EQ(c.velocity_q32(), 0);
}

// 10^6 frames with the fading step on: no overflow (UBSan in host-asan), the
// same outputs as the reference, P00 after a measurement still below r.
TEST(Kalman, AMillionFramesWithFadingWithoutDriftOrOverflow) {
  KalmanParams p = TestParams();
  p.fade_gate_q8 = 4u * 256u;
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  Pcg32 rng(2027);
  double max_err = 0, max_p00 = 0;
  int64_t t = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    t += kFrameUs + rng.NextInRange(-3000, 3000);
    // A sine of +-70 degrees, a jump of 90 degrees every 5003 frames, noise of +-12 degrees.
    const double truth = 70.0 * std::sin(i * 0.0021) + ((i / 5003) % 2 == 0 ? 0.0 : 90.0);
    const double z = truth + (static_cast<int32_t>(rng.NextBelow(6145)) - 3072) / 256.0;
    const AngleQ8 zq = Q8(z);
    ASSERT_EQ(k.Update(t, zq), Status::kOk);
    ref.Update(t, zq.raw() / 256.0);
    max_err = std::max(max_err, std::fabs(k.angle().raw() / 256.0 - Saturated(ref.angle())));
    max_p00 = std::max(max_p00, std::ldexp(static_cast<double>(k.p00_q32()), -32));
  }
  EXPECT_LE(max_err, 0.05);
  EXPECT_LE(max_p00, 64.0);
  EXPECT_GT(ref.fades(), 1000);
  std::printf("10^6 frames with fading: %d fades, max |fixed - double| %.6f deg\n", ref.fades(), max_err);
}

// The largest covariance the parameter ranges allow: q, the first velocity
// variance and r at their maxima, a prediction over the longest gap (10 s).
// Nothing saturates: the fixed point still equals the reference.
TEST(Kalman, TheLargestCovarianceDoesNotSaturate) {
  KalmanParams p;
  p.q_q8 = 256'000'000u;
  p.r_q8 = 8'294'400u;
  p.init_velocity_var_q8 = 256'000'000u;
  p.max_gap_us = 10'000'000;
  p.reset_after_frames = 10000;
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  ASSERT_EQ(k.Update(0, Q8(10)), Status::kOk);
  ref.Update(0, Q8(10).raw() / 256.0);
  ASSERT_EQ(k.Predict(10'000'000), Status::kOk);
  ref.Predict(10'000'000);
  ASSERT_TRUE(k.valid());
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p00_q32()), -32), ref.p00(), 1e-9 * ref.p00());
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p01_q32()), -32), ref.p01(), 1e-9 * ref.p01());
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.p11_q32()), -32), ref.p11(), 1e-9 * ref.p11());
  EXPECT_GT(ref.p00(), 4.3e8);
  EXPECT_EQ(k.angle_variance_q8(), static_cast<uint32_t>(UINT32_MAX));  // the Q24.8 accessor saturates
  ASSERT_EQ(k.Update(10'000'000, Q8(-100)), Status::kOk);
  ref.Update(10'000'000, Q8(-100).raw() / 256.0);
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.angle_q32()), -32), ref.angle(), 1e-6);
  EXPECT_NEAR(std::ldexp(static_cast<double>(k.velocity_q32()), -32), ref.velocity(), 1e-6);
}

TEST(Kalman, PredictsThroughGapsAlongTheVelocity) {
  KalmanParams p = TestParams();
  p.r_q8 = 256;  // 1 degree^2
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  // 30 deg/s, exact measurements for 4 s.
  int64_t t = 0;
  int i = 0;
  for (; i < 60; ++i, t += kFrameUs) {
    ASSERT_EQ(k.Update(t, Q8(-40 + 30e-6 * t)), Status::kOk);
    ref.Update(t, Q8(-40 + 30e-6 * t).raw() / 256.0);
  }
  EXPECT_NEAR(k.velocity_q8() / 256.0, 30.0, 0.5);
  uint32_t last_var = k.angle_variance_q8();
  for (int g = 0; g < 14; ++g, ++i, t += kFrameUs) {  // 14 frames: reset_after_frames is 15
    ASSERT_EQ(k.Predict(t), Status::kOk);
    ref.Predict(t);
    ASSERT_TRUE(k.valid());
    EXPECT_NEAR(k.angle().raw() / 256.0, -40 + 30e-6 * t, 0.3) << "gap frame " << g;
    EXPECT_NEAR(k.angle().raw() / 256.0, ref.angle(), 1.0 / 512 + 1e-6);
    EXPECT_GT(k.angle_variance_q8(), last_var);  // uncertainty grows through the gap
    last_var = k.angle_variance_q8();
    EXPECT_EQ(k.frames_without_measurement(), static_cast<uint32_t>(g + 1));
  }
  ASSERT_EQ(k.Update(t, Q8(-40 + 30e-6 * t)), Status::kOk);
  EXPECT_EQ(k.frames_without_measurement(), 0u);
  EXPECT_NEAR(k.angle().raw() / 256.0, -40 + 30e-6 * t, 0.3);
}

TEST(Kalman, ForgetsAfterTheDocumentedNumberOfFramesAndRestarts) {
  KalmanParams p = TestParams();
  p.reset_after_frames = 5;
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  int64_t t = 0;
  for (int i = 0; i < 30; ++i, t += kFrameUs) ASSERT_EQ(k.Update(t, Q8(10 + 0.5 * i)), Status::kOk);
  for (int g = 1; g <= 4; ++g, t += kFrameUs) {
    ASSERT_EQ(k.Predict(t), Status::kOk);
    EXPECT_TRUE(k.valid()) << "frame " << g << " of the gap still predicts";
  }
  ASSERT_EQ(k.Predict(t), Status::kOk);  // the 5th frame without a measurement
  EXPECT_FALSE(k.valid());
  EXPECT_EQ(k.angle().raw(), 0);
  t += kFrameUs;
  ASSERT_EQ(k.Update(t, Q8(-20)), Status::kOk);  // restarts from the measurement
  EXPECT_EQ(k.angle(), Q8(-20));
  EXPECT_EQ(k.velocity_q8(), 0);

  // reset_after_frames = 1: never predicts through a frame without a measurement.
  p.reset_after_frames = 1;
  ASSERT_EQ(k.Init(p), Status::kOk);
  ASSERT_EQ(k.Update(0, Q8(5)), Status::kOk);
  ASSERT_EQ(k.Predict(kFrameUs), Status::kOk);
  EXPECT_FALSE(k.valid());
}

TEST(Kalman, TimestampRules) {
  KalmanParams p = TestParams();
  p.max_gap_us = 500'000;
  AngleKalman k;
  ASSERT_EQ(k.Init(p), Status::kOk);
  RefKalman ref(p);
  // Same timestamp twice: a second measurement of the same instant (dt = 0).
  ASSERT_EQ(k.Update(1'000, Q8(10)), Status::kOk);
  ASSERT_EQ(k.Update(1'000, Q8(20)), Status::kOk);
  ref.Update(1'000, 10);
  ref.Update(1'000, 20);
  EXPECT_EQ(k.angle(), Q8(15));  // equal variances: the mean
  EXPECT_NEAR(k.angle().raw() / 256.0, ref.angle(), 1e-9);
  // Within max_gap: predicts.
  ASSERT_EQ(k.Predict(400'000), Status::kOk);
  EXPECT_TRUE(k.valid());
  // More than max_gap since the last measurement: forgets.
  ASSERT_EQ(k.Predict(501'001), Status::kOk);
  EXPECT_FALSE(k.valid());
  // An Update after a long gap restarts from the measurement.
  ASSERT_EQ(k.Update(600'000, Q8(1)), Status::kOk);
  ASSERT_EQ(k.Update(666'000, Q8(2)), Status::kOk);
  ASSERT_EQ(k.Update(5'000'000, Q8(-30)), Status::kOk);
  EXPECT_EQ(k.angle(), Q8(-30));
  EXPECT_EQ(k.velocity_q8(), 0);
  // Time going backwards: restart.
  ASSERT_EQ(k.Update(5'066'000, Q8(-29)), Status::kOk);
  ASSERT_EQ(k.Update(4'000'000, Q8(50)), Status::kOk);
  EXPECT_EQ(k.angle(), Q8(50));
  ASSERT_EQ(k.Predict(3'999'999), Status::kOk);
  EXPECT_FALSE(k.valid());
  // Extreme timestamps do not overflow.
  ASSERT_EQ(k.Update(INT64_MIN, Q8(1)), Status::kOk);
  ASSERT_EQ(k.Update(INT64_MAX, Q8(2)), Status::kOk);
  EXPECT_EQ(k.angle(), Q8(2));
  ASSERT_EQ(k.Predict(INT64_MIN), Status::kOk);
  EXPECT_FALSE(k.valid());
}

// z -> -z gives exactly -output, bit for bit, on every frame (the rounding
// rule is odd-symmetric).
TEST(Kalman, MirroredInputGivesMirroredOutput) {
  const std::vector<Frame> seq = MakeSequence(10'000, 10.0, 5);
  for (uint32_t gate : {0u, 4u * 256u}) {
  SCOPED_TRACE(gate);
  KalmanParams p = TestParams();
  p.fade_gate_q8 = gate;
  AngleKalman a, b;
  ASSERT_EQ(a.Init(p), Status::kOk);
  ASSERT_EQ(b.Init(p), Status::kOk);
  int checked = 0;
  for (const Frame& f : seq) {
    const int16_t z = f.z_raw == INT16_MIN ? INT16_MIN + 1 : f.z_raw;
    if (f.measured) {
      ASSERT_EQ(a.Update(f.t_us, AngleQ8::FromRaw(z)), Status::kOk);
      ASSERT_EQ(b.Update(f.t_us, AngleQ8::FromRaw(static_cast<int16_t>(-z))), Status::kOk);
    } else {
      ASSERT_EQ(a.Predict(f.t_us), Status::kOk);
      ASSERT_EQ(b.Predict(f.t_us), Status::kOk);
    }
    ASSERT_EQ(a.valid(), b.valid());
    ASSERT_EQ(a.angle_q32(), -b.angle_q32());
    ASSERT_EQ(a.velocity_q32(), -b.velocity_q32());
    ASSERT_EQ(a.angle().raw(), -b.angle().raw());
    ASSERT_EQ(a.p00_q32(), b.p00_q32());
    checked += a.valid() ? 1 : 0;
  }
  EXPECT_GT(checked, 9'000);
  }
}

TEST(Kalman, NoHeapAllocations) {
  const std::vector<Frame> seq = MakeSequence(2'000, 8.0, 3);
  AngleKalman k;
  PoseFilter pose;
  const int64_t n = hpe::test::CountAllocations([&] {
    if (k.Init(TestParams()) != Status::kOk) return;
    if (pose.Init(PoseFilterParams{}) != Status::kOk) return;
    for (const Frame& f : seq) {
      const AngleQ8 z = AngleQ8::FromRaw(f.z_raw);
      if (f.measured) {
        (void)k.Update(f.t_us, z);
        (void)pose.Update(f.t_us, z, -z, z);
      } else {
        (void)k.Predict(f.t_us);
        (void)pose.Predict(f.t_us);
      }
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(pose.valid());
}

TEST(PoseFilter, ThreeIndependentFilters) {
  PoseFilterParams pp;
  pp.pan = TestParams();
  pp.tilt = TestParams();
  pp.tilt.r_q8 = 25u * 256u;
  pp.roll.reset_after_frames = 3;
  PoseFilter pose;
  ASSERT_EQ(pose.Init(pp), Status::kOk);
  AngleKalman pan, tilt, roll;
  ASSERT_EQ(pan.Init(pp.pan), Status::kOk);
  ASSERT_EQ(tilt.Init(pp.tilt), Status::kOk);
  ASSERT_EQ(roll.Init(pp.roll), Status::kOk);
  const std::vector<Frame> seq = MakeSequence(3'000, 6.0, 9);
  for (const Frame& f : seq) {
    const AngleQ8 z = AngleQ8::FromRaw(f.z_raw);
    const AngleQ8 zt = AngleQ8::FromRaw(static_cast<int16_t>(f.z_raw / 2));
    const AngleQ8 zr = AngleQ8::FromRaw(static_cast<int16_t>(f.z_raw / 4));
    if (f.measured) {
      ASSERT_EQ(pose.Update(f.t_us, z, zt, zr), Status::kOk);
      ASSERT_EQ(pan.Update(f.t_us, z), Status::kOk);
      ASSERT_EQ(tilt.Update(f.t_us, zt), Status::kOk);
      ASSERT_EQ(roll.Update(f.t_us, zr), Status::kOk);
    } else {
      ASSERT_EQ(pose.Predict(f.t_us), Status::kOk);
      ASSERT_EQ(pan.Predict(f.t_us), Status::kOk);
      ASSERT_EQ(tilt.Predict(f.t_us), Status::kOk);
      ASSERT_EQ(roll.Predict(f.t_us), Status::kOk);
    }
    ASSERT_EQ(pose.pan().angle_q32(), pan.angle_q32());
    ASSERT_EQ(pose.tilt().angle_q32(), tilt.angle_q32());
    ASSERT_EQ(pose.roll().angle_q32(), roll.angle_q32());
    ASSERT_EQ(pose.roll().valid(), roll.valid());
  }
  pose.Reset();
  EXPECT_FALSE(pose.valid());

  // Without a roll network: roll is predicted, then forgotten after its reset (3 frames).
  ASSERT_EQ(pose.Update(0, AngleQ8::FromInt(10), AngleQ8::FromInt(-5), AngleQ8::FromInt(2)), Status::kOk);
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(pose.UpdatePanTilt(i * kFrameUs, AngleQ8::FromInt(10), AngleQ8::FromInt(-5)), Status::kOk);
    EXPECT_EQ(pose.roll().valid(), i < 3) << i;
    EXPECT_TRUE(pose.valid());
    EXPECT_EQ(pose.pan().angle(), AngleQ8::FromInt(10));
    EXPECT_EQ(pose.tilt().angle(), AngleQ8::FromInt(-5));
  }
  EXPECT_EQ(PoseFilter{}.UpdatePanTilt(0, AngleQ8{}, AngleQ8{}), Status::kNotInitialised);
}

// Integer input (PCG32) -> integer output: the CRC of 10^5 frames' outputs
// must be this literal on x86-64, aarch64 and armhf alike.
uint32_t CrossArchCrc(int frames) {
  KalmanParams p;
  p.q_q8 = 4321u * 256u + 77u;
  p.r_q8 = 81u * 256u + 5u;
  p.reset_after_frames = 12;
  AngleKalman k;
  if (k.Init(p) != Status::kOk) return 0;
  Pcg32 rng(0xF117E4);
  int64_t t = 123'456'789;
  int32_t truth = 0, vel = 0;  // Q8 degrees, Q8 degrees per frame
  int gap = 0;
  uint32_t crc = 0;
  for (int i = 0; i < frames; ++i) {
    t += 60'000 + rng.NextInRange(0, 13'000);
    if (rng.NextBelow(40) == 0) vel = rng.NextInRange(-1200, 1200);
    truth += vel;
    if (truth > 85 * 256 || truth < -85 * 256) {
      vel = -vel;
      truth = std::clamp(truth, -85 * 256, 85 * 256);
    }
    int32_t noise = 0;
    for (int j = 0; j < 4; ++j) noise += rng.NextInRange(-700, 700);
    if (gap == 0 && rng.NextBelow(60) == 0) gap = rng.NextInRange(1, 20);
    Status s;
    if (gap > 0) {
      --gap;
      s = k.Predict(t);
    } else {
      s = k.Update(t, AngleQ8::FromRaw(SaturateCast<int16_t>(truth + noise)));
    }
    if (s != Status::kOk) return 0;
    uint8_t bytes[11];
    const int16_t a = k.angle().raw();
    const int32_t v = k.velocity_q8();
    const uint32_t var = k.angle_variance_q8();
    bytes[0] = static_cast<uint8_t>(a & 0xff);
    bytes[1] = static_cast<uint8_t>((a >> 8) & 0xff);
    for (int b = 0; b < 4; ++b) bytes[2 + b] = static_cast<uint8_t>((static_cast<uint32_t>(v) >> (8 * b)) & 0xff);
    for (int b = 0; b < 4; ++b) bytes[6 + b] = static_cast<uint8_t>((var >> (8 * b)) & 0xff);
    bytes[10] = k.valid() ? 1 : 0;
    crc = Crc32(bytes, crc);
  }
  return crc;
}

TEST(CrossArch, KalmanOutputsOf100000FramesMatchTheLiteral) {
  const uint32_t crc = CrossArchCrc(100'000);
  std::printf("kalman CRC of 10^5 frames: 0x%08x\n", crc);
  EXPECT_EQ(crc, 0xdb3b23b3u);  // host x86-64; aarch64 and armhf must agree
}

}  // namespace
}  // namespace hpe::filter
