#include "engine/stereo/reproject.h"

namespace hpe::stereo {

Status DepthTable::Init(const CameraGeometry& g) {
  initialised_ = false;
  HPE_RETURN_IF_ERROR(g.Validate());
  g_ = g;
  z_mm_[0] = 0;
  for (int32_t d = 1; d <= kMaxD16; ++d) z_mm_[d] = ::hpe::DepthMm(g, d);
  initialised_ = true;
  return Status::kOk;
}

bool DepthTable::Reproject(int32_t x, int32_t y, int16_t d16, Point3Mm* out) const {
  if (!initialised_) return false;
  const int32_t z = DepthMm(d16);
  if (z <= 0) return false;
  out->z = z;
  out->x = CameraMm(g_, 16 * x, g_.cx_q4, z);
  out->y = CameraMm(g_, 16 * y, g_.cy_q4, z);
  return true;
}

}  // namespace hpe::stereo
