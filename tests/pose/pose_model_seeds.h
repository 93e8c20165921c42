// Small valid pose model blobs made by the exporter: the fuzz target's seeds
// (tests/fuzz/fuzz_pose_model.cpp) and its committed corpus
// (tests/fuzz/corpus/fuzz_pose_model/, checked by PoseModelBlob.FuzzCorpusIsCurrent).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/prng.h"
#include "tools/common/pose_model.h"

namespace hpe::pose::test {

inline tools::FloatMlp TinyFloatMlp(int inputs, int hidden, uint64_t seed) {
  Pcg32 rng(seed);
  tools::FloatMlp m;
  m.inputs = inputs;
  m.hidden = hidden;
  for (int i = 0; i < inputs * hidden; ++i) m.w1.push_back(static_cast<float>(rng.NextInRange(-1000, 1000)) / 20000.0f);
  for (int j = 0; j < hidden; ++j) {
    m.b1.push_back(static_cast<float>(rng.NextInRange(-1000, 1000)) / 1000.0f);
    m.w2.push_back(static_cast<float>(rng.NextInRange(-1000, 1000)) / 300.0f);
  }
  m.b2 = 0.25f;
  return m;
}

// name -> blob.
inline std::vector<std::pair<std::string, std::vector<uint8_t>>> PoseModelSeedBlobs() {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> out;
  struct Seed {
    const char* name;
    PatternVariant v;
    int hidden;
    uint8_t mask;
  };
  const Seed seeds[] = {{"gray_pan_tilt_h2", PatternVariant::kGray, 2, 3},
                        {"depth_roll_h1", PatternVariant::kDepth, 1, 4},
                        {"graydepth_all_h1", PatternVariant::kGrayDepth, 1, 7}};
  uint64_t s = 1;
  for (const Seed& seed : seeds) {
    tools::PoseModelSpec spec;
    spec.variant = seed.v;
    spec.pattern.cell_rule = seed.hidden == 2 ? CellRule::kNearestCentre : CellRule::kMean;
    for (int a = 0; a < kPoseAngles; ++a) {
      if ((seed.mask & (1u << a)) == 0) continue;
      spec.networks[a] = TinyFloatMlp(PatternInputs(seed.v), seed.hidden, s++);
      spec.noise[a] = {10.0 + a, 16.0 + a, 15u + static_cast<uint32_t>(a)};
    }
    spec.provenance = std::string("fuzz seed ") + seed.name;
    std::vector<uint8_t> blob;
    std::string err;
    if (!tools::MakePoseModelBlob(spec, &blob, &err)) std::abort();
    out.emplace_back(seed.name, std::move(blob));
  }
  return out;
}

}  // namespace hpe::pose::test
