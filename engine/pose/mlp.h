// The int8 network of thesis 2.5: pattern -> hidden layer (sigmoid) -> one
// output (sigmoid) -> angle. Integers only; the host (tools/common/pose_model.h)
// turns a float network (tools/common/float_mlp.h) into this form.
//
// Forward pass, for a pattern p_i (uint8, activation p_i / 255), i < inputs:
//   acc_j = sum_i w1[j * inputs + i] * p_i                       int32, exact
//           (|acc_j| <= 1536 * 128 * 255 < 2^26)
//   z_j   = MultiplyByQuantizedMultiplier(SatAdd32(acc_j, b1_j), m1_j, s1_j)
//           pre-activation in Q12 (4096 = 1.0), core/rounding.h's rule
//   h_j   = SigmoidQ15(z_j)                                      Q15, 0..32768
//   a     = b2 + sum_j w2_j * h_j                                int64, exact
//   z     = sat32(MulShiftRound64(a, m2, 31 - s2))               Q12
//   y     = SigmoidQ15(z)                                        Q15, 0..32768
//   angle = angle_at_0 + RoundingShiftRight((angle_at_1 - angle_at_0) * y, 15)
//                                                                AngleQ8 (Q8.8 deg)
// The real network this approximates (the float oracle FloatMlpOutput):
//   w1_real[j][i] ~= w1 * scale_j, b1_real_j ~= b1_j * scale_j / 255 and
//   m1_j * 2^(s1_j - 31) ~= 4096 * scale_j / 255 (one int8 scale per hidden
//   unit); w2_real_j ~= w2_j * scale2, b2_real ~= b2 * scale2 / 32768 and
//   m2 * 2^(s2 - 31) ~= 4096 * scale2 / 32768 (the output weights are int16:
//   only `hidden` of them, and int8 there would cost about a degree).
//
// SigmoidQ15: the table of sigmoid_table.h (-16 .. 16 in steps of 1/16) with
// linear interpolation between entries (|error| < 6e-5); 0 below -16 and
// 32768 above +16.
#pragma once

#include <cstdint>
#include <span>

#include "engine/core/fixed_point.h"
#include "engine/core/status.h"
#include "engine/pose/mlp_kernels.h"

namespace hpe::pose {

inline constexpr int32_t kMaxHidden = 128;
inline constexpr int32_t kMaxMlpInputs = 1536;        // = kMaxPatternInputs
inline constexpr int32_t kPreActivationFracBits = 12;  // Q12 pre-activations
inline constexpr int32_t kActivationOneQ15 = 32768;

// The logistic function of a Q12 pre-activation, Q15 result in [0, 32768].
int32_t SigmoidQ15(int32_t z_q12);

struct QuantisedMlp {
  int32_t inputs = 0;          // [1, kMaxMlpInputs]; 768 or 1536 in a model
  int32_t hidden = 0;          // [1, kMaxHidden]
  const int8_t* w1 = nullptr;  // hidden x inputs, row-major; not owned (views a blob)
  int32_t b1[kMaxHidden] = {};  // hidden biases in accumulator units (any int32)
  int32_t m1[kMaxHidden] = {};  // requantisation multipliers, [0, 2^31)
  int8_t s1[kMaxHidden] = {};   // requantisation shifts, [-31, 30]
  int16_t w2[kMaxHidden] = {};  // output weights (any int16)
  int32_t b2 = 0;               // output bias (any int32)
  int32_t m2 = 0;               // [0, 2^31)
  int8_t s2 = 0;                // [-31, 30]
  int16_t angle_at_0_q8 = -90 * 256;  // angle of output 0 (AngleQ8)
  int16_t angle_at_1_q8 = 90 * 256;   // angle of output 1 (AngleQ8)
};

// kOk, or kInvalidArgument for a field outside the ranges above (w1 null).
Status ValidateQuantisedMlp(const QuantisedMlp& net);

// One forward pass of a validated net (the caller validated it once, e.g.
// PoseModel::Parse): *y_q15 = y (0..32768), *angle = the angle. pattern must
// hold at least net.inputs bytes (kCapacityExceeded otherwise). No heap; about
// 4 KiB of stack.
Status RunMlp(const QuantisedMlp& net, std::span<const uint8_t> pattern, const kernels::MlpKernelSet& k,
              int32_t* y_q15, AngleQ8* angle);

// The output mapping alone: angle_at_0 + round((angle_at_1 - angle_at_0) y / 32768).
AngleQ8 OutputToAngle(const QuantisedMlp& net, int32_t y_q15);

}  // namespace hpe::pose
