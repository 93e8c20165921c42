// Integer bilinear resize of 8-bit gray images, for the detector's image
// pyramid (OpenCV's detectMultiScale resizes the image, not the classifier).
//
// Destination pixel (dx, dy) samples the source at
//   sx = (dx + 1/2) * src_w / dst_w - 1/2  (and likewise for y),
// computed exactly as a rational; the integer part is floored and the
// fraction rounded to 8 bits (a = 0..256, ties up). Samples left of 0 or right
// of the last pixel are clamped to the edge. Horizontal pass:
// h = p0 * (256 - a) + p1 * a (Q8); vertical: v = h0 * (256 - b) + h1 * b
// (Q16); result (v + 2^15) >> 16. Same size: an exact copy.
#pragma once

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::face {

// src and dst valid, 1..kMaxImageWidth x 1..kMaxImageHeight each, not
// overlapping. Uses about 8 KB of stack; no other storage.
Status ResizeBilinearU8(ConstGrayView src, GrayView dst);

}  // namespace hpe::face
