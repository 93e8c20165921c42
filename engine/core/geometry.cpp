#include "engine/core/geometry.h"

#include "engine/core/rounding.h"

namespace hpe {

Status CameraGeometry::Validate() const {
  if (focal_q4 < 16 * 100 || focal_q4 > 16 * 4000) return Status::kInvalidArgument;
  if (baseline_um < 10'000 || baseline_um > 1'000'000) return Status::kInvalidArgument;
  if (cx_q4 < 0 || cy_q4 < 0 || cx_q4 > 16 * kMaxImageWidth || cy_q4 > 16 * kMaxImageHeight) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

int32_t DepthMm(const CameraGeometry& g, int32_t disparity_q4) {
  if (disparity_q4 <= 0) return 0;
  // f_q4 / d_q4 is f / d; baseline_um / 1000 is mm.
  return SaturateCast<int32_t>(
      RoundedDiv(static_cast<int64_t>(g.focal_q4) * g.baseline_um, static_cast<int64_t>(disparity_q4) * 1000));
}

int32_t DisparityQ4(const CameraGeometry& g, int32_t z_mm) {
  return SaturateCast<int32_t>(static_cast<int64_t>(g.focal_q4) * g.baseline_um / (static_cast<int64_t>(z_mm) * 1000));
}

int32_t SizeMm(const CameraGeometry& g, int32_t pixels, int32_t z_mm) {
  return SaturateCast<int32_t>(RoundedDiv(static_cast<int64_t>(pixels) * z_mm * 16, g.focal_q4));
}

int32_t PixelsOfMm(const CameraGeometry& g, int32_t mm, int32_t z_mm) {
  if (z_mm <= 0) return 0;
  return SaturateCast<int32_t>(RoundedDiv(static_cast<int64_t>(mm) * g.focal_q4, static_cast<int64_t>(z_mm) * 16));
}

int32_t CameraMm(const CameraGeometry& g, int32_t coord_q4, int32_t principal_q4, int32_t z_mm) {
  return SaturateCast<int32_t>(RoundedDiv(static_cast<int64_t>(coord_q4 - principal_q4) * z_mm, g.focal_q4));
}

}  // namespace hpe
