#include "engine/face/morphology.h"

namespace hpe::face {
namespace {

bool Compatible(ConstGrayView a, ConstGrayView b) { return a.IsValid() && b.IsValid() && SameSize(a, b); }

inline uint8_t Bin(uint8_t v) { return v ? 255 : 0; }

// Eight pixels at a time in a 64-bit word (binary images are 0/255, so max
// is OR and min is AND). Unaligned loads at x-1 and x+1 give the neighbours,
// so nothing depends on byte order.
constexpr uint64_t kLow7 = 0x7F7F7F7F7F7F7F7Full;
constexpr uint64_t kHigh = 0x8080808080808080ull;

// 0xFF in every byte that is non-zero, 0 elsewhere.
inline uint64_t BinWord(uint64_t v) { return (((((v & kLow7) + kLow7) | v) & kHigh) >> 7) * 0xFFull; }

inline uint64_t Load8(const uint8_t* p) {
  uint64_t v;
  __builtin_memcpy(&v, p, 8);
  return v;
}
inline void Store8(uint8_t* p, uint64_t v) { __builtin_memcpy(p, &v, 8); }

// Pixels x0..x0+7 of a row of width w, binarised; kBorder outside the row.
template <uint8_t kBorder>
uint64_t RowWordAtEdge(const uint8_t* s, int32_t x0, int32_t w) {
  uint8_t b[8];
  for (int32_t k = 0; k < 8; ++k) {
    const int32_t x = x0 + k;
    b[k] = x >= 0 && x < w ? Bin(s[x]) : kBorder;
  }
  return Load8(b);
}

template <uint8_t kBorder>
[[gnu::always_inline]] inline uint64_t RowWord(const uint8_t* s, int32_t x0, int32_t w) {
  if (x0 >= 0 && x0 + 8 <= w) [[likely]] return BinWord(Load8(s + x0));
  return RowWordAtEdge<kBorder>(s, x0, w);
}

// One separable 3x3 pass: max (dilation) or min (erosion), outside pixels
// read as kBorder; the output is 0/255.
template <bool kMax, uint8_t kBorder>
Status Pass3x3(ConstGrayView in, GrayView scratch, GrayView out) {
  if (!Compatible(in, scratch) || !Compatible(in, out)) return Status::kInvalidArgument;
  const int32_t w = in.width(), h = in.height();
  auto op = [](uint64_t a, uint64_t b) -> uint64_t { return kMax ? (a | b) : (a & b); };
  auto store = [w](uint8_t* d, int32_t x, uint64_t v) {
    if (x + 8 <= w) {
      Store8(d + x, v);
      return;
    }
    uint8_t b[8];
    Store8(b, v);
    for (int32_t k = 0; x + k < w; ++k) d[x + k] = b[k];
  };
  // Horizontal 1x3 on binarised input.
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* s = in.Row(y);
    uint8_t* d = scratch.Row(y);
    for (int32_t x = 0; x < w; x += 8) {
      store(d, x, op(op(RowWord<kBorder>(s, x - 1, w), RowWord<kBorder>(s, x, w)), RowWord<kBorder>(s, x + 1, w)));
    }
  }
  // Vertical 3x1 (scratch is 0/255 already).
  constexpr uint64_t kBorderWord = kBorder ? ~0ull : 0ull;
  for (int32_t y = 0; y < h; ++y) {
    const uint8_t* up = y > 0 ? scratch.Row(y - 1) : nullptr;
    const uint8_t* mid = scratch.Row(y);
    const uint8_t* dn = y + 1 < h ? scratch.Row(y + 1) : nullptr;
    uint8_t* d = out.Row(y);
    int32_t x = 0;
    for (; x + 8 <= w; x += 8) {
      Store8(d + x, op(op(up ? Load8(up + x) : kBorderWord, Load8(mid + x)), dn ? Load8(dn + x) : kBorderWord));
    }
    for (; x < w; ++x) {
      const uint8_t u = up ? up[x] : kBorder, b = dn ? dn[x] : kBorder;
      d[x] = static_cast<uint8_t>(kMax ? (u | mid[x] | b) : (u & mid[x] & b));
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
    for (int32_t x = 0; x < in.width(); ++x) d[x] = static_cast<uint8_t>(Bin(s[x]) | d[x]);
  }
  return Status::kOk;
}

}  // namespace hpe::face
