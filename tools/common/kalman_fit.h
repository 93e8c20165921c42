// Host side of the Kalman filter (engine/filter/kalman.h): estimating its
// noise parameters from data, as thesis 3.4.4 does, and converting them to
// the integer fields the model blob carries (q_q8, r_q8: Q24.8).
//
//   r (deg^2): the variance of the measurement error, from residuals
//              network output - ground truth, one per frame with both;
//   q (deg^2/s^3): the spectral density of a white angular acceleration,
//              from ground-truth angle sequences with timestamps.
//
// q from the truth: for three consecutive samples (t0, a0), (t1, a1),
// (t2, a2) with steps h1 = t1 - t0, h2 = t2 - t1, the change of the mean
// velocity  D = (a2 - a1) / h2 - (a1 - a0) / h1  under white acceleration of
// density q has  E[D^2] = q (h1 + h2) / 3  (for equal steps h, the second
// difference h D has variance (2/3) q h^3). So
//     q = sum_k D_k^2 / sum_k (h1_k + h2_k) / 3
// over every triple of every sequence, unbiased for unequal steps. A step
// that is not positive or longer than max_step_us breaks the sequence (no
// triple spans it). Real head motion is not white acceleration (fixations,
// minimum-jerk shifts): q is then the white-acceleration model that matches
// the motion's mean squared acceleration at the data's frame rate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/filter/kalman.h"
#include "tools/common/dataset.h"

namespace hpe::tools {

enum class VarianceMethod {
  kSample,  // unbiased sample variance about the mean
  kRobust,  // (1.4826 * median absolute deviation from the median)^2: the
            // Gaussian variance, unmoved by a few wild outputs
  kDifferenced,  // half the mean square of consecutive differences (residuals in
                 // time order): the frame-to-frame (white) part only. A network's
                 // error on one person is largely a slowly varying bias, which
                 // a filter cannot remove; counting it in r only makes the filter
                 // lag (measured: the demo's filtered pan 11.0 deg against 5.9
                 // raw with the sample variance).
};

struct MeasurementNoise {
  double bias_deg = 0;       // mean (kSample) or median (kRobust) of the residuals
  double variance_deg2 = 0;  // r
  size_t samples = 0;
};

// Residuals in degrees (network - truth); non-finite values are skipped.
// Fewer than 2 usable residuals give variance 0 and samples < 2.
MeasurementNoise EstimateMeasurementNoise(std::span<const double> residuals_deg,
                                          VarianceMethod method = VarianceMethod::kSample);

// Lag-1 autocorrelation of the residuals within runs of consecutive frames
// (each run in time order; pooled over runs, about each run's mean), in
// [-1, 1]; 0 with fewer than two pairs. The filter assumes white
// measurement noise: on synth-like motion with a 9.7-degree mean error it
// brings 9.79 -> 6.58 degrees for white noise, 9.70 -> 8.61 at correlation
// 0.5, and 9.95 -> 10.42 (worse) at 0.8 (tests/filter). A high value says the
// network's errors persist (a bias per pose), which no smoothing removes:
// check the parameters with TuneKalmanParams below.
double ResidualLag1Correlation(std::span<const std::vector<double>> runs);

struct TimedAngle {
  int64_t t_us = 0;
  double deg = 0;
};

struct ProcessFitOptions {
  // A step longer than this (or not positive) breaks a sequence.
  int64_t max_step_us = 500'000;
  // Variance of independent noise on the truth itself, deg^2 (0 for exact
  // truth; step^2 / 12 for angles written with a rounding step, e.g.
  // (0.001)^2 / 12 for frames.csv's three decimals). Its share of D^2 is
  // removed.
  double truth_noise_var_deg2 = 0;
};

struct ProcessNoise {
  double q_deg2_s3 = 0;
  size_t triples = 0;   // terms in the sums
  size_t segments = 0;  // unbroken runs with at least 3 samples
};

ProcessNoise EstimateProcessNoise(std::span<const std::vector<TimedAngle>> sequences,
                                  const ProcessFitOptions& options = {});

enum class AngleAxis { kPan, kTilt, kRoll };

// Ground-truth runs of one angle from a dataset's frames, in file order: a
// run ends at a frame without that angle or without a person, at a change of
// person, and at a step <= 0 or > max_step_us.
std::vector<std::vector<TimedAngle>> TruthSequences(const std::vector<dataset::FrameRecord>& frames, AngleAxis axis,
                                                    int64_t max_step_us = 500'000);

// Replaying measured sequences through the engine's own filter (the exact
// board arithmetic), to check or tune fitted parameters on held-out data
// (e.g. the network's outputs on the cross-evaluation set).
struct ReplayFrame {
  int64_t t_us = 0;
  double truth_deg = 0;
  bool measured = false;  // false: a frame without a pose (Predict)
  double measured_deg = 0;
};

struct ReplayScore {
  double raw_mae_deg = 0;       // mean |measured - truth| over the measured frames
  double filtered_mae_deg = 0;  // mean |filtered - truth| over the same frames
  size_t frames = 0;
};

// Each run starts with a fresh filter; measurements are rounded to Q8.8.
ReplayScore ReplayFilter(const filter::KalmanParams& params, std::span<const std::vector<ReplayFrame>> runs);

struct TuneResult {
  filter::KalmanParams params;  // the best of the grid
  ReplayScore best;
  ReplayScore start;  // at (q0, r0)
};

// The filtered mean absolute error over a grid of q0 x {1/8 .. 8} and
// r0 x {1/8 .. 32} (factors of 2); the best point wins (ties: the first).
// The white-noise model behind the fit fails when the measurement errors
// persist from frame to frame: then the fitted (q, r) can filter worse than
// no filter at all (the estimate trails each run of error), and the grid
// finds the best trade-off (for strongly correlated errors: follow the
// measurements closely). tests/filter: correlation 0.8 on synth-like motion,
// raw 9.78, fitted 10.22, tuned 9.78 degrees.
TuneResult TuneKalmanParams(std::span<const std::vector<ReplayFrame>> runs, double q0_deg2_s3, double r0_deg2,
                            uint32_t reset_after_frames = 15);

// v * 256 rounded to the nearest integer and clamped to [lo, hi] (NaN -> lo).
uint32_t ToQ24_8(double v, uint32_t lo, uint32_t hi);

// q (deg^2/s^3) and r (deg^2) as the engine's parameters, each clamped into
// the range KalmanParams::Validate() accepts; the other fields keep their
// defaults. The result always validates.
filter::KalmanParams ToKalmanParams(double q_deg2_s3, double r_deg2, uint32_t reset_after_frames = 15);

}  // namespace hpe::tools
