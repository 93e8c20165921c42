#include "engine/camera/stereo_decode.h"

#include "engine/core/rounding.h"

#if defined(__SSE2__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#include <emmintrin.h>
#define HPE_CAMERA_SSE2 1
#elif defined(__ARM_NEON) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#include <arm_neon.h>
#define HPE_CAMERA_NEON 1
#endif

namespace hpe::camera {

void SplitPairsScalar(const uint8_t* src, int32_t n, uint8_t* even, uint8_t* odd) {
  for (int32_t i = 0; i < n; ++i) {
    even[i] = src[2 * i];
    odd[i] = src[2 * i + 1];
  }
}

void SplitPairs(const uint8_t* src, int32_t n, uint8_t* even, uint8_t* odd) {
  int32_t i = 0;
#if defined(HPE_CAMERA_SSE2)
  const __m128i lo = _mm_set1_epi16(0x00ff);
  for (; i + 16 <= n; i += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 2 * i));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 2 * i + 16));
    const __m128i e = _mm_packus_epi16(_mm_and_si128(a, lo), _mm_and_si128(b, lo));
    const __m128i o = _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(even + i), e);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(odd + i), o);
  }
#elif defined(HPE_CAMERA_NEON)
  for (; i + 16 <= n; i += 16) {
    const uint8x16x2_t v = vld2q_u8(src + 2 * i);
    vst1q_u8(even + i, v.val[0]);
    vst1q_u8(odd + i, v.val[1]);
  }
#endif
  SplitPairsScalar(src + 2 * i, n - i, even + i, odd + i);
}

namespace {

bool StereoSizesOk(ConstGrayView raw, GrayView left, GrayView right) {
  if (!raw.IsValid() || !left.IsValid() || !right.IsValid()) return false;
  if (!SameSize(left, right)) return false;
  if (left.width() > INT32_MAX / 2) return false;
  return raw.width() == 2 * left.width() && raw.height() == left.height();
}

inline int32_t Luma(int32_t r, int32_t g, int32_t b) {
  const uint32_t s = 77u * static_cast<uint32_t>(r) + 150u * static_cast<uint32_t>(g) + 29u * static_cast<uint32_t>(b);
  return static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(s), 8));
}

// GRBG channel of (x, y): 0 = R, 1 = G, 2 = B.
inline int32_t Channel(int32_t x, int32_t y) { return (y & 1) ? ((x & 1) ? 1 : 2) : ((x & 1) ? 0 : 1); }

// Sums of bytes are non-negative; passing them as uint32_t lets the compiler
// drop the negative branch of the rounding rule (same results).
inline int32_t Half(uint32_t s) { return static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(s), 1)); }
inline int32_t Quarter(uint32_t s) { return static_cast<int32_t>(RoundingShiftRight(static_cast<int64_t>(s), 2)); }

// One pixel anywhere (xl, xr are its mirrored neighbours): the reference rule.
template <typename Put>
inline void DemosaicPixel(const uint8_t* ru, const uint8_t* rc, const uint8_t* rd, int32_t x, int32_t xl,
                          int32_t xr, int32_t y, Put& put) {
  const int32_t own = Channel(x, y);
  int32_t out[3];
  out[own] = rc[x];
  if (own == 1) {
    const int32_t hch = Channel(x + 1, y);  // channel of the horizontal neighbours
    out[hch] = Half(rc[xl] + rc[xr]);
    out[2 - hch] = Half(ru[x] + rd[x]);
  } else {
    out[1] = Quarter(rc[xl] + rc[xr] + ru[x] + rd[x]);
    out[2 - own] = Quarter(ru[xl] + ru[xr] + rd[xl] + rd[xr]);
  }
  put(x, out[0], out[1], out[2]);
}

// Demosaic row by row; start_row(y) is called before put(x, r, g, b) of each
// pixel of row y. Interior pixels take the unrolled path (no mirroring, the
// Bayer phase known), the first and last column the general one.
template <typename StartRow, typename Put>
void DemosaicRows(ConstGrayView m, StartRow&& start_row, Put&& put) {
  const int32_t w = m.width();
  const int32_t h = m.height();
  for (int32_t y = 0; y < h; ++y) {
    start_row(y);
    const uint8_t* rc = m.Row(y);
    const uint8_t* ru = m.Row(y == 0 ? 1 : y - 1);
    const uint8_t* rd = m.Row(y == h - 1 ? h - 2 : y + 1);
    DemosaicPixel(ru, rc, rd, 0, 1, 1, y, put);
    int32_t x = 1;
    if ((y & 1) == 0) {
      // G R G R: odd x is R, even x is G with R left and right.
      for (; x + 2 < w; x += 2) {
        put(x, rc[x], Quarter(rc[x - 1] + rc[x + 1] + ru[x] + rd[x]),
            Quarter(ru[x - 1] + ru[x + 1] + rd[x - 1] + rd[x + 1]));
        const int32_t g = x + 1;
        put(g, Half(rc[g - 1] + rc[g + 1]), rc[g], Half(ru[g] + rd[g]));
      }
    } else {
      // B G B G: odd x is G with B left and right, even x is B.
      for (; x + 2 < w; x += 2) {
        put(x, Half(ru[x] + rd[x]), rc[x], Half(rc[x - 1] + rc[x + 1]));
        const int32_t b = x + 1;
        put(b, Quarter(ru[b - 1] + ru[b + 1] + rd[b - 1] + rd[b + 1]), Quarter(rc[b - 1] + rc[b + 1] + ru[b] + rd[b]),
            rc[b]);
      }
    }
    for (; x < w; ++x) DemosaicPixel(ru, rc, rd, x, x - 1, x == w - 1 ? w - 2 : x + 1, y, put);
  }
}

}  // namespace

Status Deinterlace(ConstGrayView raw, InterlaceOrder order, bool swap_left_right, GrayView left, GrayView right) {
  if (!StereoSizesOk(raw, left, right)) return Status::kInvalidArgument;
  if (order != InterlaceOrder::kIidcUyvy && order != InterlaceOrder::kUvcYuy2) return Status::kInvalidArgument;
  // IIDC: even byte = right; YUY2: even byte = left.
  const bool even_is_left = (order == InterlaceOrder::kUvcYuy2) != swap_left_right;
  GrayView even = even_is_left ? left : right;
  GrayView odd = even_is_left ? right : left;
  for (int32_t y = 0; y < raw.height(); ++y) SplitPairs(raw.Row(y), left.width(), even.Row(y), odd.Row(y));
  return Status::kOk;
}

Status SplitSideBySide(ConstGrayView raw, bool swap_left_right, GrayView left, GrayView right) {
  if (!StereoSizesOk(raw, left, right)) return Status::kInvalidArgument;
  GrayView first = swap_left_right ? right : left;
  GrayView second = swap_left_right ? left : right;
  const int32_t w = left.width();
  for (int32_t y = 0; y < raw.height(); ++y) {
    const uint8_t* s = raw.Row(y);
    uint8_t* a = first.Row(y);
    uint8_t* b = second.Row(y);
    for (int32_t x = 0; x < w; ++x) a[x] = s[x];
    for (int32_t x = 0; x < w; ++x) b[x] = s[w + x];
  }
  return Status::kOk;
}

Status DecodeStereo(ConstGrayView raw, const StereoDecodeParams& params, GrayView left, GrayView right) {
  switch (params.layout) {
    case StereoLayout::kInterlaced16:
      return Deinterlace(raw, params.order, params.swap_left_right, left, right);
    case StereoLayout::kSideBySide8:
      return SplitSideBySide(raw, params.swap_left_right, left, right);
  }
  return Status::kInvalidArgument;
}

Status DemosaicGrbg(ConstGrayView mosaic, RgbView rgb) {
  if (!mosaic.IsValid() || !rgb.IsValid() || !SameSize(mosaic, rgb)) return Status::kInvalidArgument;
  if (mosaic.width() < 2 || mosaic.height() < 2) return Status::kInvalidArgument;
  Rgb888* row = nullptr;
  DemosaicRows(
      mosaic, [&](int32_t y) { row = rgb.Row(y); },
      [&](int32_t x, int32_t r, int32_t g, int32_t b) {
        row[x].r = static_cast<uint8_t>(r);
        row[x].g = static_cast<uint8_t>(g);
        row[x].b = static_cast<uint8_t>(b);
      });
  return Status::kOk;
}

Status DemosaicGrbgToGray(ConstGrayView mosaic, GrayView gray) {
  if (!mosaic.IsValid() || !gray.IsValid() || !SameSize(mosaic, gray)) return Status::kInvalidArgument;
  if (mosaic.width() < 2 || mosaic.height() < 2) return Status::kInvalidArgument;
  uint8_t* row = nullptr;
  DemosaicRows(
      mosaic, [&](int32_t y) { row = gray.Row(y); },
      [&](int32_t x, int32_t r, int32_t g, int32_t b) { row[x] = SaturateCast<uint8_t>(Luma(r, g, b)); });
  return Status::kOk;
}

Status RgbToGray(ConstRgbView rgb, GrayView gray) {
  if (!rgb.IsValid() || !gray.IsValid() || !SameSize(rgb, gray)) return Status::kInvalidArgument;
  for (int32_t y = 0; y < rgb.height(); ++y) {
    const Rgb888* s = rgb.Row(y);
    uint8_t* d = gray.Row(y);
    for (int32_t x = 0; x < rgb.width(); ++x) d[x] = SaturateCast<uint8_t>(Luma(s[x].r, s[x].g, s[x].b));
  }
  return Status::kOk;
}

}  // namespace hpe::camera
