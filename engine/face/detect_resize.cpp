#include "engine/face/detect_resize.h"

#include <cstdint>

namespace hpe::face {
namespace {

// Source index and Q8 weight of destination coordinate d (see header).
// 32 bits suffice (sizes up to kMaxImageWidth: |num| < 2^21, rem * 512 + den
// < 2^20), and on armv7 a 32-bit division is a much cheaper library call
// than a 64-bit one.
void Sample(int32_t src_n, int32_t dst_n, int32_t d, int32_t* idx, uint16_t* wt) {
  static_assert(int64_t{2 * kMaxImageWidth + 1} * kMaxImageWidth < (int64_t{1} << 30));
  const int32_t den = 2 * dst_n;
  const int32_t num = (2 * d + 1) * src_n - dst_n;                  // sx = num / den
  int32_t s = num >= 0 ? num / den : -((-num + den - 1) / den);     // floor
  const int32_t rem = num - s * den;                                // 0 <= rem < den
  int32_t a = (rem * 512 + den) / (2 * den);                        // round(rem / den * 256)
  if (a >= 256) {
    ++s;
    a = 0;
  }
  if (s < 0) {
    s = 0;
    a = 0;
  } else if (s >= src_n - 1) {
    s = src_n - 1;
    a = 0;
  }
  *idx = static_cast<int32_t>(s);
  *wt = static_cast<uint16_t>(a);
}

}  // namespace

Status ResizeBilinearU8(ConstGrayView src, GrayView dst) {
  if (!src.IsValid() || !dst.IsValid()) return Status::kInvalidArgument;
  if (src.width() > kMaxImageWidth || src.height() > kMaxImageHeight || dst.width() > kMaxImageWidth ||
      dst.height() > kMaxImageHeight) {
    return Status::kCapacityExceeded;
  }
  const int32_t sw = src.width(), sh = src.height(), dw = dst.width(), dh = dst.height();
  if (sw == dw && sh == dh) {
    for (int32_t y = 0; y < dh; ++y) {
      const uint8_t* s = src.Row(y);
      uint8_t* d = dst.Row(y);
      for (int32_t x = 0; x < dw; ++x) d[x] = s[x];
    }
    return Status::kOk;
  }
  int32_t xi[kMaxImageWidth];
  uint16_t xa[kMaxImageWidth];
  for (int32_t x = 0; x < dw; ++x) Sample(sw, dw, x, &xi[x], &xa[x]);
  uint16_t rows[2][kMaxImageWidth];
  int32_t row_src[2] = {-1, -1};
  for (int32_t dy = 0; dy < dh; ++dy) {
    int32_t yi = 0;
    uint16_t ya = 0;
    Sample(sh, dh, dy, &yi, &ya);
    const int32_t need[2] = {yi, yi + 1 < sh ? yi + 1 : yi};
    for (int32_t k = 0; k < 2; ++k) {
      if (row_src[k] == need[k]) continue;
      if (k == 0 && row_src[1] == need[0]) {  // moving down: the lower row becomes the upper one
        for (int32_t x = 0; x < dw; ++x) rows[0][x] = rows[1][x];
        row_src[0] = need[0];
        continue;
      }
      const uint8_t* s = src.Row(need[k]);
      for (int32_t x = 0; x < dw; ++x) {
        const int32_t i = xi[x];
        const uint32_t a = xa[x];
        const uint32_t p0 = s[i];
        const uint32_t p1 = a != 0 ? s[i + 1] : 0;
        rows[k][x] = static_cast<uint16_t>(p0 * (256 - a) + p1 * a);
      }
      row_src[k] = need[k];
    }
    uint8_t* d = dst.Row(dy);
    const uint32_t b = ya;
    for (int32_t x = 0; x < dw; ++x) {
      const uint32_t v = static_cast<uint32_t>(rows[0][x]) * (256 - b) + static_cast<uint32_t>(rows[1][x]) * b;
      d[x] = static_cast<uint8_t>((v + 32768u) >> 16);
    }
  }
  return Status::kOk;
}

}  // namespace hpe::face
