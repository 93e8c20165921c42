// Eigen float forward pass for pose_bench (pose_bench_eigen.h).
#include "tests/bench/pose_bench_eigen.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace hpe::bench {

struct EigenNet {
  Eigen::MatrixXf w1;  // hidden x inputs (column-major, Eigen's default)
  Eigen::VectorXf b1, w2, h;
  float b2 = 0;
};

EigenNet* MakeEigenNet(int inputs, int hidden, const std::vector<float>& w1, const std::vector<float>& b1,
                       const std::vector<float>& w2, float b2) {
  EigenNet* n = new EigenNet;
  n->w1 = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(w1.data(), hidden,
                                                                                                 inputs);
  n->b1 = Eigen::Map<const Eigen::VectorXf>(b1.data(), hidden);
  n->w2 = Eigen::Map<const Eigen::VectorXf>(w2.data(), hidden);
  n->h.resize(hidden);
  n->b2 = b2;
  return n;
}

void FreeEigenNet(EigenNet* net) { delete net; }

double TimeEigenForward(EigenNet* net, const std::vector<std::vector<float>>& inputs, int iterations, int repeats,
                        double* sink) {
  std::vector<Eigen::VectorXf> xs;
  for (const auto& v : inputs) xs.emplace_back(Eigen::Map<const Eigen::VectorXf>(v.data(), static_cast<int>(v.size())));
  double best = 1e30, acc = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int it = 0; it < iterations; ++it) {
      const Eigen::VectorXf& x = xs[static_cast<size_t>(it) % xs.size()];
      net->h.noalias() = net->w1 * x;
      net->h = ((-(net->h + net->b1)).array().exp() + 1.0f).inverse().matrix();
      const float y = 1.0f / (1.0f + std::exp(-(net->w2.dot(net->h) + net->b2)));
      acc += y;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / iterations;
    best = std::min(best, s);
  }
  *sink += acc;
  return best;
}

}  // namespace hpe::bench
