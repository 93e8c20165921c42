// Disparity (1/16 px) -> depth in millimetres through a per-disparity table
// built once in Init() (thesis eq. 2.2: Z = f * B / d), and -> 3D point.
// The table holds exactly DepthMm(geometry, d) (engine/core/geometry.h), so
// a lookup and the division agree bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/core/geometry.h"
#include "engine/core/status.h"
#include "engine/stereo/stereo_matcher.h"

namespace hpe::stereo {

struct Point3Mm {
  int32_t x = 0, y = 0, z = 0;  // millimetres
};

class DepthTable {
 public:
  // Largest disparity the table covers, in 1/16 px.
  static constexpr int32_t kMaxD16 = (kMinDisparityHighest + kMaxDisparities) * kDisparityOne;
  static constexpr size_t kBytes = sizeof(int32_t) * (kMaxD16 + 1);

  Status Init(const CameraGeometry& g);
  const CameraGeometry& geometry() const { return g_; }
  // Z in mm for d16 (1/16 px); 0 for an invalid, non-positive or too large d16.
  int32_t DepthMm(int16_t d16) const {
    return (d16 <= 0 || d16 > kMaxD16) ? 0 : z_mm_[d16];
  }
  // False (and *out untouched) when the disparity gives no depth.
  bool Reproject(int32_t x, int32_t y, int16_t d16, Point3Mm* out) const;

 private:
  CameraGeometry g_{};
  bool initialised_ = false;
  int32_t z_mm_[kMaxD16 + 1] = {};
};

}  // namespace hpe::stereo
