// The Eigen float peer of pose_bench: one forward pass of a float network of
// the same shape (MatrixXf * VectorXf + sigmoid, single thread), built with
// the build's flags (SSE2 on x86-64, NEON on the boards). Its own file, so
// that Eigen's headers stay out of the engine-facing code.
#pragma once

#include <vector>

namespace hpe::bench {

// Mean seconds per forward pass over `inputs` (each a float pattern in 0..1),
// best of `repeats` runs of `iterations` passes; *sink receives the outputs'
// sum (so the work is not optimised away).
struct EigenNet;
EigenNet* MakeEigenNet(int inputs, int hidden, const std::vector<float>& w1_row_major, const std::vector<float>& b1,
                       const std::vector<float>& w2, float b2);
double TimeEigenForward(EigenNet* net, const std::vector<std::vector<float>>& inputs, int iterations, int repeats,
                        double* sink);
void FreeEigenNet(EigenNet* net);

}  // namespace hpe::bench
