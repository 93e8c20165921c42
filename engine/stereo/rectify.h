// Rectification: integer bilinear remap of an 8-bit gray image through a
// per-pixel table of fixed-point source coordinates (DESIGN.md 5.1).
//
// Remap table (made on the host by `hpe calib`, carried in the calibration
// blob, engine/stereo/calibration.h):
//   - one entry per OUTPUT pixel, row-major, rows packed (no padding):
//     entry (x, y) is at byte offset 4 * (y * width + x);
//   - an entry is two little-endian int16 values: source x, then source y,
//     both in pixels of the SOURCE image in Q11.5 (5 fractional bits, step
//     1/32 px, range [-1024, 1024) px); pixel centres are at integer
//     coordinates (OpenCV's convention: (0, 0) is the centre of the top-left
//     pixel);
//   - kRemapOutside (-32768) in either coordinate marks "no source pixel"
//     (e.g. a ray behind the camera); the host saturates far-away coordinates
//     to the int16 range, which are outside any image too.
// Tables are read byte by byte, so they may live unaligned inside a blob's
// bytes; the engine never copies them (RemapTable is a view, the caller or the
// blob owns the memory).
//
// Sampling rule (exact, integer only):
//   sx, sy = entry (Q11.5);  x0 = sx >> 5, fx = sx & 31 (floor and fraction),
//   likewise y0, fy.
//   Inside  <=>  0 <= sx <= 32 * (src.width - 1) and 0 <= sy <= 32 * (src.height - 1).
//   Outside -> output 0 (documented border value).
//   Inside  -> x1 = min(x0 + 1, width - 1), y1 = min(y0 + 1, height - 1)
//              (the clamped neighbour always has weight 0, so no pixel outside
//              the image is ever read or needed), and
//     out = (p00 (32-fx)(32-fy) + p10 fx (32-fy) + p01 (32-fx) fy + p11 fx fy + 512) >> 10
//   The sum is non-negative, so "+ 512 >> 10" is the engine's rounding rule
//   (nearest, ties away from zero; core/rounding.h) and the result is 0..255.
// An identity table (entry = 32 * (x, y)) reproduces the source bit for bit.
// RemapBilinear runs a SIMD row kernel (SSE2 / NEON, remap_kernels.h) where it
// applies (source at least 2 px wide, row stride <= 32767 bytes), else the
// scalar reference row; both give the same bytes (tests/stereo/rectify_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::stereo {

inline constexpr int kRemapFracBits = 5;                  // Q11.5 source coordinates
inline constexpr int32_t kRemapOne = 1 << kRemapFracBits;  // 1 px = 32
inline constexpr int16_t kRemapOutside = -32768;
inline constexpr size_t kRemapEntryBytes = 4;             // int16 x, int16 y
// Q11.5 holds coordinates below 1024 px: enough for every capacity profile.
static_assert(kMaxImageWidth < 1024 && kMaxImageHeight < 1024, "remap Q11.5 needs images below 1024 px");
// Largest table the engine accepts: one entry per pixel at the build's capacity.
inline constexpr size_t kMaxRemapTableBytes =
    kRemapEntryBytes * static_cast<size_t>(kMaxImageWidth) * static_cast<size_t>(kMaxImageHeight);

// A view of a remap table of width x height entries (bytes.size() must be
// exactly 4 * width * height). Owns nothing.
struct RemapTable {
  std::span<const uint8_t> bytes;
  int32_t width = 0;
  int32_t height = 0;

  // Sizes positive, within the capacity, and the byte count exact.
  bool IsValid() const;
  // Entry (x, y), unchecked (0 <= x < width, 0 <= y < height is the caller's).
  int16_t SourceX(int32_t x, int32_t y) const;
  int16_t SourceY(int32_t x, int32_t y) const;
};

// dst(x, y) = bilinear sample of src at table(x, y), by the rule above.
// Checks once per call (never per pixel):
//   src, dst valid views                          -> kInvalidArgument otherwise
//   table valid, dst size == table size           -> kInvalidArgument otherwise
//   src and dst within kMaxImageWidth x Height    -> kCapacityExceeded otherwise
// src and dst must not overlap (not checked). No heap, no float.
Status RemapBilinear(ConstGrayView src, const RemapTable& table, GrayView dst);

// The same rule on an interleaved RGB image, each channel sampled as
// RemapBilinear samples a gray plane (same weights, same rounding, border 0):
// splitting src into planes, remapping each and interleaving them gives the
// same bytes (tests/stereo/rectify_test.cpp). Scalar only: colour is remapped
// once per frame for the skin model, a third of the gray pair's work per
// channel. Same checks as RemapBilinear.
Status RemapBilinearRgb(ConstRgbView src, const RemapTable& table, RgbView dst);

}  // namespace hpe::stereo
