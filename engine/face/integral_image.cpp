#include "engine/face/integral_image.h"

namespace hpe::face {

namespace kernels {
namespace scalar {
void IntegralRow(const uint8_t* src, int32_t w, const uint32_t* above_sum, const uint64_t* above_sq, uint32_t* row_sum,
                 uint64_t* row_sq) {
  uint32_t rs = 0;
  uint64_t rq = 0;
  for (int32_t x = 0; x < w; ++x) {
    const uint32_t v = src[x];
    rs += v;
    rq += v * v;
    row_sum[x + 1] = above_sum[x + 1] + rs;
    row_sq[x + 1] = above_sq[x + 1] + rq;
  }
}
}  // namespace scalar

#if !(defined(__ARM_NEON) && !defined(__SSE2__))
IntegralRowFn SimdIntegralRow() { return scalar::IntegralRow; }
#endif
}  // namespace kernels

Status ComputeIntegral(ConstGrayView img, IntegralImage* out) {
  if (out == nullptr || !img.IsValid()) return Status::kInvalidArgument;
  if (img.width() > kMaxImageWidth || img.height() > kMaxImageHeight) return Status::kCapacityExceeded;
  const int32_t w = img.width();
  const int32_t h = img.height();
  const kernels::IntegralRowFn row_fn = kernels::SimdIntegralRow();
  for (int32_t x = 0; x <= w; ++x) {
    out->sum[x] = 0;
    out->sqsum[x] = 0;
  }
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* src = img.Row(y);
    const size_t above = static_cast<size_t>(y) * kIntegralStride;
    const size_t row = above + kIntegralStride;
    out->sum[row] = 0;
    out->sqsum[row] = 0;
    row_fn(src, w, out->sum + above, out->sqsum + above, out->sum + row, out->sqsum + row);
  }
  out->width = w;
  out->height = h;
  return Status::kOk;
}

}  // namespace hpe::face
