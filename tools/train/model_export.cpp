#include "tools/train/model_export.h"

#include <cmath>

namespace hpe::train {

double FitMeasurementVariance(const std::vector<double>& residuals) {
  double s = 0;
  for (double e : residuals) s += e * e;
  return residuals.empty() ? 0.0 : s / static_cast<double>(residuals.size());
}

double FitProcessNoise(const std::vector<TruthFrame>& motion, int angle) {
  double sum = 0;
  int64_t n = 0;
  for (size_t i = 2; i < motion.size(); ++i) {
    if (motion[i].sequence_start || motion[i - 1].sequence_start) continue;
    const double dt1 = static_cast<double>(motion[i - 1].time_us - motion[i - 2].time_us) * 1e-6;
    const double dt2 = static_cast<double>(motion[i].time_us - motion[i - 1].time_us) * 1e-6;
    if (dt1 <= 0 || dt2 <= 0) continue;
    // Second difference of a piecewise-linear interpolation: slope change.
    const double a0 = motion[i - 2].angle_deg[angle], a1 = motion[i - 1].angle_deg[angle], a2 = motion[i].angle_deg[angle];
    const double d2 = (a2 - a1) / dt2 - (a1 - a0) / dt1;  // deg/s
    // Var(d2) = q (dt1 + dt2) / 3 for white acceleration density q.
    sum += d2 * d2 / ((dt1 + dt2) / 3.0);
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

bool ExportModel(const ExportInput& in, ExportOutput* out, std::string* error) {
  for (int a = 0; a < kNumAngles; ++a) {
    if (!in.has[a]) continue;
    out->r_deg2[a] = FitMeasurementVariance(in.residuals[a]);
    out->q_deg2_s3[a] = FitProcessNoise(in.motion, a);
  }
  *error = "the int8 exporter (tools/common/pose_model.h, branch pose) is not merged yet";
  return false;
}

bool RunInt8(const std::vector<uint8_t>&, const std::vector<const uint8_t*>&, std::vector<std::vector<double>>*,
             std::string* error) {
  *error = "the engine's PoseModel (branch pose) is not merged yet";
  return false;
}

}  // namespace hpe::train
