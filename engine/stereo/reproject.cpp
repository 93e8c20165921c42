#include "engine/stereo/reproject.h"

#include "engine/core/rounding.h"

namespace hpe::stereo {

Status DepthTable::Init(const ReprojectParams& p) {
  initialised_ = false;
  if (p.focal_px < 1 || p.focal_px > 20000 || p.baseline_mm < 1 || p.baseline_mm > 2000 ||
      p.cx16 < 0 || p.cx16 > 16 * 4096 || p.cy16 < 0 || p.cy16 > 16 * 4096) {
    return Status::kInvalidArgument;
  }
  p_ = p;
  const int64_t num = int64_t{16} * p.focal_px * p.baseline_mm;  // <= 6.4e8
  z_mm_[0] = 0;
  for (int32_t d = 1; d <= kMaxD16; ++d) z_mm_[d] = SaturateCast<int32_t>(RoundedDiv(num, d));
  initialised_ = true;
  return Status::kOk;
}

bool DepthTable::Reproject(int32_t x, int32_t y, int16_t d16, Point3Mm* out) const {
  if (!initialised_) return false;
  const int32_t z = DepthMm(d16);
  if (z <= 0) return false;
  const int64_t den = int64_t{16} * p_.focal_px;
  out->z = z;
  out->x = SaturateCast<int32_t>(RoundedDiv((int64_t{16} * x - p_.cx16) * z, den));
  out->y = SaturateCast<int32_t>(RoundedDiv((int64_t{16} * y - p_.cy16) * z, den));
  return true;
}

}  // namespace hpe::stereo
