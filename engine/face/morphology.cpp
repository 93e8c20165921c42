#include "engine/face/morphology.h"

#include "engine/face/pixel_kernels.h"

namespace hpe::face {
namespace {

bool Compatible(ConstGrayView a, ConstGrayView b) { return a.IsValid() && b.IsValid() && SameSize(a, b); }

// One separable 3x3 pass: max (dilation) or min (erosion), outside pixels
// read as kBorder; the output is 0/255.
template <bool kMax, uint8_t kBorder>
Status Pass3x3(ConstGrayView in, GrayView scratch, GrayView out) {
  if (!Compatible(in, scratch) || !Compatible(in, out)) return Status::kInvalidArgument;
  const kernels::PixelKernels& k = kernels::SimdPixelKernels();
  const int32_t w = in.width(), h = in.height();
  for (int32_t y = 0; y < h; ++y) k.binary_1x3_row(in.Row(y), w, kMax, kBorder, scratch.Row(y));
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* up = y > 0 ? scratch.Row(y - 1) : nullptr;
    const uint8_t* dn = y + 1 < h ? scratch.Row(y + 1) : nullptr;
    k.binary_3x1_row(up, scratch.Row(y), dn, w, kMax, kBorder, out.Row(y));
  }
  return Status::kOk;
}

}  // namespace

Status Threshold(ConstGrayView in, uint8_t threshold, GrayView out) {
  if (!Compatible(in, out)) return Status::kInvalidArgument;
  const kernels::PixelKernels& k = kernels::SimdPixelKernels();
  for (int32_t y = 0; y < in.height(); ++y) k.threshold_row(in.Row(y), in.width(), threshold, out.Row(y));
  return Status::kOk;
}

Status Dilate3x3(ConstGrayView in, GrayView scratch, GrayView out) { return Pass3x3<true, 0>(in, scratch, out); }
Status Erode3x3(ConstGrayView in, GrayView scratch, GrayView out) { return Pass3x3<false, 255>(in, scratch, out); }

Status Close3x3(ConstGrayView in, GrayView tmp, GrayView scratch, GrayView out) {
  HPE_RETURN_IF_ERROR(Dilate3x3(in, scratch, tmp));
  // Erode with the outside as background, then keep every input pixel: the
  // result is the closing of the input padded with background, except that
  // holes on the image's outermost rows and columns are not filled.
  HPE_RETURN_IF_ERROR((Pass3x3<false, 0>(tmp, scratch, out)));
  const kernels::PixelKernels& k = kernels::SimdPixelKernels();
  for (int32_t y = 0; y < in.height(); ++y) k.or_mask_row(in.Row(y), in.width(), out.Row(y));
  return Status::kOk;
}

}  // namespace hpe::face
