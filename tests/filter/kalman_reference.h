// The float (double) reference of engine/filter/kalman.h: the textbook
// equations of thesis appendix C with A = [1 dt; 0 1], H = [1 0] and the
// white-acceleration Q(dt), and the same documented rules for timestamps,
// gaps and restarts. The oracle the fixed-point filter is tested against.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/filter/kalman.h"

namespace hpe::filter::test {

class RefKalman {
 public:
  explicit RefKalman(const KalmanParams& p)
      : q_(p.q_q8 / 256.0),
        r_(p.r_q8 / 256.0),
        var0_((p.init_angle_var_q8 != 0 ? p.init_angle_var_q8 : p.r_q8) / 256.0),
        vvar0_(p.init_velocity_var_q8 / 256.0),
        reset_after_(p.reset_after_frames),
        max_gap_(p.max_gap_us),
        gate_(p.fade_gate_q8 / 256.0) {}

  void Update(int64_t t_us, double z) {
    if (valid_ && (t_us < t_ || t_us - t_meas_ > max_gap_)) valid_ = false;
    if (!valid_) {
      valid_ = true;
      t_ = t_meas_ = t_us;
      x0_ = z;
      x1_ = 0;
      p00_ = var0_;
      p01_ = 0;
      p11_ = vvar0_;
      missed_ = 0;
      return;
    }
    Propagate(t_us);
    missed_ = 0;
    t_meas_ = t_us;
    const double y = z - x0_;
    // Fast turns: P times lambda = min(e / g, 256, V / P11) when the
    // normalised innovation e = y^2 / S exceeds the gate g; lambda rounded
    // down to 1/256 as the engine's Q8 factor.
    if (gate_ > 0) {
      const double e = y * y / (p00_ + r_);
      if (e > gate_) {
        double lam = std::floor(256.0 * e / gate_);
        lam = std::min(lam, 65536.0);
        if (p11_ > 0) lam = std::min(lam, std::floor(256.0 * kMaxInitVelocityVarQ8 / 256.0 / p11_));
        if (lam > 256) {
          ++fades_;
          p00_ *= lam / 256;
          p01_ *= lam / 256;
          p11_ *= lam / 256;
        }
      }
    }
    // K = P H^T (H P H^T + R)^-1, x += K (z - H x), P = (I - K H) P.
    const double s = p00_ + r_;
    const double k0 = p00_ / s, k1 = p01_ / s;
    x0_ += k0 * y;
    x1_ += k1 * y;
    const double n00 = (1 - k0) * p00_, n01 = (1 - k0) * p01_, n11 = p11_ - k1 * p01_;
    p00_ = n00;
    p01_ = n01;
    p11_ = n11;
  }

  void Predict(int64_t t_us) {
    ++missed_;
    if (!valid_) return;
    if (missed_ >= reset_after_ || t_us < t_ || t_us - t_meas_ > max_gap_) {
      valid_ = false;
      return;
    }
    Propagate(t_us);
  }

  bool valid() const { return valid_; }
  int fades() const { return fades_; }  // fading steps taken
  double angle() const { return x0_; }
  double velocity() const { return x1_; }
  double p00() const { return p00_; }
  double p01() const { return p01_; }
  double p11() const { return p11_; }

 private:
  void Propagate(int64_t t_us) {
    const double dt = (t_us - t_) * 1e-6;
    t_ = t_us;
    // x = A x; P = A P A^T + Q.
    x0_ += dt * x1_;
    const double a00 = p00_ + 2 * dt * p01_ + dt * dt * p11_;
    const double a01 = p01_ + dt * p11_;
    p00_ = a00 + q_ * dt * dt * dt / 3;
    p01_ = a01 + q_ * dt * dt / 2;
    p11_ = p11_ + q_ * dt;
  }

  double q_, r_, var0_, vvar0_;
  uint32_t reset_after_;
  int64_t max_gap_;
  double gate_;
  int fades_ = 0;
  bool valid_ = false;
  int64_t t_ = 0, t_meas_ = 0;
  uint32_t missed_ = 0;
  double x0_ = 0, x1_ = 0, p00_ = 0, p01_ = 0, p11_ = 0;
};

}  // namespace hpe::filter::test
