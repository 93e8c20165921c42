// tools/common/kalman_fit.h on simulated data with known q and r: the
// estimates must come back within stated tolerances, the sequence breaks
// must be honoured, and the fitted parameters must be the ones that filter
// best (the filter is optimal at the true noise).
#include "tools/common/kalman_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "engine/filter/kalman.h"
#include "tests/filter/kalman_reference.h"

namespace hpe::tools {
namespace {

// Exact samples of a white-acceleration process (density q): the state
// (angle, velocity) moves by A(h) and a Gaussian step of covariance Q(h).
std::vector<TimedAngle> WhiteAcceleration(std::mt19937_64& rng, double q, int n, double* truth_out = nullptr) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int64_t> jitter(-8000, 8000);
  std::bernoulli_distribution drop(0.05);
  std::vector<TimedAngle> out;
  double a = 0, v = 0;
  int64_t t = 0;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const int64_t step_us = 66'667 + jitter(rng) + (drop(rng) ? 66'667 : 0);  // unequal steps
      t += step_us;
      const double h = step_us * 1e-6;
      const double l00 = std::sqrt(q * h * h * h / 3), l10 = q * h * h / 2 / l00;
      const double l11 = std::sqrt(q * h - l10 * l10);
      const double e0 = g(rng), e1 = g(rng);
      a += v * h + l00 * e0;
      v += l10 * e0 + l11 * e1;
    }
    out.push_back({t, a});
  }
  if (truth_out) *truth_out = a;
  return out;
}

TEST(KalmanFit, MeasurementVarianceSampleAndRobust) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(1.5, 7.0);  // bias 1.5, r = 49
  std::vector<double> res(40'000);
  for (double& r : res) r = g(rng);
  const MeasurementNoise s = EstimateMeasurementNoise(res, VarianceMethod::kSample);
  EXPECT_EQ(s.samples, res.size());
  EXPECT_NEAR(s.variance_deg2, 49.0, 0.03 * 49);
  EXPECT_NEAR(s.bias_deg, 1.5, 0.15);
  const MeasurementNoise rb = EstimateMeasurementNoise(res, VarianceMethod::kRobust);
  EXPECT_NEAR(rb.variance_deg2, 49.0, 0.05 * 49);
  EXPECT_NEAR(rb.bias_deg, 1.5, 0.15);

  // 5 % wild outputs (uniform over +-90 degrees): the sample variance is
  // inflated, the robust one is not; NaN residuals are skipped.
  std::uniform_real_distribution<double> wild(-90, 90);
  for (size_t i = 0; i < res.size(); i += 20) res[i] = wild(rng);
  res.push_back(std::numeric_limits<double>::quiet_NaN());
  const MeasurementNoise s2 = EstimateMeasurementNoise(res, VarianceMethod::kSample);
  const MeasurementNoise r2 = EstimateMeasurementNoise(res, VarianceMethod::kRobust);
  EXPECT_EQ(s2.samples, res.size() - 1);
  EXPECT_GT(s2.variance_deg2, 49.0 * 2);
  EXPECT_NEAR(r2.variance_deg2, 49.0, 0.15 * 49);  // the outliers still widen the MAD a little
  std::printf("r = 49: sample %.2f, robust %.2f; with 5%% outliers sample %.2f, robust %.2f\n", s.variance_deg2,
              rb.variance_deg2, s2.variance_deg2, r2.variance_deg2);

  EXPECT_EQ(EstimateMeasurementNoise(std::vector<double>{}).samples, 0u);
  EXPECT_EQ(EstimateMeasurementNoise(std::vector<double>{3.0}).variance_deg2, 0.0);
}

TEST(KalmanFit, DifferencedVarianceIsTheWhitePartOnly) {
  // Ten persons' runs of 300 frames: a per-person bias of N(0, 15^2) that
  // drifts slowly (a random walk of 0.2 deg per frame) plus white noise of
  // 5^2. The sample variance counts the bias (~ 250); the differenced one
  // sees the white part and the drift: 25 + 0.2^2 / 2.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> bias(0.0, 15.0), white(0.0, 5.0), drift(0.0, 0.2);
  std::vector<double> res;
  for (int p = 0; p < 10; ++p) {
    double b = bias(rng);
    for (int i = 0; i < 300; ++i) {
      b += drift(rng);
      res.push_back(b + white(rng));
    }
  }
  const MeasurementNoise d = EstimateMeasurementNoise(res, VarianceMethod::kDifferenced);
  const MeasurementNoise s = EstimateMeasurementNoise(res, VarianceMethod::kSample);
  EXPECT_EQ(d.samples, res.size());
  // Ten person boundaries among 2999 differences add about 10 * 2 * 225 / (2 * 2999) = 1.5.
  EXPECT_NEAR(d.variance_deg2, 25.0 + 0.02 + 1.5, 2.5);
  EXPECT_GT(s.variance_deg2, 100.0);
  EXPECT_EQ(EstimateMeasurementNoise(std::vector<double>{2.0, 2.0, 2.0}, VarianceMethod::kDifferenced).variance_deg2,
            0.0);
}

TEST(KalmanFit, ResidualCorrelation) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double rho : {0.0, 0.5, 0.8}) {
    std::vector<std::vector<double>> runs;
    for (int s = 0; s < 100; ++s) {
      std::vector<double> run;
      double e = g(rng);
      for (int i = 0; i < 200; ++i) {
        e = rho * e + std::sqrt(1 - rho * rho) * g(rng);
        run.push_back(e + 3.0 * s);  // each run has its own bias: removed per run
      }
      runs.push_back(std::move(run));
    }
    EXPECT_NEAR(ResidualLag1Correlation(runs), rho, 0.03) << rho;
  }
  EXPECT_EQ(ResidualLag1Correlation(std::vector<std::vector<double>>{{1.0}}), 0.0);
}

TEST(KalmanFit, ProcessNoiseFromUnequalStepsAndBreaks) {
  std::mt19937_64 rng(2);
  const double q = 3000.0;
  std::vector<std::vector<TimedAngle>> seqs;
  for (int s = 0; s < 40; ++s) seqs.push_back(WhiteAcceleration(rng, q, 2'500));
  const ProcessNoise p = EstimateProcessNoise(seqs);
  EXPECT_EQ(p.segments, 40u);
  EXPECT_EQ(p.triples, 40u * 2'498u);
  EXPECT_NEAR(p.q_deg2_s3, q, 0.03 * q);

  // Join the sequences into one with 3-second gaps and a jump of 500
  // degrees at each: the breaks keep q where it was.
  std::vector<TimedAngle> joined;
  int64_t offset = 0;
  double jump = 0;
  for (const auto& s : seqs) {
    for (const TimedAngle& a : s) joined.push_back({a.t_us + offset, a.deg + jump});
    offset = joined.back().t_us + 3'000'000;
    jump += 500;
  }
  // A NaN sample breaks a run too.
  joined[1000].deg = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::vector<TimedAngle>> one{joined};
  const ProcessNoise pj = EstimateProcessNoise(one);
  EXPECT_EQ(pj.segments, 41u);
  EXPECT_EQ(pj.triples, p.triples - 3u);  // the NaN removes three triples
  EXPECT_NEAR(pj.q_deg2_s3, p.q_deg2_s3, 0.002 * q);
  // Without the break rule the jumps would dominate.
  ProcessFitOptions no_breaks;
  no_breaks.max_step_us = 10'000'000;
  EXPECT_GT(EstimateProcessNoise(one, no_breaks).q_deg2_s3, 2 * q);
  std::printf("q = 3000: estimated %.1f from %zu triples (%.1f with breaks and jumps)\n", p.q_deg2_s3, p.triples,
              pj.q_deg2_s3);
}

TEST(KalmanFit, EqualStepsFollowTheTwoThirdsRule) {
  // Var(second difference) = (2/3) q h^3 for equal steps: check the
  // estimator on that closed form with a constant 1/15 s step.
  std::mt19937_64 rng(3);
  const double q = 500, h = 1.0 / 15;
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<TimedAngle> s;
  double a = 0, v = 0;
  double sum_dd2 = 0;
  int n = 0;
  for (int i = 0; i < 100'000; ++i) {
    const double l00 = std::sqrt(q * h * h * h / 3), l10 = q * h * h / 2 / l00, l11 = std::sqrt(q * h - l10 * l10);
    const double e0 = g(rng), e1 = g(rng);
    a += v * h + l00 * e0;
    v += l10 * e0 + l11 * e1;
    s.push_back({static_cast<int64_t>(i) * 66'667, a});
    if (i >= 2) {
      const double dd = s[i].deg - 2 * s[i - 1].deg + s[i - 2].deg;
      sum_dd2 += dd * dd;
      ++n;
    }
  }
  const double q_closed = (sum_dd2 / n) / (2.0 / 3.0 * h * h * h);
  const std::vector<std::vector<TimedAngle>> one{s};
  const double q_fit = EstimateProcessNoise(one).q_deg2_s3;
  EXPECT_NEAR(q_closed, q, 0.03 * q);
  EXPECT_NEAR(q_fit, q_closed, 1e-3 * q);  // 66667 us vs 1/15 s: the same within rounding
}

TEST(KalmanFit, TruthNoiseIsRemoved) {
  std::mt19937_64 rng(4);
  const double q = 200;
  std::normal_distribution<double> g(0.0, 0.05);  // truth noise 0.05 deg
  std::vector<std::vector<TimedAngle>> seqs;
  for (int s = 0; s < 20; ++s) {
    std::vector<TimedAngle> w = WhiteAcceleration(rng, q, 3'000);
    for (TimedAngle& a : w) a.deg += g(rng);
    seqs.push_back(std::move(w));
  }
  const double raw = EstimateProcessNoise(seqs).q_deg2_s3;
  ProcessFitOptions o;
  o.truth_noise_var_deg2 = 0.05 * 0.05;
  const double corrected = EstimateProcessNoise(seqs, o).q_deg2_s3;
  EXPECT_GT(raw, 1.2 * q);
  EXPECT_NEAR(corrected, q, 0.06 * q);
}

TEST(KalmanFit, TruthSequencesFromDatasetFrames) {
  std::vector<dataset::FrameRecord> frames;
  auto add = [&](int64_t t, int64_t person, std::optional<double> pan) {
    dataset::FrameRecord f;
    f.time_us = t;
    f.person = person;
    f.pan = pan;
    f.tilt = pan ? std::optional<double>(-*pan) : std::nullopt;
    frames.push_back(f);
  };
  for (int i = 0; i < 5; ++i) add(i * 66'667, 0, 1.0 * i);       // run 1: 5 frames
  add(5 * 66'667, -1, std::nullopt);                              // empty room
  for (int i = 6; i < 10; ++i) add(i * 66'667, 0, 1.0 * i);      // run 2: 4 frames
  for (int i = 10; i < 14; ++i) add(i * 66'667, 1, 1.0 * i);     // person 1: run 3
  for (int i = 0; i < 3; ++i) add(3'000'000 + i * 66'667, 1, 0);  // after a 2-s gap: run 4
  add(3'000'000 + 2 * 66'667, 1, 7);                              // same time again: breaks
  add(3'000'000 + 3 * 66'667, 1, 8);                              // 2 samples: dropped
  const auto runs = TruthSequences(frames, AngleAxis::kPan);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].size(), 5u);
  EXPECT_EQ(runs[1].size(), 4u);
  EXPECT_EQ(runs[2].size(), 4u);
  EXPECT_EQ(runs[3].size(), 3u);
  EXPECT_EQ(runs[1][0].deg, 6.0);
  EXPECT_EQ(TruthSequences(frames, AngleAxis::kTilt)[2][0].deg, -10.0);
  EXPECT_TRUE(TruthSequences(frames, AngleAxis::kRoll).empty());
}

TEST(KalmanFit, ConversionToTheEngineFields) {
  EXPECT_EQ(ToQ24_8(49.0, 1, 1000000), 49u * 256u);
  EXPECT_EQ(ToQ24_8(0.5 / 256, 1, 1000), 1u);  // rounds half away from zero, clamps to lo
  EXPECT_EQ(ToQ24_8(1.5 / 256, 1, 1000), 2u);
  EXPECT_EQ(ToQ24_8(-5, 1, 1000), 1u);
  EXPECT_EQ(ToQ24_8(1e12, 1, 1000), 1000u);
  EXPECT_EQ(ToQ24_8(std::numeric_limits<double>::quiet_NaN(), 3, 1000), 3u);
  const filter::KalmanParams p = ToKalmanParams(3000.25, 64.5, 12);
  EXPECT_EQ(p.q_q8, 768'064u);
  EXPECT_EQ(p.r_q8, 16'512u);
  EXPECT_EQ(p.reset_after_frames, 12u);
  EXPECT_EQ(p.Validate(), Status::kOk);
  EXPECT_EQ(ToKalmanParams(0, 0, 0).Validate(), Status::kOk);
  EXPECT_EQ(ToKalmanParams(1e9, 1e9, 1u << 30).Validate(), Status::kOk);
}

// End to end: the truth is white acceleration (q = 40), the measurements add
// noise of r = 25. The fitted (q, r), through the Q24.8 fields, filter best:
// ten times more or less of either does worse.
TEST(KalmanFit, FittedParametersFilterBest) {
  std::mt19937_64 rng(5);
  const double q = 40, r = 25;
  std::normal_distribution<double> noise(0.0, std::sqrt(r));
  std::vector<std::vector<TimedAngle>> truth, meas;
  std::vector<double> residuals;
  for (int s = 0; s < 200; ++s) {
    truth.push_back(WhiteAcceleration(rng, q, 150));
    std::vector<TimedAngle> m = truth.back();
    for (TimedAngle& a : m) {
      const double z = std::round((a.deg + noise(rng)) * 256) / 256;  // as the network's Q8.8 output
      residuals.push_back(z - a.deg);
      a.deg = z;
    }
    meas.push_back(std::move(m));
  }
  const double q_fit = EstimateProcessNoise(truth).q_deg2_s3;
  const double r_fit = EstimateMeasurementNoise(residuals).variance_deg2;
  EXPECT_NEAR(q_fit, q, 0.05 * q);
  EXPECT_NEAR(r_fit, r, 0.03 * r);

  auto rms = [&](double qq, double rr) {
    const filter::KalmanParams p = ToKalmanParams(qq, rr, 15);
    double ss = 0;
    size_t n = 0;
    for (size_t s = 0; s < truth.size(); ++s) {
      filter::test::RefKalman k(p);
      for (size_t i = 0; i < truth[s].size(); ++i) {
        k.Update(truth[s][i].t_us + 1'000'000'000 * static_cast<int64_t>(s), meas[s][i].deg);
        if (i >= 10) {
          ss += (k.angle() - truth[s][i].deg) * (k.angle() - truth[s][i].deg);
          ++n;
        }
      }
    }
    return std::sqrt(ss / static_cast<double>(n));
  };
  const double best = rms(q_fit, r_fit);
  std::printf("rms error: raw %.3f, fitted (q %.1f, r %.2f) %.3f, q x10 %.3f, q /10 %.3f, r x10 %.3f, r /10 %.3f\n",
              std::sqrt(r), q_fit, r_fit, best, rms(10 * q_fit, r_fit), rms(q_fit / 10, r_fit), rms(q_fit, 10 * r_fit),
              rms(q_fit, r_fit / 10));
  EXPECT_LT(best, std::sqrt(r));
  EXPECT_LT(best, rms(10 * q_fit, r_fit));
  EXPECT_LT(best, rms(q_fit / 10, r_fit));
  EXPECT_LT(best, rms(q_fit, 10 * r_fit));
  EXPECT_LT(best, rms(q_fit, r_fit / 10));
}

// Head motion of the kind `hpe synth` renders (tools/synth/world.cpp): gaze
// targets uniform in +-90 degrees, minimum-jerk shifts at 80..160 deg/s plus
// 0.3 s, fixations of 0.25..1.6 s, 15 frames/s.
std::vector<TimedAngle> SynthLikePan(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto mj = [](double s) { return s * s * s * (10 - 15 * s + 6 * s * s); };
  std::vector<TimedAngle> out;
  double from = -90 + 180 * u(rng), to = from, seg_t = 0, seg_len = 0.3 + 0.9 * u(rng);
  bool moving = false;
  for (int i = 0; i < n; ++i) {
    seg_t += 1.0 / 15;
    if (seg_t >= seg_len) {
      seg_t -= seg_len;
      from = to;
      moving = !moving;
      if (moving) {
        to = -90 + 180 * u(rng);
        seg_len = 0.3 + std::fabs(to - from) / (80 + 80 * u(rng));
      } else {
        seg_len = 0.25 + 1.35 * u(rng);
      }
    }
    const double a = moving ? from + (to - from) * mj(std::min(1.0, seg_t / seg_len)) : to;
    out.push_back({static_cast<int64_t>(i) * 66'667, a});
  }
  return out;
}

// The fixed-point filter with fitted q and r on that motion, network-like
// noise of 9.7 degrees mean absolute error (the thesis' robot scenario),
// white and correlated from frame to frame: the gain shrinks as the
// correlation grows (the thesis saw 9.7 -> 9.1 degrees).
TEST(KalmanFit, FilterGainOnSynthLikeMotionShrinksWithCorrelatedNoise) {
  std::mt19937_64 rng(8);
  std::vector<std::vector<TimedAngle>> truth;
  for (int s = 0; s < 60; ++s) truth.push_back(SynthLikePan(rng, 300));
  const double q = EstimateProcessNoise(truth).q_deg2_s3;
  EXPECT_GT(q, 2000);
  EXPECT_LT(q, 8000);
  const double sigma = 9.7 * std::sqrt(3.14159265358979 / 2);
  std::normal_distribution<double> g(0.0, 1.0);
  double gain[3] = {0, 0, 0};
  const double rhos[3] = {0.0, 0.5, 0.8};
  for (int c = 0; c < 3; ++c) {
    const double rho = rhos[c];
    double raw = 0, filtered = 0;
    int n = 0;
    for (const auto& seq : truth) {
      filter::AngleKalman k;
      ASSERT_EQ(k.Init(ToKalmanParams(q, sigma * sigma)), Status::kOk);
      double e = sigma * g(rng);
      for (const TimedAngle& a : seq) {
        e = rho * e + std::sqrt(1 - rho * rho) * sigma * g(rng);
        const double z = std::clamp(a.deg + e, -127.0, 127.0);
        ASSERT_EQ(k.Update(a.t_us, AngleQ8::FromRaw(static_cast<int16_t>(std::lround(z * 256)))), Status::kOk);
        raw += std::fabs(z - a.deg);
        filtered += std::fabs(k.angle().raw() / 256.0 - a.deg);
        ++n;
      }
    }
    gain[c] = filtered / raw;
    std::printf("synth-like pan, q %.0f, r %.1f, noise correlation %.1f: mean abs error raw %.2f, filtered %.2f deg\n",
                q, sigma * sigma, rho, raw / n, filtered / n);
  }
  EXPECT_LT(gain[0], 0.8);
  EXPECT_LT(gain[0], gain[1]);
  EXPECT_LT(gain[1], gain[2]);

  // Strongly correlated noise: the fitted r trails the noise; tuning by
  // replay (the engine's filter on the same runs) finds a better r.
  std::vector<std::vector<ReplayFrame>> runs;
  for (const auto& seq : truth) {
    std::vector<ReplayFrame> run;
    double e = sigma * g(rng);
    for (size_t i = 0; i < seq.size(); ++i) {
      e = 0.8 * e + 0.6 * sigma * g(rng);
      ReplayFrame f;
      f.t_us = seq[i].t_us;
      f.truth_deg = seq[i].deg;
      f.measured = i % 40 < 37;  // 3 frames without a pose every 40
      f.measured_deg = seq[i].deg + e;
      run.push_back(f);
    }
    runs.push_back(std::move(run));
  }
  const TuneResult t = TuneKalmanParams(runs, q, sigma * sigma);
  std::printf("correlation 0.8, tuned by replay: raw %.2f, fitted %.2f, tuned %.2f deg (q %.0f, r %.1f)\n",
              t.start.raw_mae_deg, t.start.filtered_mae_deg, t.best.filtered_mae_deg, t.params.q_q8 / 256.0,
              t.params.r_q8 / 256.0);
  EXPECT_GT(t.start.frames, 15'000u);
  EXPECT_LT(t.best.filtered_mae_deg, t.start.filtered_mae_deg);
  EXPECT_LT(t.best.filtered_mae_deg, t.start.raw_mae_deg);
  EXPECT_EQ(t.params.Validate(), Status::kOk);
}

}  // namespace
}  // namespace hpe::tools
