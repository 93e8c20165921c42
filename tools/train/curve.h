// The training curve: train and cross-evaluation error per epoch, per angle,
// as CSV (angle,epoch,train_mse,cross_mse,train_mae_deg,cross_mae_deg) and as
// a PNG (cairo): one panel per angle, mean |error| in degrees over epochs,
// the kept (best cross-evaluation) epoch marked.
#pragma once

#include <string>
#include <vector>

#include "tools/train/mlp_trainer.h"

namespace hpe::train {

struct CurveSeries {
  std::string angle;  // "pan", ...
  std::vector<EpochError> epochs;
  int best_epoch = 0;
};

std::string CurveCsv(const std::vector<CurveSeries>& series);
// PNG bytes; empty on a cairo failure.
std::vector<uint8_t> CurvePng(const std::vector<CurveSeries>& series, const std::string& title);

}  // namespace hpe::train
