#include "engine/pose/model_self_test.h"

#include "engine/core/crc32.h"
#include "engine/core/prng.h"
#include "engine/pose/mlp.h"
#include "engine/pose/mlp_kernels.h"

namespace hpe::pose {
namespace {

// Pattern k of the built-in set, `n` bytes.
void FillPattern(int32_t k, uint8_t* p, int32_t n) {
  Pcg32 rng(0x5e1f7e57u + static_cast<uint64_t>(k));
  for (int32_t i = 0; i < n; ++i) {
    const int32_t col = i % 24, row = (i / 24) % 32;
    switch (k) {
      case 0: p[i] = 0; break;
      case 1: p[i] = 255; break;
      case 2: p[i] = 128; break;
      case 3: p[i] = static_cast<uint8_t>(col * 255 / 23); break;
      case 4: p[i] = static_cast<uint8_t>(row * 255 / 31); break;
      case 5: p[i] = ((col / 4 + row / 4) & 1) != 0 ? 230 : 25; break;
      default: p[i] = static_cast<uint8_t>(rng.NextU32() >> 24); break;
    }
  }
}

}  // namespace

const char* SelfTestFailureName(SelfTestFailure f) {
  switch (f) {
    case SelfTestFailure::kNone: return "passed";
    case SelfTestFailure::kRunFailed: return "a network run failed";
    case SelfTestFailure::kKernelsDisagree: return "the SIMD kernel disagrees with the scalar reference";
    case SelfTestFailure::kAngleOutOfRange: return "an angle outside the network's output range";
    case SelfTestFailure::kConstantOutput: return "the same output for every pattern (the network ignores its input)";
  }
  return "unknown";
}

Status SelfTestModel(const PoseModel& model, ModelSelfTestReport* report) {
  if (report == nullptr) return Status::kInvalidArgument;
  *report = ModelSelfTestReport{};
  if (!model.parsed()) return Status::kNotInitialised;
  static_assert(kMaxMlpInputs <= 1536, "pattern buffer below");
  uint8_t pattern[1536];
  const int32_t n = model.inputs();
  if (n <= 0 || n > 1536) return Status::kMalformed;
  const kernels::MlpKernelSet& scalar = kernels::ScalarMlpKernels();
  const kernels::MlpKernelSet& simd = kernels::SimdMlpKernels();
  const auto fail = [&](SelfTestFailure f, PoseAngle a, int32_t k) {
    report->failure = f;
    report->network = a;
    report->pattern = k;
    return Status::kMalformed;
  };
  for (int32_t ai = 0; ai < kPoseAngles; ++ai) {
    const PoseAngle a = static_cast<PoseAngle>(ai);
    if (!model.has(a)) continue;
    const QuantisedMlp& net = model.network(a);
    const int32_t lo = net.angle_at_0_q8 < net.angle_at_1_q8 ? net.angle_at_0_q8 : net.angle_at_1_q8;
    const int32_t hi = net.angle_at_0_q8 < net.angle_at_1_q8 ? net.angle_at_1_q8 : net.angle_at_0_q8;
    uint32_t crc = 0;
    int32_t min_y = kActivationOneQ15, max_y = 0;
    for (int32_t k = 0; k < kSelfTestPatterns; ++k) {
      FillPattern(k, pattern, n);
      const std::span<const uint8_t> in(pattern, static_cast<size_t>(n));
      int32_t y_ref = 0, y_simd = 0;
      AngleQ8 angle_ref, angle_simd;
      Status st = RunMlp(net, in, scalar, &y_ref, &angle_ref);
      if (st == Status::kOk) st = RunMlp(net, in, simd, &y_simd, &angle_simd);
      if (st != Status::kOk) {
        report->run_status = st;
        return fail(SelfTestFailure::kRunFailed, a, k);
      }
      if (y_ref != y_simd || angle_ref.raw() != angle_simd.raw()) return fail(SelfTestFailure::kKernelsDisagree, a, k);
      if (angle_ref.raw() < lo || angle_ref.raw() > hi) return fail(SelfTestFailure::kAngleOutOfRange, a, k);
      const uint8_t le[4] = {static_cast<uint8_t>(y_ref), static_cast<uint8_t>(y_ref >> 8),
                             static_cast<uint8_t>(y_ref >> 16), static_cast<uint8_t>(y_ref >> 24)};
      crc = Crc32(le, crc);
      min_y = y_ref < min_y ? y_ref : min_y;
      max_y = y_ref > max_y ? y_ref : max_y;
    }
    report->output_crc[ai] = crc;
    report->min_y_q15[ai] = min_y;
    report->max_y_q15[ai] = max_y;
    if (min_y == max_y) return fail(SelfTestFailure::kConstantOutput, a, -1);
  }
  return Status::kOk;
}

}  // namespace hpe::pose
