#include "engine/stereo/rectify.h"

#include "engine/core/rounding.h"

#include <cstddef>

#include "engine/stereo/remap_kernels.h"

namespace hpe::stereo {
namespace {

inline int16_t LoadI16(const uint8_t* p) {
  return static_cast<int16_t>(static_cast<uint16_t>(p[0] | (p[1] << 8)));
}

}  // namespace

bool RemapTable::IsValid() const {
  if (width <= 0 || height <= 0 || width > kMaxImageWidth || height > kMaxImageHeight) return false;
  return bytes.data() != nullptr &&
         bytes.size() == kRemapEntryBytes * static_cast<size_t>(width) * static_cast<size_t>(height);
}

int16_t RemapTable::SourceX(int32_t x, int32_t y) const {
  return LoadI16(bytes.data() + kRemapEntryBytes * (static_cast<size_t>(y) * static_cast<size_t>(width) +
                                                    static_cast<size_t>(x)));
}

int16_t RemapTable::SourceY(int32_t x, int32_t y) const {
  return LoadI16(bytes.data() + kRemapEntryBytes * (static_cast<size_t>(y) * static_cast<size_t>(width) +
                                                    static_cast<size_t>(x)) +
                 2);
}

namespace {

// The checks RemapBilinear and RemapBilinearRgb make once per call.
template <typename Src, typename Dst>
Status CheckRemap(const Src& src, const RemapTable& table, const Dst& dst) {
  if (!src.IsValid() || !dst.IsValid()) return Status::kInvalidArgument;
  if (src.width() > kMaxImageWidth || src.height() > kMaxImageHeight || dst.width() > kMaxImageWidth ||
      dst.height() > kMaxImageHeight) {
    return Status::kCapacityExceeded;
  }
  if (!table.IsValid() || table.width != dst.width() || table.height != dst.height()) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

}  // namespace

Status RemapBilinear(ConstGrayView src, const RemapTable& table, GrayView dst) {
  HPE_RETURN_IF_ERROR(CheckRemap(src, table, dst));
  const int32_t stride = src.stride_bytes();
  const remap::RemapRowFn row =
      remap::SimdRowApplies(src.width(), stride) ? remap::SimdRemapRow() : remap::ScalarRemapRow();
  const uint8_t* entry = table.bytes.data();
  const size_t row_bytes = kRemapEntryBytes * static_cast<size_t>(dst.width());
  for (int32_t y = 0; y < dst.height(); ++y, entry += row_bytes) {
    row(src.Row(0), stride, src.width(), src.height(), entry, dst.width(), dst.Row(y));
  }
  return Status::kOk;
}

Status RemapBilinearRgb(ConstRgbView src, const RemapTable& table, RgbView dst) {
  HPE_RETURN_IF_ERROR(CheckRemap(src, table, dst));
  const int32_t w = src.width();
  const int32_t h = src.height();
  const uint32_t max_sx = static_cast<uint32_t>(w - 1) << kRemapFracBits;
  const uint32_t max_sy = static_cast<uint32_t>(h - 1) << kRemapFracBits;
  constexpr int32_t kFracMask = kRemapOne - 1;
  constexpr int32_t kShift = 2 * kRemapFracBits;
  const uint8_t* entry = table.bytes.data();
  for (int32_t y = 0; y < dst.height(); ++y) {
    Rgb888* out = dst.Row(y);
    for (int32_t x = 0; x < dst.width(); ++x, entry += kRemapEntryBytes) {
      const int32_t sx = LoadI16(entry);
      const int32_t sy = LoadI16(entry + 2);
      if (static_cast<uint32_t>(sx) > max_sx || static_cast<uint32_t>(sy) > max_sy) {
        out[x] = Rgb888{0, 0, 0};
        continue;
      }
      const int32_t x0 = sx >> kRemapFracBits;
      const int32_t y0 = sy >> kRemapFracBits;
      const int32_t fx = sx & kFracMask;
      const int32_t fy = sy & kFracMask;
      const int32_t x1 = x0 + (x0 < w - 1 ? 1 : 0);
      const int32_t y1 = y0 + (y0 < h - 1 ? 1 : 0);
      const Rgb888* r0 = src.Row(y0);
      const Rgb888* r1 = src.Row(y1);
      const auto sample = [&](uint8_t Rgb888::*c) {
        const int32_t top = r0[x0].*c * (kRemapOne - fx) + r0[x1].*c * fx;     // Q.5
        const int32_t bottom = r1[x0].*c * (kRemapOne - fx) + r1[x1].*c * fx;  // Q.5
        return static_cast<uint8_t>(RoundingShiftRight32(top * (kRemapOne - fy) + bottom * fy, kShift));
      };
      out[x] = Rgb888{sample(&Rgb888::r), sample(&Rgb888::g), sample(&Rgb888::b)};
    }
  }
  return Status::kOk;
}

namespace remap {
namespace scalar {

void RemapRow(const uint8_t* src, int32_t stride, int32_t src_w, int32_t src_h, const uint8_t* entries, int32_t n,
              uint8_t* dst) {
  const int32_t w = src_w;
  const int32_t h = src_h;
  // Inside <=> 0 <= s <= max (as unsigned: negative values wrap above max).
  const uint32_t max_sx = static_cast<uint32_t>(w - 1) << kRemapFracBits;
  const uint32_t max_sy = static_cast<uint32_t>(h - 1) << kRemapFracBits;
  constexpr int32_t kFracMask = kRemapOne - 1;
  constexpr int32_t kShift = 2 * kRemapFracBits;
  const uint8_t* entry = entries;
  for (int32_t x = 0; x < n; ++x, entry += kRemapEntryBytes) {
    const int32_t sx = LoadI16(entry);
    const int32_t sy = LoadI16(entry + 2);
    if (static_cast<uint32_t>(sx) > max_sx || static_cast<uint32_t>(sy) > max_sy) {
      dst[x] = 0;
      continue;
    }
    const int32_t x0 = sx >> kRemapFracBits;
    const int32_t y0 = sy >> kRemapFracBits;
    const int32_t fx = sx & kFracMask;
    const int32_t fy = sy & kFracMask;
    const int32_t x1 = x0 + (x0 < w - 1 ? 1 : 0);
    const uint8_t* r0 = src + static_cast<ptrdiff_t>(y0) * stride;
    const uint8_t* r1 = y0 < h - 1 ? r0 + stride : r0;
    const int32_t top = r0[x0] * (kRemapOne - fx) + r0[x1] * fx;     // Q.5, <= 255 * 32
    const int32_t bottom = r1[x0] * (kRemapOne - fx) + r1[x1] * fx;  // Q.5
    const int32_t v = top * (kRemapOne - fy) + bottom * fy;            // Q.10, <= 255 * 1024
    dst[x] = static_cast<uint8_t>(RoundingShiftRight32(v, kShift));
  }
}

}  // namespace scalar

RemapRowFn ScalarRemapRow() { return scalar::RemapRow; }

#if defined(__SSE2__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
RemapRowFn SimdRemapRow() { return sse2::RemapRow; }
const char* SimdRemapName() { return "sse2"; }
#elif defined(__ARM_NEON) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
RemapRowFn SimdRemapRow() { return neon::RemapRow; }
const char* SimdRemapName() { return "neon"; }
#else
RemapRowFn SimdRemapRow() { return scalar::RemapRow; }
const char* SimdRemapName() { return "scalar"; }
#endif

}  // namespace remap

}  // namespace hpe::stereo
