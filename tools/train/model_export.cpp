#include "tools/train/model_export.h"

#include <memory>

#include "engine/pose/pose_model.h"
#include "tools/common/pose_model.h"

namespace hpe::train {

bool ExportModel(const ExportInput& in, ExportOutput* out, std::string* error) {
  tools::PoseModelSpec spec;
  spec.variant = in.variant;
  spec.pattern = in.pattern_params;
  spec.provenance = in.provenance;
  spec.mean_pattern = in.mean_pattern;
  spec.line_of_sight = in.line_of_sight;
  spec.samples = in.samples;
  spec.silhouette_cut = in.silhouette_cut;
  spec.census_stereo = in.census_stereo;
  // frames.csv writes angles with three decimals: that rounding is noise on the truth.
  tools::ProcessFitOptions po;
  po.truth_noise_var_deg2 = 0.001 * 0.001 / 12.0;
  for (int a = 0; a < kNumAngles; ++a) {
    if (!in.has[a]) continue;
    spec.networks[a] = in.nets[a];
    const tools::MeasurementNoise r = tools::EstimateMeasurementNoise(in.residuals[a], tools::VarianceMethod::kDifferenced);
    const tools::ProcessNoise q = tools::EstimateProcessNoise(in.motion[a], po);
    const filter::KalmanParams k = tools::ToKalmanParams(q.q_deg2_s3, r.variance_deg2, kResetAfterFrames);
    spec.noise[a].q_deg2_s3 = k.q_q8 / 256.0;
    spec.noise[a].r_deg2 = k.r_q8 / 256.0;
    spec.noise[a].reset_after_frames = k.reset_after_frames;
    out->q_deg2_s3[a] = spec.noise[a].q_deg2_s3;
    out->r_deg2[a] = spec.noise[a].r_deg2;
    out->bias_deg[a] = r.bias_deg;
  }
  return tools::MakePoseModelBlob(spec, &out->blob, error);
}

bool RunInt8(const std::vector<uint8_t>& blob, const std::vector<const uint8_t*>& patterns,
             std::vector<std::vector<double>>* angles_deg, std::string* error) {
  auto model = std::make_unique<pose::PoseModel>();
  Status st = model->Parse(blob);
  if (st != Status::kOk) {
    *error = std::string("PoseModel::Parse: ") + StatusName(st);
    return false;
  }
  auto est = std::make_unique<pose::PoseEstimator>();
  st = est->Init(model.get());
  if (st != Status::kOk) {
    *error = std::string("PoseEstimator::Init: ") + StatusName(st);
    return false;
  }
  angles_deg->assign(kNumAngles, {});
  const size_t n = static_cast<size_t>(model->inputs());
  for (const uint8_t* p : patterns) {
    pose::PoseEstimate e;
    st = est->EstimateFromPattern(std::span<const uint8_t>(p, n), &e);
    if (st != Status::kOk) {
      *error = std::string("PoseEstimator: ") + StatusName(st);
      return false;
    }
    for (int a = 0; a < kNumAngles; ++a) {
      if (e.has[a]) (*angles_deg)[static_cast<size_t>(a)].push_back(e.angle[a].raw() / 256.0);
    }
  }
  return true;
}

}  // namespace hpe::train
