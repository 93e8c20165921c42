// Disparity (1/16 px) -> 3D point in millimetres (thesis eq. 2.2: Z = f * B / d)
// through a per-disparity table built once in Init().
//
// Camera frame: x right, y down, z forward, origin at the left camera's centre
// of projection. Inputs are integers chosen on the host: focal length f in
// pixels, baseline B in millimetres, principal point (cx, cy) in 1/16 px.
//   Z = round(16 * f * B / d16)
//   X = round((16 * x - cx16) * Z / (16 * f)),  Y likewise with y and cy16.
// Rounding: the engine's rule (ties away from zero, core/rounding.h).
#pragma once

#include <cstdint>

#include "engine/core/status.h"
#include "engine/stereo/stereo_matcher.h"

namespace hpe::stereo {

struct Point3Mm {
  int32_t x = 0, y = 0, z = 0;  // millimetres
};

struct ReprojectParams {
  int32_t focal_px = 0;     // [1, 20000]
  int32_t baseline_mm = 0;  // [1, 2000]
  int32_t cx16 = 0;         // [0, 16 * 4096]
  int32_t cy16 = 0;         // [0, 16 * 4096]
};

class DepthTable {
 public:
  // Largest disparity the table covers, in 1/16 px.
  static constexpr int32_t kMaxD16 = (kMinDisparityHighest + kMaxDisparities) * kDisparityOne;
  static constexpr size_t kBytes = sizeof(int32_t) * (kMaxD16 + 1);

  Status Init(const ReprojectParams& p);
  // Z in mm for d16 (1/16 px); 0 for an invalid, non-positive or too large d16.
  int32_t DepthMm(int16_t d16) const {
    return (d16 <= 0 || d16 > kMaxD16) ? 0 : z_mm_[d16];
  }
  // False (and *out untouched) when the disparity gives no depth.
  bool Reproject(int32_t x, int32_t y, int16_t d16, Point3Mm* out) const;

 private:
  ReprojectParams p_{};
  bool initialised_ = false;
  int32_t z_mm_[kMaxD16 + 1] = {};
};

}  // namespace hpe::stereo
