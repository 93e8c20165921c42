// From the trained float networks to the board's model blob, and back through
// the engine's own int8 inference (so that `hpe train` reports what the board
// will compute).
//   ExportModel: Kalman noise per angle with tools/common/kalman_fit.h (r: the
//                sample variance of the float network's cross-evaluation
//                residuals; q: the ground-truth motion of the training
//                persons' sequences), clamped to what engine/filter accepts,
//                then the int8 blob (tools/common/pose_model.h: quantisation
//                with the training patterns' mean for bias correction) with
//                the provenance text.
//   RunInt8:     parses the blob with the engine (pose::PoseModel) and runs
//                every network on every pattern (pose::PoseEstimator, the
//                CPU's fastest kernels, bit-identical to the scalar ones).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/pose/pattern.h"
#include "engine/pose/pose_model.h"
#include "tools/common/float_mlp.h"
#include "tools/common/kalman_fit.h"
#include "tools/train/pattern_set.h"

namespace hpe::train {

// Frames without a measurement after which the board's filter restarts (one
// second at the datasets' 15 frames per second).
inline constexpr uint32_t kResetAfterFrames = 15;

struct ExportInput {
  pose::PatternVariant variant = pose::PatternVariant::kGrayDepth;
  pose::PatternParams pattern_params;
  tools::FloatMlp nets[kNumAngles];
  bool has[kNumAngles] = {false, false, false};
  std::vector<double> residuals[kNumAngles];  // network minus truth, degrees (cross-evaluation set)
  std::vector<std::vector<tools::TimedAngle>> motion[kNumAngles];  // ground-truth sequences per angle
  std::vector<double> mean_pattern;           // per-input mean byte of the training patterns
  std::string provenance;                     // command line, datasets, date
  bool line_of_sight = false;                 // the labels were relative to the line of sight (ToLineOfSight)
  pose::SampleRegion samples = pose::SampleRegion::kHeadMask;  // the pixels the patterns were built from
  bool silhouette_cut = false;                // the heads were cut by the depth silhouette (blob flag bit 5)
  bool census_stereo = false;                 // the patterns came from census disparities (blob flag bit 6)
};

struct ExportOutput {
  std::vector<uint8_t> blob;
  double r_deg2[kNumAngles] = {0, 0, 0};      // measurement variance, as stored (Q24.8)
  double q_deg2_s3[kNumAngles] = {0, 0, 0};   // process noise, as stored (Q24.8)
  double bias_deg[kNumAngles] = {0, 0, 0};    // mean residual (not in the blob)
};

bool ExportModel(const ExportInput& in, ExportOutput* out, std::string* error);

// angles_deg[a] has one value per pattern for every angle the blob has a
// network for (empty otherwise).
bool RunInt8(const std::vector<uint8_t>& blob, const std::vector<const uint8_t*>& patterns,
             std::vector<std::vector<double>>* angles_deg, std::string* error);

}  // namespace hpe::train
