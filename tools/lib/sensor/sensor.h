// The camera: exposure, Bayer GRBG mosaic, shot and read noise, gamma, 8-bit
// quantisation, then bilinear demosaicing and the integer luma rule, giving
// what the stereo head delivers (colour and gray).
#pragma once

#include <cstdint>
#include <vector>

namespace hpe::synth {

struct SensorModel {
  float full_well = 9000;  // electrons at white
  float read_noise = 4;    // electrons (rms)
  float gamma = 1.0f / 2.2f;
  bool noise = true;
};

// GRBG: row 0 = G R G R ..., row 1 = B G B G ...; 0 = R, 1 = G, 2 = B.
inline int BayerChannel(int x, int y) { return (y & 1) ? ((x & 1) ? 1 : 2) : ((x & 1) ? 0 : 1); }

// Linear radiance (3 floats per pixel) x exposure -> 8-bit GRBG mosaic.
void CaptureBayer(const SensorModel& s, const float* rgb, int w, int h, float exposure, uint64_t noise_seed,
                  std::vector<uint8_t>* mosaic);
// Bilinear demosaic of a GRBG mosaic to RGB888.
void DemosaicBilinear(const uint8_t* mosaic, int w, int h, std::vector<uint8_t>* rgb);
// Y = (77 R + 150 G + 29 B + 128) >> 8, as tools/common/image_io.
void RgbToGray(const std::vector<uint8_t>& rgb, std::vector<uint8_t>* gray);

}  // namespace hpe::synth
