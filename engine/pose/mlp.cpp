// The int8 network's forward pass (mlp.h has the arithmetic).
#include "engine/pose/mlp.h"

#include "engine/core/rounding.h"
#include "engine/pose/sigmoid_table.h"

namespace hpe::pose {

int32_t SigmoidQ15(int32_t z_q12) {
  // Table step 1/16 = 256 in Q12; index and 8-bit fraction of (z + 16).
  constexpr int32_t kStepQ12 = (1 << kPreActivationFracBits) / kSigmoidStepsPerUnit;  // 256
  constexpr int32_t kLimit = kSigmoidTableCentre * kStepQ12;                           // 16.0 in Q12
  if (z_q12 <= -kLimit) return kSigmoidQ15[0];
  if (z_q12 >= kLimit) return kSigmoidQ15[kSigmoidTableSize - 1];
  const int32_t t = z_q12 + kLimit;  // (0, 2 * kLimit)
  const int32_t i = t >> 8;          // 0 .. 511
  const int32_t frac = t & 255;
  const int32_t a = kSigmoidQ15[i], b = kSigmoidQ15[i + 1];
  return a + RoundingShiftRight32((b - a) * frac, 8);
}

Status ValidateQuantisedMlp(const QuantisedMlp& net) {
  if (net.inputs < 1 || net.inputs > kMaxMlpInputs) return Status::kInvalidArgument;
  if (net.hidden < 1 || net.hidden > kMaxHidden) return Status::kInvalidArgument;
  if (net.w1 == nullptr) return Status::kInvalidArgument;
  for (int32_t j = 0; j < net.hidden; ++j) {
    if (net.m1[j] < 0 || net.s1[j] < -31 || net.s1[j] > 30) return Status::kInvalidArgument;
  }
  if (net.m2 < 0 || net.s2 < -31 || net.s2 > 30) return Status::kInvalidArgument;
  return Status::kOk;
}

AngleQ8 OutputToAngle(const QuantisedMlp& net, int32_t y_q15) {
  const int64_t span = static_cast<int64_t>(net.angle_at_1_q8) - net.angle_at_0_q8;
  const int64_t a = net.angle_at_0_q8 + RoundingShiftRight(span * y_q15, 15);
  return AngleQ8::FromRaw(SaturateCast<int16_t>(a));
}

Status RunMlp(const QuantisedMlp& net, std::span<const uint8_t> pattern, const kernels::MlpKernelSet& k,
              int32_t* y_q15, AngleQ8* angle) {
  if (pattern.size() < static_cast<size_t>(net.inputs)) return Status::kCapacityExceeded;
  int32_t acc[kMaxHidden];
  k.dot_rows(pattern.data(), net.inputs, net.w1, net.hidden, acc);
  int64_t a = net.b2;
  for (int32_t j = 0; j < net.hidden; ++j) {
    const int32_t z = MultiplyByQuantizedMultiplier(SatAdd32(acc[j], net.b1[j]), net.m1[j], net.s1[j]);
    a += static_cast<int64_t>(net.w2[j]) * SigmoidQ15(z);  // |a| < 2^31 + 128 * 2^30
  }
  const int32_t z = SaturateCast<int32_t>(MulShiftRound64(a, net.m2, 31 - net.s2));
  const int32_t y = SigmoidQ15(z);
  if (y_q15 != nullptr) *y_q15 = y;
  if (angle != nullptr) *angle = OutputToAngle(net, y);
  return Status::kOk;
}

}  // namespace hpe::pose
