// From the trained float networks to the board's model blob, and back through
// the engine's own int8 inference (so that `hpe train` reports what the board
// will compute).
//   ExportModel: Kalman noise per angle (r from the cross-evaluation residuals,
//                q from the ground-truth motion of the training sequences),
//                then the int8 blob (engine/pose's host exporter,
//                tools/common/pose_model.h) with the provenance text.
//   RunInt8:     parses the blob with the engine (PoseModel) and runs each
//                network on each pattern (PoseEstimator), in degrees.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/pose/pattern.h"
#include "tools/common/float_mlp.h"
#include "tools/train/extract.h"
#include "tools/train/pattern_set.h"

namespace hpe::train {

struct ExportInput {
  pose::PatternVariant variant = pose::PatternVariant::kGrayDepth;
  pose::PatternParams pattern_params;
  tools::FloatMlp nets[kNumAngles];
  bool has[kNumAngles] = {false, false, false};
  std::vector<double> residuals[kNumAngles];  // network minus truth, degrees (cross-evaluation set)
  std::vector<TruthFrame> motion;             // ground-truth sequences (sequence_start marks each start)
  std::string provenance;                     // command line, datasets, date
};

struct ExportOutput {
  std::vector<uint8_t> blob;
  double r_deg2[kNumAngles] = {0, 0, 0};      // measurement variance
  double q_deg2_s3[kNumAngles] = {0, 0, 0};   // process noise (white angular acceleration)
};

bool ExportModel(const ExportInput& in, ExportOutput* out, std::string* error);

// angles_deg[a] has one value per pattern for every angle the blob has a
// network for (empty otherwise).
bool RunInt8(const std::vector<uint8_t>& blob, const std::vector<const uint8_t*>& patterns,
             std::vector<std::vector<double>>* angles_deg, std::string* error);

// The noise fits (also used by the tests): r = mean square of the residuals;
// q from the ground truth's slope changes over consecutive frames of one
// sequence: for white acceleration of density q (deg^2/s^3), the change of the
// mean angular velocity between steps dt1 and dt2 has variance
// q (dt1 + dt2) / 3 (so the second difference over equal steps dt has
// variance (2/3) q dt^3).
double FitMeasurementVariance(const std::vector<double>& residuals);
double FitProcessNoise(const std::vector<TruthFrame>& motion, int angle);

}  // namespace hpe::train
