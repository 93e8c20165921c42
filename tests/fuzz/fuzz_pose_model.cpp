// Fuzz target for the pose model blob parser (engine/pose/pose_model.h):
// whatever the bytes, Parse refuses or accepts without reading outside the
// input, and an accepted model runs its networks on a pattern (and on a small
// head) without overflow (UBSan) or out-of-bounds access (ASan), with every
// output in range. The seeds come from the exporter (tests/pose/pose_model_seeds.h).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "engine/core/blob.h"
#include "engine/pose/mlp.h"
#include "engine/pose/pose_model.h"
#include "tests/fuzz/fuzz_target.h"
#include "tests/pose/pose_model_seeds.h"
#include "tools/common/blob_file.h"

namespace {

hpe::pose::PoseModel g_model;
hpe::pose::PoseEstimator g_estimator;

void Run(std::span<const uint8_t> data) {
  if (g_estimator.Init(&g_model) != hpe::Status::kOk) std::abort();
  static uint8_t pattern[hpe::pose::kMaxPatternInputs];
  for (size_t i = 0; i < sizeof pattern; ++i) pattern[i] = data.empty() ? 0 : data[i % data.size()];
  hpe::pose::PoseEstimate out;
  if (g_estimator.EstimateFromPattern(pattern, &out) != hpe::Status::kOk) std::abort();
  hpe::HeadSample head[64];
  for (int i = 0; i < 64; ++i) {
    head[i].x_mm = (i % 8) * 20;
    head[i].y_mm = (i / 8) * 25;
    head[i].z_mm = 1000 + i;
    head[i].u = static_cast<int16_t>(i % 8);
    head[i].v = static_cast<int16_t>(i / 8);
    head[i].gray = pattern[i];
  }
  // The head's centre: a centred-window model needs it (and a line-of-sight
  // model then gives camera-frame angles).
  const hpe::pose::PointMm centre{70, 87, 1032};
  const hpe::Status s = g_estimator.Estimate(head, &out, nullptr, &centre);
  if (s != hpe::Status::kOk && s != hpe::Status::kNoData) std::abort();
  // Without the centre only a centred-window model refuses, as documented.
  const hpe::Status s2 = g_estimator.Estimate(head, &out);
  if (s2 != hpe::Status::kOk && s2 != hpe::Status::kNoData &&
      !(s2 == hpe::Status::kInvalidArgument && g_model.pattern_params().centred_window)) {
    std::abort();
  }
  for (int a = 0; a < hpe::pose::kPoseAngles; ++a) {
    if (out.output_q15[a] < 0 || out.output_q15[a] > 32768) std::abort();
    if (out.has[a] != g_model.has(static_cast<hpe::pose::PoseAngle>(a))) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> in(data, size);
  hpe::pose::PoseModel m;
  if (m.Parse(in) == hpe::Status::kOk) {
    g_model = m;
    Run(in);
  }
  // The same bytes as a payload (past the container's CRC check).
  const std::vector<uint8_t> wrapped =
      hpe::tools::MakeBlob(hpe::BlobKind::kMlp, hpe::pose::kPoseModelPayloadVersion, std::vector<uint8_t>(data, data + size));
  if (m.Parse(wrapped) == hpe::Status::kOk) {
    g_model = m;
    // g_model views `wrapped`: run before it goes.
    Run(in);
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<std::vector<uint8_t>> seeds;
  for (const auto& [name, blob] : hpe::pose::test::PoseModelSeedBlobs()) {
    seeds.push_back(blob);
    seeds.emplace_back(blob.begin() + hpe::kBlobHeaderBytes, blob.end());
  }
  return seeds;
}
