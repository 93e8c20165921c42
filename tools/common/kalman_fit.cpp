#include "tools/common/kalman_fit.h"

#include <algorithm>
#include <cmath>

namespace hpe::tools {
namespace {

double Median(std::vector<double>& v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  const double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2));
  return 0.5 * (lo + hi);
}

}  // namespace

MeasurementNoise EstimateMeasurementNoise(std::span<const double> residuals_deg, VarianceMethod method) {
  std::vector<double> e;
  e.reserve(residuals_deg.size());
  for (double r : residuals_deg) {
    if (std::isfinite(r)) e.push_back(r);
  }
  MeasurementNoise out;
  out.samples = e.size();
  if (e.size() < 2) {
    out.bias_deg = e.empty() ? 0.0 : e[0];
    return out;
  }
  if (method == VarianceMethod::kDifferenced) {
    double mean = 0, ss = 0;
    for (double v : e) mean += v;
    mean /= static_cast<double>(e.size());
    for (size_t i = 1; i < e.size(); ++i) ss += (e[i] - e[i - 1]) * (e[i] - e[i - 1]);
    out.bias_deg = mean;
    out.variance_deg2 = ss / (2.0 * static_cast<double>(e.size() - 1));
  } else if (method == VarianceMethod::kSample) {
    double mean = 0;
    for (double v : e) mean += v;
    mean /= static_cast<double>(e.size());
    double ss = 0;
    for (double v : e) ss += (v - mean) * (v - mean);
    out.bias_deg = mean;
    out.variance_deg2 = ss / static_cast<double>(e.size() - 1);
  } else {
    const double med = Median(e);
    for (double& v : e) v = std::fabs(v - med);
    const double sigma = 1.482602218505602 * Median(e);  // 1 / Phi^-1(3/4)
    out.bias_deg = med;
    out.variance_deg2 = sigma * sigma;
  }
  return out;
}

double ResidualLag1Correlation(std::span<const std::vector<double>> runs) {
  double num = 0, den = 0;
  size_t pairs = 0;
  for (const std::vector<double>& run : runs) {
    if (run.size() < 2) continue;
    double mean = 0;
    for (double v : run) mean += v;
    mean /= static_cast<double>(run.size());
    for (size_t i = 0; i < run.size(); ++i) {
      den += (run[i] - mean) * (run[i] - mean);
      if (i > 0) {
        num += (run[i] - mean) * (run[i - 1] - mean);
        ++pairs;
      }
    }
  }
  return pairs >= 2 && den > 0 ? num / den : 0.0;
}

ProcessNoise EstimateProcessNoise(std::span<const std::vector<TimedAngle>> sequences,
                                  const ProcessFitOptions& options) {
  ProcessNoise out;
  double sum_d2 = 0, sum_w = 0;
  const double s2 = options.truth_noise_var_deg2;
  for (const std::vector<TimedAngle>& seq : sequences) {
    size_t run = 0;  // samples in the current unbroken run
    for (size_t i = 0; i < seq.size(); ++i) {
      if (!std::isfinite(seq[i].deg)) {
        run = 0;
        continue;
      }
      if (run > 0) {
        const int64_t step = seq[i].t_us - seq[i - 1].t_us;
        if (step <= 0 || step > options.max_step_us) run = 0;
      }
      ++run;
      if (run == 3) ++out.segments;
      if (run < 3) continue;
      const double h1 = (seq[i - 1].t_us - seq[i - 2].t_us) * 1e-6;
      const double h2 = (seq[i].t_us - seq[i - 1].t_us) * 1e-6;
      const double d = (seq[i].deg - seq[i - 1].deg) / h2 - (seq[i - 1].deg - seq[i - 2].deg) / h1;
      // Independent truth noise of variance s2 adds s2 (1/h1^2 + (1/h1 + 1/h2)^2 + 1/h2^2) to E[D^2].
      const double noise = s2 * (1 / (h1 * h1) + (1 / h1 + 1 / h2) * (1 / h1 + 1 / h2) + 1 / (h2 * h2));
      sum_d2 += d * d - noise;
      sum_w += (h1 + h2) / 3;
      ++out.triples;
    }
  }
  out.q_deg2_s3 = sum_w > 0 ? std::max(0.0, sum_d2 / sum_w) : 0.0;
  return out;
}

std::vector<std::vector<TimedAngle>> TruthSequences(const std::vector<dataset::FrameRecord>& frames, AngleAxis axis,
                                                    int64_t max_step_us) {
  std::vector<std::vector<TimedAngle>> out;
  std::vector<TimedAngle> cur;
  int64_t person = -1;
  auto flush = [&] {
    if (cur.size() >= 3) out.push_back(cur);
    cur.clear();
  };
  for (const dataset::FrameRecord& f : frames) {
    const std::optional<double>& a = axis == AngleAxis::kPan ? f.pan : axis == AngleAxis::kTilt ? f.tilt : f.roll;
    if (!a || f.person < 0 || !std::isfinite(*a)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const int64_t step = f.time_us - cur.back().t_us;
      if (f.person != person || step <= 0 || step > max_step_us) flush();
    }
    person = f.person;
    cur.push_back({f.time_us, *a});
  }
  flush();
  return out;
}

ReplayScore ReplayFilter(const filter::KalmanParams& params, std::span<const std::vector<ReplayFrame>> runs) {
  ReplayScore score;
  double raw = 0, filtered = 0;
  for (const std::vector<ReplayFrame>& run : runs) {
    filter::AngleKalman k;
    if (k.Init(params) != Status::kOk) return score;
    for (const ReplayFrame& f : run) {
      if (!f.measured) {
        (void)k.Predict(f.t_us);
        continue;
      }
      const double z = std::clamp(std::round(f.measured_deg * 256.0), -32767.0, 32767.0);
      (void)k.Update(f.t_us, AngleQ8::FromRaw(static_cast<int16_t>(z)));
      raw += std::fabs(z / 256.0 - f.truth_deg);
      filtered += std::fabs(k.angle().raw() / 256.0 - f.truth_deg);
      ++score.frames;
    }
  }
  if (score.frames > 0) {
    score.raw_mae_deg = raw / static_cast<double>(score.frames);
    score.filtered_mae_deg = filtered / static_cast<double>(score.frames);
  }
  return score;
}

TuneResult TuneKalmanParams(std::span<const std::vector<ReplayFrame>> runs, double q0_deg2_s3, double r0_deg2,
                            uint32_t reset_after_frames) {
  TuneResult out;
  out.params = ToKalmanParams(q0_deg2_s3, r0_deg2, reset_after_frames);
  out.start = ReplayFilter(out.params, runs);
  out.best = out.start;
  for (int qe = -3; qe <= 3; ++qe) {
    for (int re = -3; re <= 5; ++re) {
      const filter::KalmanParams p =
          ToKalmanParams(std::ldexp(q0_deg2_s3, qe), std::ldexp(r0_deg2, re), reset_after_frames);
      const ReplayScore s = ReplayFilter(p, runs);
      if (s.frames > 0 && s.filtered_mae_deg < out.best.filtered_mae_deg) {
        out.best = s;
        out.params = p;
      }
    }
  }
  return out;
}

uint32_t ToQ24_8(double v, uint32_t lo, uint32_t hi) {
  if (!(v == v)) return lo;
  const double s = std::round(v * 256.0);
  if (s <= static_cast<double>(lo)) return lo;
  if (s >= static_cast<double>(hi)) return hi;
  return static_cast<uint32_t>(s);
}

filter::KalmanParams ToKalmanParams(double q_deg2_s3, double r_deg2, uint32_t reset_after_frames) {
  filter::KalmanParams p;
  p.q_q8 = ToQ24_8(q_deg2_s3, 1u, filter::kMaxQQ8);
  p.r_q8 = ToQ24_8(r_deg2, 1u, filter::kMaxRQ8);
  p.reset_after_frames = std::clamp<uint32_t>(reset_after_frames, 1u, filter::kMaxResetFrames);
  return p;
}

}  // namespace hpe::tools
