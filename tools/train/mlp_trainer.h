// Float training of one network per angle (thesis 2.5), Eigen, single thread.
// Exactly the contract of tools/common/float_mlp.h: x_i = byte / 255, hidden
// sigmoid, output sigmoid, target t = (angle + 90) / 180 (clamped to 0..1);
// the loss is the mean of (y - t)^2 / 2.
//
// Methods:
//   backprop  error back-propagation, stochastic gradient descent with momentum
//             on mini-batches (--batch 1 is the thesis' online learning)
//   rprop     iRprop- on the full batch (Igel and Huesken 2000)
//   adam      Adam on shuffled mini-batches (Kingma and Ba 2015)
// Every epoch the cross-evaluation error is measured; the weights of the best
// cross-evaluation epoch are kept and training stops after `patience` epochs
// without a better one (appendix A.5's early stopping).
//
// Deterministic: weights start uniform in +-sqrt(3 / fan_in) from the
// engine's PCG32 (own uniform mapping), mini-batches are shuffled by it, and
// Eigen runs single-threaded with a fixed evaluation order: the same inputs
// and seed give the same weights bit for bit on one build.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tools/common/float_mlp.h"

namespace hpe::train {

enum class TrainMethod { kBackprop, kRprop, kAdam };
const char* TrainMethodName(TrainMethod m);
bool ParseTrainMethod(const std::string& s, TrainMethod* m);

struct TrainOptions {
  int hidden = 70;          // 1..128
  int max_epochs = 200;
  int patience = 25;        // epochs without a better cross-evaluation error
  TrainMethod method = TrainMethod::kAdam;
  uint64_t seed = 1;
  int batch = 32;           // backprop and adam
  double learning_rate = 0; // 0: the method's default (backprop 0.05, adam 0.001, rprop initial step 0.01)
  double momentum = 0.9;    // backprop
  double weight_decay = 0;  // L2: adds weight_decay * w to the gradient of every weight (not the biases)
  double input_dropout = 0;   // [0, 0.9) adam and backprop: share of inputs set to 0 per pattern and step
  double hidden_dropout = 0;  // [0, 0.9) adam and backprop: share of hidden units silenced per pattern and step
  // [0, 1) Polyak averaging: after every step the averaged weights move
  // toward the weights by (1 - weight_average); the curve, early stopping and
  // the result use the averaged weights. 0 = off.
  double weight_average = 0;
  // > 0: the Huber loss (quadratic within this many degrees of the target,
  // linear beyond: the big errors of near profiles pull less) instead of
  // (y - t)^2 / 2; the curve and early stopping use the same loss. 0 = off.
  double huber_deg = 0;
};

struct EpochError {
  int epoch = 0;            // 1-based; epoch 0 = before training
  double train_mse = 0, cross_mse = 0;          // loss on the 0..1 output (TrainOptions::huber_deg's when set)
  double train_mae_deg = 0, cross_mae_deg = 0;  // mean |angle error|, degrees
};

struct TrainResult {
  tools::FloatMlp net;      // the best cross-evaluation weights
  int best_epoch = 0;
  double best_cross_mae_deg = 0;
  std::vector<EpochError> curve;
};

// Eigen chooses its matrix-product blocking (hence the order of float sums)
// from the CPU's cache sizes; this fixes them (32 KiB, 256 KiB, 2 MiB) so that
// the weights do not depend on the machine's caches. Call once, before any
// thread trains.
void FixEigenBlocking();

// Columns of `x` are patterns (x_i = byte / 255). The matrices are shared,
// read only, between the threads that train the angles.
Eigen::MatrixXf PatternMatrix(const uint8_t* bytes, int inputs, const std::vector<size_t>& rows);

// on_epoch (may be empty) is called after every epoch, from the calling thread.
TrainResult TrainMlp(const Eigen::MatrixXf& train_x, const std::vector<double>& train_deg,
                     const Eigen::MatrixXf& cross_x, const std::vector<double>& cross_deg, const TrainOptions& options,
                     const std::function<void(const EpochError&)>& on_epoch);

// The trainer's loss (mean (y - t)^2 / 2 over the columns of x, targets t in
// 0..1; with huber > 0 the Huber loss of that width on the output, as
// TrainOptions::huber_deg / 180) and its gradient by every parameter,
// returned in `net`'s shape. With `keep` (hidden x columns, each 0 or
// 1 / (1 - p)) the hidden activations are multiplied by it, as hidden dropout
// does in training. For the tests' finite-difference check.
double LossAndGradient(const tools::FloatMlp& net, const Eigen::MatrixXf& x, const Eigen::RowVectorXf& t,
                       const Eigen::MatrixXf* keep, tools::FloatMlp* gradient, double huber = 0);

// Output angles (degrees) of `net` for every column, in float through Eigen
// (the trainer's own forward pass).
std::vector<double> PredictDegrees(const tools::FloatMlp& net, const Eigen::MatrixXf& x);

}  // namespace hpe::train
