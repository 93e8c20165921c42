#include "engine/face/pixel_kernels.h"

#include "engine/face/skin_model.h"

namespace hpe::face::kernels {
namespace scalar {
namespace {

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

// Pixels x0..x0+7 of a row of n, binarised; border outside the row.
uint64_t RowWordAtEdge(const uint8_t* s, int32_t x0, int32_t n, uint8_t border) {
  uint8_t b[8];
  for (int32_t k = 0; k < 8; ++k) {
    const int32_t x = x0 + k;
    b[k] = x >= 0 && x < n ? Bin(s[x]) : border;
  }
  return Load8(b);
}

[[gnu::always_inline]] inline uint64_t RowWord(const uint8_t* s, int32_t x0, int32_t n, uint8_t border) {
  if (x0 >= 0 && x0 + 8 <= n) [[likely]] return BinWord(Load8(s + x0));
  return RowWordAtEdge(s, x0, n, border);
}

inline void StoreUpTo8(uint8_t* d, int32_t x, int32_t n, uint64_t v) {
  if (x + 8 <= n) {
    Store8(d + x, v);
    return;
  }
  uint8_t b[8];
  Store8(b, v);
  for (int32_t k = 0; x + k < n; ++k) d[x + k] = b[k];
}

template <bool kMax>
void Binary1x3(const uint8_t* s, int32_t n, uint8_t border, uint8_t* d) {
  auto op = [](uint64_t a, uint64_t b) -> uint64_t { return kMax ? (a | b) : (a & b); };
  for (int32_t x = 0; x < n; x += 8) {
    StoreUpTo8(d, x, n, op(op(RowWord(s, x - 1, n, border), RowWord(s, x, n, border)), RowWord(s, x + 1, n, border)));
  }
}

template <bool kMax>
void Binary3x1(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, uint8_t border, uint8_t* d) {
  auto op = [](uint64_t a, uint64_t b) -> uint64_t { return kMax ? (a | b) : (a & b); };
  const uint64_t border_word = border ? ~0ull : 0ull;
  int32_t x = 0;
  for (; x + 8 <= n; x += 8) {
    Store8(d + x, op(op(up ? Load8(up + x) : border_word, Load8(mid + x)), dn ? Load8(dn + x) : border_word));
  }
  for (; x < n; ++x) {
    const uint8_t u = up ? up[x] : border, b = dn ? dn[x] : border;
    d[x] = static_cast<uint8_t>(kMax ? (u | mid[x] | b) : (u & mid[x] & b));
  }
}

}  // namespace

void SkinLookupRow(const Rgb888* px, int32_t n, const uint8_t* lut, uint8_t* out) {
  for (int32_t x = 0; x < n; ++x) out[x] = lut[static_cast<uint32_t>(SkinBin(px[x].r, px[x].g, px[x].b))];
}

void ThresholdRow(const uint8_t* in, int32_t n, uint8_t threshold, uint8_t* out) {
  for (int32_t x = 0; x < n; ++x) out[x] = in[x] >= threshold ? 255 : 0;
}

void Binary1x3Row(const uint8_t* in, int32_t n, bool dilate, uint8_t border, uint8_t* out) {
  if (dilate) {
    Binary1x3<true>(in, n, border, out);
  } else {
    Binary1x3<false>(in, n, border, out);
  }
}

void Binary3x1Row(const uint8_t* up, const uint8_t* mid, const uint8_t* dn, int32_t n, bool dilate, uint8_t border,
                  uint8_t* out) {
  if (dilate) {
    Binary3x1<true>(up, mid, dn, n, border, out);
  } else {
    Binary3x1<false>(up, mid, dn, n, border, out);
  }
}

void OrMaskRow(const uint8_t* in, int32_t n, uint8_t* out) {
  for (int32_t x = 0; x < n; ++x) out[x] = static_cast<uint8_t>(Bin(in[x]) | out[x]);
}

}  // namespace scalar

namespace {
constexpr PixelKernels kScalar{"scalar", scalar::SkinLookupRow, scalar::ThresholdRow, scalar::Binary1x3Row,
                               scalar::Binary3x1Row, scalar::OrMaskRow};
}  // namespace

const PixelKernels& ScalarPixelKernels() { return kScalar; }

#if !(defined(__ARM_NEON) && !defined(__SSE2__))
const PixelKernels& SimdPixelKernels() { return kScalar; }
#endif

}  // namespace hpe::face::kernels
