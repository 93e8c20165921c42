// Stereo camera decode: the raw bytes a stereo camera sends -> left and right
// 8-bit images (and colour from a Bayer mosaic). Integers only, no heap; every
// output buffer is the caller's.
//
// Pixel-interlaced stereo (HAL-NOTES section 1): both imagers travel in one
// 16-bit-per-pixel YUV422 stream, one camera's 8-bit pixel on each byte of the
// pair. Pixel x of row y is the byte pair (2x, 2x+1) of that row.
//   kIidcUyvy (IEEE-1394 IIDC, UYVY byte order): byte 2x = right, 2x+1 = left
//   kUvcYuy2  (USB Video Class, YUY2/YUYV order): byte 2x = left,  2x+1 = right
// `swap_left_right` exchanges the two outputs after that (for heads whose
// manual disagrees, as the Videre MDCS manual does).
//
// Bayer GRBG (colour heads): row 0 = G R G R ..., row 1 = B G B G ...
// Integer bilinear demosaic: at a green site R and B are the rounded means of
// the horizontal / vertical neighbour pairs; at an R or B site G is the rounded
// mean of the four cross neighbours and the other colour the mean of the four
// diagonal ones. Rounding: engine/core/rounding.h (non-negative sums, so
// (s + 1) >> 1 and (s + 2) >> 2). Borders: the mosaic is mirrored without
// repeating the edge (x = -1 reads x = 1, x = w reads x = w - 2; the same for
// y), which keeps the Bayer phase; so width and height must be >= 2. This is
// the demosaic `hpe synth` renders with, bit for bit.
// Gray: Y = (77 R + 150 G + 29 B + 128) >> 8 after the demosaic (the luma rule
// of tools/synth/README.md and tools/common/image_io).
//
// Side-by-side: one 8-bit image 2w wide, the left camera in columns [0, w)
// and the right in [w, 2w) (swap exchanges them).
#pragma once

#include <cstdint>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::camera {

enum class InterlaceOrder : uint8_t {
  kIidcUyvy = 0,  // byte 2x = right, 2x+1 = left
  kUvcYuy2 = 1,   // byte 2x = left, 2x+1 = right
};

enum class StereoLayout : uint8_t {
  kInterlaced16 = 0,  // 2 bytes per pixel, one per camera (InterlaceOrder)
  kSideBySide8 = 1,   // one 8-bit image, left half | right half
};

struct StereoDecodeParams {
  StereoLayout layout = StereoLayout::kInterlaced16;
  InterlaceOrder order = InterlaceOrder::kIidcUyvy;
  bool swap_left_right = false;
};

// Interlaced frame -> left, right. `raw`: width() = 2 * left.width() bytes per
// row (any stride >= that), height() = left.height(). left and right must have
// the same size, be valid views and not overlap raw. kInvalidArgument when the
// sizes disagree or a view is invalid; nothing is written then.
Status Deinterlace(ConstGrayView raw, InterlaceOrder order, bool swap_left_right, GrayView left, GrayView right);

// Side-by-side frame -> left, right. raw.width() = 2 * left.width().
Status SplitSideBySide(ConstGrayView raw, bool swap_left_right, GrayView left, GrayView right);

// Either layout, as the params say.
Status DecodeStereo(ConstGrayView raw, const StereoDecodeParams& params, GrayView left, GrayView right);

// GRBG mosaic -> RGB888 (same size, width and height >= 2). kInvalidArgument
// on a size mismatch or a mosaic smaller than 2x2.
Status DemosaicGrbg(ConstGrayView mosaic, RgbView rgb);

// GRBG mosaic -> gray through the demosaic and the luma rule above (equal to
// DemosaicGrbg then RgbToGray, without the colour buffer).
Status DemosaicGrbgToGray(ConstGrayView mosaic, GrayView gray);

// RGB888 -> gray, Y = (77 R + 150 G + 29 B + 128) >> 8.
Status RgbToGray(ConstRgbView rgb, GrayView gray);

// Row kernels (exposed for the twin tests): split n byte pairs of src into
// even[i] = src[2i] and odd[i] = src[2i+1]. Scalar reference and the build's
// fastest twin (SSE2 on x86-64, NEON on ARM, else the scalar one).
void SplitPairsScalar(const uint8_t* src, int32_t n, uint8_t* even, uint8_t* odd);
void SplitPairs(const uint8_t* src, int32_t n, uint8_t* even, uint8_t* odd);

}  // namespace hpe::camera
