// A pose model's self-test on the board, before it is used (hpe install runs
// it on every model it installs): each network of the model runs on
// kSelfTestPatterns built-in patterns (all 0, all 255, mid-gray, a vertical
// and a horizontal ramp, a checkerboard, then pseudo-random patterns from a
// fixed seed) with the scalar reference kernel and with this CPU's SIMD
// kernel. It passes when every run succeeds, the two kernels agree
// bit for bit, every angle lies between the network's two output ends, and no
// network gives one output for every pattern (a network that ignores its
// input). Integers only, no heap; about 1.5 KiB of pattern and 4 KiB of
// RunMlp stack.
#pragma once

#include <cstdint>

#include "engine/core/status.h"
#include "engine/pose/pose_model.h"

namespace hpe::pose {

inline constexpr int32_t kSelfTestPatterns = 12;

enum class SelfTestFailure : uint8_t {
  kNone = 0,
  kRunFailed,         // RunMlp refused (the status is in the report)
  kKernelsDisagree,   // scalar and SIMD outputs differ
  kAngleOutOfRange,   // an angle outside [angle_at_0, angle_at_1]
  kConstantOutput,    // the same output for every pattern
};
const char* SelfTestFailureName(SelfTestFailure f);

struct ModelSelfTestReport {
  SelfTestFailure failure = SelfTestFailure::kNone;
  PoseAngle network = PoseAngle::kPan;  // the network that failed
  int32_t pattern = -1;                 // the pattern it failed on (-1: all of them)
  Status run_status = Status::kOk;      // with kRunFailed
  // Per network present: the outputs' checksum (CRC-32 of the int32 y_q15
  // values, little-endian, pattern by pattern) and range, Q15.
  uint32_t output_crc[kPoseAngles] = {};
  int32_t min_y_q15[kPoseAngles] = {};
  int32_t max_y_q15[kPoseAngles] = {};
};

// kOk when the model passes; kMalformed with report->failure set when it does
// not; kNotInitialised for a model that was never parsed.
Status SelfTestModel(const PoseModel& model, ModelSelfTestReport* report);

}  // namespace hpe::pose
