// The float network the host trains (`hpe train`, Eigen) and exports to the
// board's int8 form (engine/pose). Plain vectors, so that neither side needs
// the other's types; this is also the independent oracle the int8 engine is
// tested against.
//
// Topology (thesis 2.5): inputs -> hidden (sigmoid) -> 1 output (sigmoid).
//   x_i = pattern byte / 255                        (0..1)
//   h_j = sigmoid(b1_j + sum_i w1[j * inputs + i] x_i)
//   y   = sigmoid(b2 + sum_j w2_j h_j)              (0..1)
//   angle_deg = -90 + 180 y                          (kAngleMinDeg + kAngleSpanDeg y)
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace hpe::tools {

inline constexpr double kAngleMinDeg = -90.0;
inline constexpr double kAngleSpanDeg = 180.0;

struct FloatMlp {
  int inputs = 0;            // 768 or 1536
  int hidden = 0;            // 1..128
  std::vector<float> w1;     // hidden x inputs, row-major (row j = hidden unit j)
  std::vector<float> b1;     // hidden
  std::vector<float> w2;     // hidden
  float b2 = 0.0f;

  bool Valid() const {
    return inputs > 0 && hidden > 0 && w1.size() == static_cast<size_t>(inputs) * static_cast<size_t>(hidden) &&
           b1.size() == static_cast<size_t>(hidden) && w2.size() == static_cast<size_t>(hidden);
  }
};

inline double Sigmoid(double a) { return 1.0 / (1.0 + std::exp(-a)); }

// y in 0..1 for one pattern of `inputs` bytes, in double (the oracle).
inline double FloatMlpOutput(const FloatMlp& net, const uint8_t* pattern) {
  double y = net.b2;
  for (int j = 0; j < net.hidden; ++j) {
    double a = net.b1[static_cast<size_t>(j)];
    const float* w = net.w1.data() + static_cast<size_t>(j) * static_cast<size_t>(net.inputs);
    for (int i = 0; i < net.inputs; ++i) a += static_cast<double>(w[i]) * (pattern[i] / 255.0);
    y += net.w2[static_cast<size_t>(j)] * Sigmoid(a);
  }
  return Sigmoid(y);
}

inline double OutputToDegrees(double y) { return kAngleMinDeg + kAngleSpanDeg * y; }
inline double DegreesToOutput(double deg) { return (deg - kAngleMinDeg) / kAngleSpanDeg; }

}  // namespace hpe::tools
