// The Kalman filter of thesis 3.4.4 and appendix C, in fixed point: one
// constant-velocity filter per head angle.
//
//   state x = (angle deg, angular velocity deg/s),  A(dt) = [1 dt; 0 1],
//   H = [1 0],  process noise from white angular acceleration of spectral
//   density q (deg^2/s^3):  Q(dt) = q [dt^3/3  dt^2/2; dt^2/2  dt],
//   measurement variance r (deg^2).
//
//   predict:  x = A x,  P = A P A^T + Q(dt)
//   correct:  S = P00 + r,  K = (P00, P01) / S,  x += K (z - x0),
//             P00 = P00 r/S,  P01 = P01 r/S,  P11 = P11 - K1 P01
//             (the same as P = (I - K H) P, written so P00 stays positive)
//
// dt comes from the frame timestamps (int64 microseconds, any epoch).
//
// Fixed point (all int64, saturating, the engine's one rounding rule):
//   angle          Q32 degrees          (step 2^-32 deg, clamped to +-2^20 deg)
//   velocity       Q32 degrees / second (clamped to +-2^20 deg/s)
//   covariance     Q32: P00 deg^2, P01 deg^2/s, P11 deg^2/s^2
//   dt             Q32 seconds (RoundedDiv of the microseconds by 10^6)
//   gains K0, K1   Q30 (K1 in 1/s), from one 64-bit division 2^62 / S
// With the Params ranges below nothing reaches the int64 limits (2^31 deg^2
// in Q32): the covariance is bounded by its Riccati steady state while
// measurements come, and by P00 + P11 T^2 + q T^3 / 3 <= 4.4e8 deg^2 over at
// most max_gap_us = T <= 10 s without one (the filter forgets after that). The state is odd-symmetric: the mirrored measurement
// sequence (z -> -z, same timestamps) gives the exactly mirrored output.
//
// Timestamps:
//   * t_us equal to the last call's: no prediction (dt = 0);
//   * t_us earlier than the last call's (a clock jump, a new recording): the
//     filter forgets; Update() then restarts from its measurement;
//   * more than max_gap_us since the last measurement: the filter forgets
//     (Predict) or restarts from the measurement (Update);
//   * reset_after_frames consecutive Predict() calls (frames without a
//     measurement): at the reset_after_frames-th one the filter forgets; it
//     predicts through the ones before. The next Update() restarts it.
// A restart takes the measurement as the angle (variance init_angle_var or
// r), zero velocity (variance init_velocity_var).
//
// Fast turns (fade_gate g > 0, off by default): a constant-velocity filter
// tuned for a steady head lags a quick turn and overshoots when it stops.
// When the normalised innovation e = (z - x0)^2 / S of a measurement (after
// the prediction, S = P00 + r) exceeds g, the predicted P is multiplied by
//   lambda = min(e / g, 256, V / P11)   (V = (1000 deg/s)^2, the largest
//                                       first velocity variance)
// before the correction, so that the filter follows the measurement (a
// fading-memory step). One factor for all of P keeps it positive definite;
// P00 lambda <= (z - x0)^2 / g. In fixed point e is compared as
// (|z - x0| in Q16, at most 2^15 deg)^2 against g S, lambda is Q8.
//
// Memory: a few int64 inside the object; no buffers.
#pragma once

#include <cstdint>

#include "engine/core/fixed_point.h"
#include "engine/core/status.h"

namespace hpe::filter {

// The accepted ranges of KalmanParams (Validate()).
inline constexpr uint32_t kMaxQQ8 = 256'000'000u;            // 10^6 deg^2/s^3
inline constexpr uint32_t kMaxRQ8 = 8'294'400u;              // 180^2 deg^2
inline constexpr uint32_t kMaxResetFrames = 10000u;
inline constexpr uint32_t kMaxInitVelocityVarQ8 = 256'000'000u;  // (1000 deg/s)^2
inline constexpr int64_t kMinGapUs = 1000, kMaxGapUs = 10'000'000;
inline constexpr uint32_t kMinFadeGateQ8 = 256u, kMaxFadeGateQ8 = 16384u;
inline constexpr uint32_t kMaxFadeQ8 = 256u * 256u;  // lambda <= 256

struct KalmanParams {
  // Spectral density of the white angular acceleration, deg^2/s^3 in Q24.8.
  // 1 .. 256'000'000 (1/256 .. 10^6 deg^2/s^3). Default 4000 deg^2/s^3: the
  // pan motion of `hpe synth` (fixations and minimum-jerk shifts at up to
  // ~250 deg/s) gives 3300..5000 by tools/common/kalman_fit at 15 frames/s.
  uint32_t q_q8 = 4000u * 256u;
  // Measurement variance (the network's angle error), deg^2 in Q24.8.
  // 1 .. 8'294'400 (1/256 .. 180^2 deg^2). Default 100 deg^2 (10 deg std).
  uint32_t r_q8 = 100u * 256u;
  // Frames without a measurement after which the filter forgets. 1 .. 10000
  // (1 = never predict through a frame without a measurement). Default 15
  // (one second at the thesis' 15 frames per second).
  uint32_t reset_after_frames = 15;
  // Variance of the first angle after a restart, deg^2 in Q24.8; 0 = r (the
  // first state is one measurement). 0 .. 8'294'400. Default 0.
  uint32_t init_angle_var_q8 = 0;
  // Variance of the (zero) first velocity, deg^2/s^2 in Q24.8. 1 ..
  // 256'000'000 (up to (1000 deg/s)^2). Default (100 deg/s)^2.
  uint32_t init_velocity_var_q8 = 10000u * 256u;
  // Longest time without a measurement the filter predicts through, us.
  // 1000 .. 10'000'000. Default 2 s.
  int64_t max_gap_us = 2'000'000;
  // Normalised innovation above which P is inflated (see the header
  // comment), Q24.8; 0 = off, else 256 .. 16384 (1 .. 64). Default off.
  uint32_t fade_gate_q8 = 0;

  Status Validate() const;
};

// The fields above as the model blob carries them (q_q8, r_q8,
// reset_after_frames) are all a host tool must fill; the rest keep defaults.

class AngleKalman {
 public:
  // Validates and takes the parameters; the filter starts empty.
  Status Init(const KalmanParams& params);

  // A frame with a measured angle at time t_us. kNotInitialised before Init.
  Status Update(int64_t t_us, AngleQ8 measured);
  // A frame without a measurement at time t_us: predicts (or forgets, see
  // the header comment). kNotInitialised before Init.
  Status Predict(int64_t t_us);
  // Forget the state (the next Update restarts).
  void Reset();

  // True while the filter has a state (after an Update, until it forgets).
  bool valid() const { return has_state_; }
  // The filtered angle, degrees Q8.8, saturated to +-(128 - 1/256) (a
  // prediction through a gap may run past the measurable range); 0 when
  // !valid().
  AngleQ8 angle() const;
  // Angular velocity, deg/s in Q24.8 (saturated to int32); 0 when !valid().
  int32_t velocity_q8() const;
  // Variance of the filtered angle, deg^2 in Q24.8 (saturated); 0 when !valid().
  uint32_t angle_variance_q8() const;
  // Consecutive Predict() calls since the last Update() or Reset().
  uint32_t frames_without_measurement() const { return missed_; }

  // The raw state, for tests and diagnostics (formats in the header comment).
  int64_t angle_q32() const { return x0_; }
  int64_t velocity_q32() const { return x1_; }
  int64_t p00_q32() const { return p00_; }
  int64_t p01_q32() const { return p01_; }
  int64_t p11_q32() const { return p11_; }

 private:
  void Start(int64_t t_us, AngleQ8 measured);
  void PropagateTo(int64_t t_us);
  void Fade(int64_t innovation, int64_t r);

  KalmanParams params_;
  bool initialised_ = false;
  bool has_state_ = false;
  int64_t t_us_ = 0;       // time of the state
  int64_t t_meas_us_ = 0;  // time of the last measurement
  uint32_t missed_ = 0;
  int64_t x0_ = 0, x1_ = 0;
  int64_t p00_ = 0, p01_ = 0, p11_ = 0;
};

struct PoseFilterParams {
  KalmanParams pan, tilt, roll;
  Status Validate() const;
};

// Three filters, one per angle, fed together.
class PoseFilter {
 public:
  Status Init(const PoseFilterParams& params);
  Status Update(int64_t t_us, AngleQ8 pan, AngleQ8 tilt, AngleQ8 roll);
  // A model without a roll network: pan and tilt measured, roll predicted
  // (so roll() forgets after reset_after_frames and stays !valid()).
  Status UpdatePanTilt(int64_t t_us, AngleQ8 pan, AngleQ8 tilt);
  // A frame without a pose (no head, or a pose the pipeline refused).
  Status Predict(int64_t t_us);
  void Reset();

  // Pan (and tilt, fed together) have a state.
  bool valid() const { return pan_.valid(); }
  const AngleKalman& pan() const { return pan_; }
  const AngleKalman& tilt() const { return tilt_; }
  const AngleKalman& roll() const { return roll_; }

 private:
  AngleKalman pan_, tilt_, roll_;
};

}  // namespace hpe::filter
