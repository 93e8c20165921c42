#include "engine/filter/kalman.h"

#include <bit>

#include "engine/core/rounding.h"

namespace hpe::filter {
namespace {

constexpr int64_t kMicrosPerSecond = 1'000'000;
constexpr int kStateFrac = 32;  // angle and velocity
constexpr int kCovFrac = 32;    // covariance
constexpr int kGainFrac = 30;
constexpr int64_t kStateLimit = int64_t{1} << (20 + kStateFrac);  // +-2^20 deg, deg/s

constexpr int64_t Clamp(int64_t v, int64_t lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

// The gains K0 = P00 / S and K1 = P01 / S in Q30 (S > 0) with one division:
// S (and both numerators, by the same rounded shift) is brought below 2^32,
// inv = floor(2^62 / S) (>= 2^30, relative error < 2^-30), K = num * inv / 2^32
// rounded. K0 <= 2^30 as P00 < S. Odd in the numerators.
void GainsQ30(int64_t p00, int64_t p01, int64_t s, int64_t* k0, int64_t* k1) {
  const int len = 64 - std::countl_zero(static_cast<uint64_t>(s));
  if (len > 32) {
    const int k = len - 32;
    p00 = RoundingShiftRight(p00, k);
    p01 = RoundingShiftRight(p01, k);
    s = RoundingShiftRight(s, k);
  }
  const int64_t inv = static_cast<int64_t>((uint64_t{1} << 62) / static_cast<uint64_t>(s));
  *k0 = MulShiftRound64(p00, inv, 32);
  *k1 = MulShiftRound64(p01, inv, 32);
}

int64_t Mul(int64_t a, int64_t b, int shift) { return MulShiftRound64(a, b, shift); }

}  // namespace

Status KalmanParams::Validate() const {
  if (q_q8 < 1u || q_q8 > kMaxQQ8) return Status::kInvalidArgument;
  if (r_q8 < 1u || r_q8 > kMaxRQ8) return Status::kInvalidArgument;
  if (reset_after_frames < 1u || reset_after_frames > kMaxResetFrames) return Status::kInvalidArgument;
  if (init_angle_var_q8 > kMaxRQ8) return Status::kInvalidArgument;
  if (init_velocity_var_q8 < 1u || init_velocity_var_q8 > kMaxInitVelocityVarQ8) return Status::kInvalidArgument;
  if (max_gap_us < kMinGapUs || max_gap_us > kMaxGapUs) return Status::kInvalidArgument;
  if (fade_gate_q8 != 0 && (fade_gate_q8 < kMinFadeGateQ8 || fade_gate_q8 > kMaxFadeGateQ8)) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status AngleKalman::Init(const KalmanParams& params) {
  HPE_RETURN_IF_ERROR(params.Validate());
  params_ = params;
  initialised_ = true;
  Reset();
  return Status::kOk;
}

void AngleKalman::Reset() {
  has_state_ = false;
  missed_ = 0;
  t_us_ = t_meas_us_ = 0;
  x0_ = x1_ = 0;
  p00_ = p01_ = p11_ = 0;
}

void AngleKalman::Start(int64_t t_us, AngleQ8 measured) {
  has_state_ = true;
  missed_ = 0;
  t_us_ = t_meas_us_ = t_us;
  x0_ = static_cast<int64_t>(measured.raw()) * (int64_t{1} << (kStateFrac - 8));
  x1_ = 0;
  const uint32_t var0 = params_.init_angle_var_q8 != 0 ? params_.init_angle_var_q8 : params_.r_q8;
  p00_ = static_cast<int64_t>(var0) << (kCovFrac - 8);
  p01_ = 0;
  p11_ = static_cast<int64_t>(params_.init_velocity_var_q8) << (kCovFrac - 8);
}

// x = A x, P = A P A^T + Q(dt) from the state's time to t_us (t_us >= t_us_,
// t_us - t_us_ <= max_gap_us, checked by the callers).
void AngleKalman::PropagateTo(int64_t t_us) {
  const int64_t dt_us = t_us - t_us_;
  t_us_ = t_us;
  if (dt_us == 0) return;
  const int64_t dt = RoundedDiv(dt_us * (int64_t{1} << kStateFrac), kMicrosPerSecond);  // Q32 s
  x0_ = Clamp(SatAdd64(x0_, Mul(x1_, dt, kStateFrac)), kStateLimit);

  const int64_t q = static_cast<int64_t>(params_.q_q8) << (kCovFrac - 8);
  const int64_t q11 = Mul(q, dt, kStateFrac);               // q dt
  const int64_t q_dt2 = Mul(q11, dt, kStateFrac);           // q dt^2
  const int64_t q01 = RoundingShiftRight(q_dt2, 1);         // q dt^2 / 2
  const int64_t q00 = RoundedDiv(Mul(q_dt2, dt, kStateFrac), 3);  // q dt^3 / 3

  const int64_t t01 = SatAdd64(p01_, Mul(p11_, dt, kStateFrac));  // P01 + dt P11
  const int64_t p00 = SatAdd64(SatAdd64(p00_, Mul(p01_, dt, kStateFrac)), Mul(t01, dt, kStateFrac));
  p00_ = SatAdd64(p00, q00);
  p01_ = SatAdd64(t01, q01);
  p11_ = SatAdd64(p11_, q11);
}

Status AngleKalman::Update(int64_t t_us, AngleQ8 measured) {
  if (!initialised_) return Status::kNotInitialised;
  if (has_state_ && (t_us < t_us_ || SatSub64(t_us, t_meas_us_) > params_.max_gap_us)) has_state_ = false;
  if (!has_state_) {
    Start(t_us, measured);
    return Status::kOk;
  }
  PropagateTo(t_us);
  missed_ = 0;
  t_meas_us_ = t_us;

  const int64_t r = static_cast<int64_t>(params_.r_q8) << (kCovFrac - 8);
  const int64_t z = static_cast<int64_t>(measured.raw()) * (int64_t{1} << (kStateFrac - 8));
  const int64_t innovation = SatSub64(z, x0_);
  if (params_.fade_gate_q8 != 0) Fade(innovation, r);
  const int64_t s = SatAdd64(p00_, r);  // > 0: p00_ >= 0, r >= 2^24
  int64_t k0 = 0, k1 = 0;
  GainsQ30(p00_, p01_, s, &k0, &k1);
  const int64_t g = (int64_t{1} << kGainFrac) - k0;  // r / S = 1 - K0
  x0_ = Clamp(SatAdd64(x0_, Mul(k0, innovation, kGainFrac)), kStateLimit);
  x1_ = Clamp(SatAdd64(x1_, Mul(k1, innovation, kGainFrac)), kStateLimit);

  int64_t p11 = SatSub64(p11_, Mul(k1, p01_, kGainFrac));
  if (p11 < 0) p11 = 0;  // only by rounding of a (near) singular P
  p11_ = p11;
  p01_ = Mul(g, p01_, kGainFrac);
  p00_ = Mul(g, p00_, kGainFrac);
  return Status::kOk;
}

// The fading step of the header comment. innovation Q32 deg, r Q32 deg^2.
void AngleKalman::Fade(int64_t innovation, int64_t r) {
  constexpr int64_t kNuLimit = int64_t{1} << (15 + kStateFrac);  // 2^15 deg
  const int64_t nu = innovation < 0 ? -Clamp(innovation, kNuLimit) : Clamp(innovation, kNuLimit);
  const int64_t nu16 = RoundingShiftRight(nu, kStateFrac - 16);  // Q16 deg, <= 2^31
  const int64_t nu2 = nu16 * nu16;                               // Q32 deg^2, <= 2^62
  const int64_t s8 = RoundingShiftRight(SatAdd64(p00_, r), 8);   // S in Q24, < 2^56
  const int64_t gate = static_cast<int64_t>(params_.fade_gate_q8);
  if (s8 > INT64_MAX / gate) return;                             // g S beyond any innovation
  const int64_t gs = s8 * gate;                                  // g S, Q32 deg^2 (g in Q8)
  if (nu2 <= gs) return;
  // lambda in Q8 = 256 nu2 / (g S): nu2 / (g S / 256), g S / 256 >= 2^16.
  int64_t lam = nu2 / RoundingShiftRight(gs, 8);
  if (lam > static_cast<int64_t>(kMaxFadeQ8)) lam = kMaxFadeQ8;
  if (p11_ > 0) {
    const int64_t vmax = static_cast<int64_t>(kMaxInitVelocityVarQ8) << (kCovFrac - 8 + 8);  // Q32, times 2^8
    const int64_t cap = vmax / p11_;                                                         // V / P11 in Q8
    if (lam > cap) lam = cap;
  }
  if (lam <= 256) return;
  p00_ = Mul(p00_, lam, 8);
  p01_ = Mul(p01_, lam, 8);
  p11_ = Mul(p11_, lam, 8);
}

Status AngleKalman::Predict(int64_t t_us) {
  if (!initialised_) return Status::kNotInitialised;
  if (missed_ < UINT32_MAX) ++missed_;
  if (!has_state_) return Status::kOk;
  if (missed_ >= params_.reset_after_frames || t_us < t_us_ ||
      SatSub64(t_us, t_meas_us_) > params_.max_gap_us) {
    has_state_ = false;  // forget; frames_without_measurement() keeps counting
    return Status::kOk;
  }
  PropagateTo(t_us);
  return Status::kOk;
}

AngleQ8 AngleKalman::angle() const {
  if (!has_state_) return AngleQ8{};
  // Saturated symmetrically (+-32767) so that mirrored inputs stay mirrored.
  const int64_t a = RoundingShiftRight(x0_, kStateFrac - 8);
  return AngleQ8::FromRaw(static_cast<int16_t>(Clamp(a, INT16_MAX)));
}

int32_t AngleKalman::velocity_q8() const {
  if (!has_state_) return 0;
  return SaturateCast<int32_t>(RoundingShiftRight(x1_, kStateFrac - 8));
}

uint32_t AngleKalman::angle_variance_q8() const {
  if (!has_state_) return 0;
  return SaturateCast<uint32_t>(RoundingShiftRight(p00_, kCovFrac - 8));
}

Status PoseFilterParams::Validate() const {
  HPE_RETURN_IF_ERROR(pan.Validate());
  HPE_RETURN_IF_ERROR(tilt.Validate());
  return roll.Validate();
}

Status PoseFilter::Init(const PoseFilterParams& params) {
  HPE_RETURN_IF_ERROR(params.Validate());
  HPE_RETURN_IF_ERROR(pan_.Init(params.pan));
  HPE_RETURN_IF_ERROR(tilt_.Init(params.tilt));
  return roll_.Init(params.roll);
}

Status PoseFilter::Update(int64_t t_us, AngleQ8 pan, AngleQ8 tilt, AngleQ8 roll) {
  HPE_RETURN_IF_ERROR(pan_.Update(t_us, pan));
  HPE_RETURN_IF_ERROR(tilt_.Update(t_us, tilt));
  return roll_.Update(t_us, roll);
}

Status PoseFilter::UpdatePanTilt(int64_t t_us, AngleQ8 pan, AngleQ8 tilt) {
  HPE_RETURN_IF_ERROR(pan_.Update(t_us, pan));
  HPE_RETURN_IF_ERROR(tilt_.Update(t_us, tilt));
  return roll_.Predict(t_us);
}

Status PoseFilter::Predict(int64_t t_us) {
  HPE_RETURN_IF_ERROR(pan_.Predict(t_us));
  HPE_RETURN_IF_ERROR(tilt_.Predict(t_us));
  return roll_.Predict(t_us);
}

void PoseFilter::Reset() {
  pan_.Reset();
  tilt_.Reset();
  roll_.Reset();
}

}  // namespace hpe::filter
