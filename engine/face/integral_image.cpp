#include "engine/face/integral_image.h"

namespace hpe::face {

Status ComputeIntegral(ConstGrayView img, IntegralImage* out) {
  if (out == nullptr || !img.IsValid()) return Status::kInvalidArgument;
  if (img.width() > kMaxImageWidth || img.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  const int32_t w = img.width();
  const int32_t h = img.height();
  for (int32_t x = 0; x <= w; ++x) {
    out->sum[x] = 0;
    out->sqsum[x] = 0;
  }
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* src = img.Row(y);
    const size_t above = static_cast<size_t>(y) * kIntegralStride;
    const size_t row = above + kIntegralStride;
    uint32_t rs = 0;
    uint64_t rq = 0;
    out->sum[row] = 0;
    out->sqsum[row] = 0;
    for (int32_t x = 0; x < w; ++x) {
      const uint32_t v = src[x];
      rs += v;
      rq += v * v;
      out->sum[row + x + 1] = out->sum[above + x + 1] + rs;
      out->sqsum[row + x + 1] = out->sqsum[above + x + 1] + rq;
    }
  }
  out->width = w;
  out->height = h;
  return Status::kOk;
}

}  // namespace hpe::face
