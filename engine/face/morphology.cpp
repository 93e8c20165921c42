#include "engine/face/morphology.h"

namespace hpe::face {
namespace {

bool Compatible(ConstGrayView a, ConstGrayView b) { return a.IsValid() && b.IsValid() && SameSize(a, b); }

// One separable 3x3 pass: op = max (dilation) or min (erosion), outside
// pixels read as kBorder.
template <bool kMax, uint8_t kBorder>
Status Pass3x3(ConstGrayView in, GrayView scratch, GrayView out) {
  if (!Compatible(in, scratch) || !Compatible(in, out)) return Status::kInvalidArgument;
  const int32_t w = in.width(), h = in.height();
  auto pick = [](uint8_t a, uint8_t b) -> uint8_t { return kMax ? (a > b ? a : b) : (a < b ? a : b); };
  // Horizontal 1x3 on binarised input.
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* s = in.Row(y);
    uint8_t* d = scratch.Row(y);
    for (int32_t x = 0; x < w; ++x) {
      const uint8_t c = s[x] ? 255 : 0;
      const uint8_t l = x > 0 ? (s[x - 1] ? 255 : 0) : kBorder;
      const uint8_t r = x + 1 < w ? (s[x + 1] ? 255 : 0) : kBorder;
      d[x] = pick(pick(l, c), r);
    }
  }
  // Vertical 3x1.
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* up = y > 0 ? scratch.Row(y - 1) : nullptr;
    const uint8_t* mid = scratch.Row(y);
    const uint8_t* dn = y + 1 < h ? scratch.Row(y + 1) : nullptr;
    uint8_t* d = out.Row(y);
    for (int32_t x = 0; x < w; ++x) {
      const uint8_t u = up ? up[x] : kBorder;
      const uint8_t b = dn ? dn[x] : kBorder;
      d[x] = pick(pick(u, mid[x]), b);
    }
  }
  return Status::kOk;
}

}  // namespace

Status Threshold(ConstGrayView in, uint8_t threshold, GrayView out) {
  if (!Compatible(in, out)) return Status::kInvalidArgument;
  for (int32_t y = 0; y < in.height(); ++y) {
    const uint8_t* s = in.Row(y);
    uint8_t* d = out.Row(y);
    for (int32_t x = 0; x < in.width(); ++x) d[x] = s[x] >= threshold ? 255 : 0;
  }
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
  for (int32_t y = 0; y < in.height(); ++y) {
    const uint8_t* s = in.Row(y);
    uint8_t* d = out.Row(y);
    for (int32_t x = 0; x < in.width(); ++x) d[x] = (s[x] || d[x]) ? 255 : 0;
  }
  return Status::kOk;
}

}  // namespace hpe::face
