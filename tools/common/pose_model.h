// Host side of the pose model (engine/pose/pose_model.h): quantises float
// networks (tools/common/float_mlp.h) to the engine's int8 form, writes the
// model blob (BlobKind::kMlp, payload version 1) and describes one in words
// (`hpe blob info`).
//
// Quantisation, per hidden unit j (mlp.h has the integer forward pass):
//   scale_j = max(max_i |w1_ji| / 127, |b1_j| * 255 / 2^30), 1 if both are 0
//   w1q_ji  = round(w1_ji / scale_j)                     in [-127, 127]
//   b1q_j   = round(b1_j * 255 / scale_j + sum_i (w1_ji / scale_j - w1q_ji) * mean_i)
//             (the second term is bias correction: the rounding errors'
//             effect on a mean pattern mean_i, 0..255, is put back into the bias)
//   (m1_j, s1_j) = QuantizeMultiplier(4096 * scale_j / 255)
// and for the output unit:
//   scale2 = max(max_j |w2_j| / 32767, |b2| * 32768 / 2^30), 1 if both are 0
//   w2q_j  = round(w2_j / scale2), b2q = round(b2 * 32768 / scale2),
//   (m2, s2) = QuantizeMultiplier(4096 * scale2 / 32768).
// QuantizeMultiplier(r): r = m 2^(s - 31) with m in [2^30, 2^31) (TFLite's
// form); below 2^-32 the multiplier is denormalised at s = -31.
// Rounding is to nearest, ties away from zero (std::round). Everything is a
// pure function of its inputs: the same networks, noise and text give the
// same bytes on every machine that has IEEE doubles.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/pose/mlp.h"
#include "engine/pose/pattern.h"
#include "engine/pose/pose_model.h"
#include "tools/common/float_mlp.h"

namespace hpe::tools {

// The engine's network plus the storage its w1 points into. Use View() (the
// pointer is set there, so copies of this struct stay valid).
struct OwnedQuantisedMlp {
  pose::QuantisedMlp net;
  std::vector<int8_t> w1;
  pose::QuantisedMlp View() const {
    pose::QuantisedMlp v = net;
    v.w1 = w1.data();
    return v;
  }
};

// TFLite's multiplier form of a positive real r: r ~= m * 2^(shift - 31).
void QuantizeMultiplier(double r, int32_t* m, int32_t* shift);

// mean_pattern: per-input mean byte of the training patterns (size inputs),
// or empty for 127.5 everywhere. False with *error on a bad network
// (FloatMlp::Valid(), inputs > 1536, hidden > 128, non-finite values).
bool QuantiseMlp(const FloatMlp& f, const std::vector<double>& mean_pattern, OwnedQuantisedMlp* out,
                 std::string* error);

// The per-input mean of patterns (each of the same size).
std::vector<double> MeanPattern(const std::vector<std::vector<uint8_t>>& patterns);

struct PoseFilterNoise {
  double q_deg2_s3 = 0.0;  // process noise: spectral density of white angular acceleration
  double r_deg2 = 0.0;     // measurement variance
  uint32_t reset_after_frames = 0;
};

struct PoseModelSpec {
  pose::PatternVariant variant = pose::PatternVariant::kGrayDepth;
  pose::PatternParams pattern;                 // the builder parameters used in training
  std::optional<FloatMlp> networks[pose::kPoseAngles];  // pan, tilt, roll; at least one
  PoseFilterNoise noise[pose::kPoseAngles];
  std::string provenance;           // training command, dataset description, date (<= 2048 bytes, no NUL)
  std::vector<double> mean_pattern;  // see QuantiseMlp
  bool line_of_sight = false;        // pan and tilt trained relative to the line of sight (pose_model.h flag bit 1)
  pose::SampleRegion samples = pose::SampleRegion::kHeadMask;  // flag bit 2
  bool silhouette_cut = false;       // heads cut by the depth silhouette (flag bit 5)
  bool census_stereo = false;        // patterns from census disparities (flag bit 6)
};

// The whole blob (header + payload v1). False with *error on a bad spec
// (no network, inputs != PatternInputs(variant), bad pattern parameters,
// provenance too long or with a NUL, noise negative or not finite).
bool MakePoseModelBlob(const PoseModelSpec& spec, std::vector<uint8_t>* blob, std::string* error);

// Several lines of text about a model blob: variant, pattern parameters, each
// network's topology, angle mapping and filter noise, the provenance; or why
// the engine refuses it.
std::string DescribePoseModel(std::span<const uint8_t> blob);

}  // namespace hpe::tools
