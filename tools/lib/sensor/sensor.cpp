#include "tools/lib/sensor/sensor.h"

#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

namespace hpe::synth {
namespace {

constexpr int kLutSize = 16384;

// One table per gamma value (the model's gamma is a constant; a few at most).
const uint8_t* GammaLut(float gamma) {
  static std::mutex mu;
  static std::vector<std::pair<float, std::vector<uint8_t>>> tables;
  std::lock_guard<std::mutex> lock(mu);
  for (const auto& [g, t] : tables)
    if (g == gamma) return t.data();
  std::vector<uint8_t> lut(kLutSize);
  for (int i = 0; i < kLutSize; ++i)
    lut[i] = static_cast<uint8_t>(std::lround(255.0 * std::pow(i / double(kLutSize - 1), gamma)));
  tables.emplace_back(gamma, std::move(lut));
  return tables.back().second.data();
}

}  // namespace

void CaptureBayer(const SensorModel& s, const float* rgb, int w, int h, float exposure, uint64_t noise_seed,
                  std::vector<uint8_t>* mosaic) {
  const uint8_t* lut = GammaLut(s.gamma);
  mosaic->resize(static_cast<size_t>(w) * h);
  uint64_t st = noise_seed * 0x9E3779B97F4A7C15ull + 0xD1B54A32D192ED03ull;
  auto next = [&st]() {
    st ^= st << 13;
    st ^= st >> 7;
    st ^= st << 17;
    return st;
  };
  const float fw = s.full_well, rn2 = s.read_noise * s.read_noise;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      float e = rgb[3 * i + BayerChannel(x, y)] * exposure * fw;
      if (e < 0) e = 0;
      if (s.noise) {
        // Approximately Gaussian: sum of four uniforms (variance 1/3 -> scaled to 1).
        const uint64_t r = next();
        const float g = (static_cast<float>(r & 0xFFFF) + static_cast<float>((r >> 16) & 0xFFFF) +
                         static_cast<float>((r >> 32) & 0xFFFF) + static_cast<float>((r >> 48) & 0xFFFF)) *
                            (1.0f / 65535.0f) -
                        2.0f;
        e += std::sqrt(e + rn2) * g * 1.7320508f;
      }
      float v = e / fw * (kLutSize - 1) + 0.5f;
      if (v < 0) v = 0;
      if (v > kLutSize - 1) v = kLutSize - 1;
      (*mosaic)[i] = lut[static_cast<int>(v)];
    }
  }
}

void DemosaicBilinear(const uint8_t* m, int w, int h, std::vector<uint8_t>* rgb) {
  rgb->resize(static_cast<size_t>(w) * h * 3);
  auto at = [&](int x, int y) {
    x = x < 0 ? 1 : (x >= w ? w - 2 : x);  // mirror keeps the Bayer phase
    y = y < 0 ? 1 : (y >= h ? h - 2 : y);
    return static_cast<int>(m[static_cast<size_t>(y) * w + x]);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int own = BayerChannel(x, y);
      int out[3];
      out[own] = at(x, y);
      const int cross = at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1);
      const int diag = at(x - 1, y - 1) + at(x + 1, y - 1) + at(x - 1, y + 1) + at(x + 1, y + 1);
      const int horiz = at(x - 1, y) + at(x + 1, y), vert = at(x, y - 1) + at(x, y + 1);
      if (own == 1) {
        // Green site: R and B from the horizontal / vertical pairs.
        const int hch = BayerChannel(x + 1, y);  // channel of the horizontal neighbours
        out[hch] = (horiz + 1) >> 1;
        out[2 - hch] = (vert + 1) >> 1;
      } else {
        out[1] = (cross + 2) >> 2;
        out[2 - own] = (diag + 2) >> 2;
      }
      uint8_t* p = rgb->data() + (static_cast<size_t>(y) * w + x) * 3;
      p[0] = static_cast<uint8_t>(out[0]);
      p[1] = static_cast<uint8_t>(out[1]);
      p[2] = static_cast<uint8_t>(out[2]);
    }
  }
}

void RgbToGray(const std::vector<uint8_t>& rgb, std::vector<uint8_t>* gray) {
  const size_t n = rgb.size() / 3;
  gray->resize(n);
  for (size_t i = 0; i < n; ++i)
    (*gray)[i] = static_cast<uint8_t>((77 * rgb[3 * i] + 150 * rgb[3 * i + 1] + 29 * rgb[3 * i + 2] + 128) >> 8);
}

}  // namespace hpe::synth
