// Test helpers for engine/pose: synthetic heads (a textured ellipsoid turned by
// pan and tilt, seen by a pinhole camera) whose patterns look like the
// pipeline's, and float networks of a given shape.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/core/geometry.h"
#include "engine/core/prng.h"
#include "engine/pose/pattern.h"
#include "tools/common/float_mlp.h"

namespace hpe::pose::test {

inline double Uniform(Pcg32& rng) { return (rng.NextU32() >> 8) * (1.0 / 16777216.0); }
inline double Gauss(Pcg32& rng) {
  const double u1 = Uniform(rng) + 1e-12, u2 = Uniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// About n samples of the visible half of an ellipsoid head (semi-axes 80, 110,
// 95 mm) at distance z0, turned by pan (about y) and tilt (about x), with a
// face-like texture (dark eyes and mouth, lighter nose) fixed to the head,
// depth noise of noise_mm and a pinhole camera of focal length 500 px.
inline std::vector<HeadSample> MakeHead(double pan_deg, double tilt_deg, double z0, double noise_mm, int n,
                                        Pcg32& rng) {
  const double pan = pan_deg * 3.141592653589793 / 180.0, tilt = tilt_deg * 3.141592653589793 / 180.0;
  const double a = 80, b = 110, c = 95, f = 500, cx = 320, cy = 240;
  std::vector<HeadSample> out;
  for (int k = 0; k < 4 * n && static_cast<int>(out.size()) < n; ++k) {
    // A point on the ellipsoid, head frame: x right, y down, z toward the back; face at -z.
    const double th = std::acos(2 * Uniform(rng) - 1), ph = 6.283185307179586 * Uniform(rng);
    const double hx = a * std::sin(th) * std::cos(ph), hy = b * std::cos(th), hz = c * std::sin(th) * std::sin(ph);
    double nx = hx / (a * a), ny = hy / (b * b), nz = hz / (c * c);
    // Texture in head coordinates (front = hz < 0).
    double g = 150 + 40 * std::cos(hy / 30.0);
    if (hz < 0) {
      if (std::hypot(std::fabs(hx) - 30, hy + 20) < 14) g = 40;  // eyes
      if (std::hypot(hx / 2.0, hy - 45) < 12) g = 60;             // mouth
      if (std::fabs(hx) < 10 && hy > -10 && hy < 25) g = 210;     // nose
    }
    // Pan about y (positive = face turned toward +x), then tilt about x (positive = up, -y).
    double x1 = hx * std::cos(pan) - hz * std::sin(pan), z1 = hx * std::sin(pan) + hz * std::cos(pan);
    double nx1 = nx * std::cos(pan) - nz * std::sin(pan), nz1 = nx * std::sin(pan) + nz * std::cos(pan);
    const double y2 = hy * std::cos(tilt) + z1 * std::sin(tilt), z2 = -hy * std::sin(tilt) + z1 * std::cos(tilt);
    const double ny2 = ny * std::cos(tilt) + nz1 * std::sin(tilt), nz2 = -ny * std::sin(tilt) + nz1 * std::cos(tilt);
    const double X = x1, Y = y2, Z = z2 + z0;
    // Visible when the normal points toward the camera.
    if (nx1 * X + ny2 * Y + nz2 * Z >= 0) continue;
    const double zn = Z + noise_mm * Gauss(rng);
    HeadSample s;
    s.x_mm = static_cast<int32_t>(std::lround(X));
    s.y_mm = static_cast<int32_t>(std::lround(Y));
    s.z_mm = static_cast<int32_t>(std::lround(zn));
    s.u = static_cast<int16_t>(std::lround(cx + f * X / Z));
    s.v = static_cast<int16_t>(std::lround(cy + f * Y / Z));
    s.gray = static_cast<uint8_t>(std::clamp(g + 8 * Gauss(rng), 0.0, 255.0));
    out.push_back(s);
  }
  return out;
}

// Patterns of heads at random pan / tilt (also returned), built by the engine.
inline std::vector<std::vector<uint8_t>> MakePatterns(PatternVariant v, int count, uint64_t seed,
                                                      std::vector<double>* pans = nullptr) {
  Pcg32 rng(seed);
  PatternBuilder b;
  if (b.Init(PatternParams{}) != Status::kOk) return {};
  std::vector<std::vector<uint8_t>> out;
  while (static_cast<int>(out.size()) < count) {
    const double pan = -80 + 160 * Uniform(rng), tilt = -40 + 80 * Uniform(rng);
    const std::vector<HeadSample> head = MakeHead(pan, tilt, 1200 + 1500 * Uniform(rng), 6, 1800, rng);
    std::vector<uint8_t> p(static_cast<size_t>(PatternInputs(v)));
    if (b.Build(head, v, p) != Status::kOk) continue;
    out.push_back(p);
    if (pans) pans->push_back(pan);
  }
  return out;
}

// A float network with Gaussian weights: w1 ~ N(0, s1^2 / inputs), w2 ~
// N(0, s2^2 / hidden), biases N(0, 0.25) (and b1 centred on the mean pattern).
inline tools::FloatMlp RandomFloatMlp(int inputs, int hidden, double s1, double s2, uint64_t seed) {
  Pcg32 rng(seed);
  tools::FloatMlp m;
  m.inputs = inputs;
  m.hidden = hidden;
  m.w1.resize(static_cast<size_t>(inputs) * hidden);
  m.b1.resize(hidden);
  m.w2.resize(hidden);
  for (int j = 0; j < hidden; ++j) {
    double sum = 0;
    for (int i = 0; i < inputs; ++i) {
      const float w = static_cast<float>(s1 / std::sqrt(inputs) * Gauss(rng));
      m.w1[static_cast<size_t>(j) * inputs + i] = w;
      sum += w * 0.5;
    }
    m.b1[j] = static_cast<float>(-sum + 0.5 * Gauss(rng));
    m.w2[j] = static_cast<float>(s2 / std::sqrt(hidden) * Gauss(rng));
  }
  m.b2 = static_cast<float>(0.5 * Gauss(rng));
  return m;
}

// A network trained on (pattern, angle) pairs by mini-batch Adam on the
// squared error of the sigmoid output against DegreesToOutput(angle): a small
// stand-in for `hpe train`, so that the int8 network is compared with the
// float one on weights shaped by data rather than drawn at random.
inline tools::FloatMlp TrainFloatMlp(const std::vector<std::vector<uint8_t>>& patterns,
                                     const std::vector<double>& angles, int hidden, int epochs, uint64_t seed,
                                     double* rms_deg = nullptr) {
  const int n = static_cast<int>(patterns[0].size());
  tools::FloatMlp m = RandomFloatMlp(n, hidden, 1.0, 1.0, seed);
  for (float& b : m.b1) b = 0;
  const size_t nw = m.w1.size();
  std::vector<float> g1(nw), mo1(nw, 0), v1(nw, 0);
  std::vector<double> gb1(hidden), mb1(hidden, 0), vb1(hidden, 0), g2(hidden), mo2(hidden, 0), v2(hidden, 0);
  double gb2 = 0, mb2 = 0, vb2 = 0;
  const double lr = 2e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  std::vector<float> x(n);
  std::vector<double> h(hidden), dh(hidden);
  Pcg32 rng(seed + 99);
  std::vector<int> order(patterns.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  int step = 0;
  const int batch = 16;
  for (int e = 0; e < epochs; ++e) {
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.NextBelow(static_cast<uint32_t>(i))]);
    for (size_t start = 0; start < order.size(); start += batch) {
      std::fill(g1.begin(), g1.end(), 0.0f);
      std::fill(gb1.begin(), gb1.end(), 0.0);
      std::fill(g2.begin(), g2.end(), 0.0);
      gb2 = 0;
      const size_t end = std::min(order.size(), start + batch);
      for (size_t k = start; k < end; ++k) {
        const std::vector<uint8_t>& p = patterns[static_cast<size_t>(order[k])];
        for (int i = 0; i < n; ++i) x[i] = p[i] / 255.0f;
        double a2 = m.b2;
        for (int j = 0; j < hidden; ++j) {
          const float* w = m.w1.data() + static_cast<size_t>(j) * n;
          float a = 0;
          for (int i = 0; i < n; ++i) a += w[i] * x[i];
          h[j] = tools::Sigmoid(a + m.b1[j]);
          a2 += m.w2[j] * h[j];
        }
        const double y = tools::Sigmoid(a2);
        const double dy = (y - tools::DegreesToOutput(angles[static_cast<size_t>(order[k])])) * y * (1 - y);
        gb2 += dy;
        for (int j = 0; j < hidden; ++j) {
          g2[j] += dy * h[j];
          dh[j] = dy * m.w2[j] * h[j] * (1 - h[j]);
          gb1[j] += dh[j];
          float* g = g1.data() + static_cast<size_t>(j) * n;
          const float d = static_cast<float>(dh[j]);
          for (int i = 0; i < n; ++i) g[i] += d * x[i];
        }
      }
      ++step;
      const double c1 = 1 - std::pow(beta1, step), c2 = 1 - std::pow(beta2, step);
      auto adam = [&](double g, double& mo, double& v) {
        mo = beta1 * mo + (1 - beta1) * g;
        v = beta2 * v + (1 - beta2) * g * g;
        return lr * (mo / c1) / (std::sqrt(v / c2) + eps);
      };
      for (size_t i = 0; i < nw; ++i) {
        const float g = g1[i];
        mo1[i] = static_cast<float>(beta1) * mo1[i] + static_cast<float>(1 - beta1) * g;
        v1[i] = static_cast<float>(beta2) * v1[i] + static_cast<float>(1 - beta2) * g * g;
        m.w1[i] -= static_cast<float>(lr * (mo1[i] / c1) / (std::sqrt(v1[i] / c2) + eps));
      }
      for (int j = 0; j < hidden; ++j) {
        m.b1[j] -= static_cast<float>(adam(gb1[j], mb1[j], vb1[j]));
        m.w2[j] -= static_cast<float>(adam(g2[j], mo2[j], v2[j]));
      }
      m.b2 -= static_cast<float>(adam(gb2, mb2, vb2));
    }
  }
  if (rms_deg) {
    double s = 0;
    for (size_t k = 0; k < patterns.size(); ++k) {
      const double d = tools::OutputToDegrees(tools::FloatMlpOutput(m, patterns[k].data())) - angles[k];
      s += d * d;
    }
    *rms_deg = std::sqrt(s / static_cast<double>(patterns.size()));
  }
  return m;
}

}  // namespace hpe::pose::test
