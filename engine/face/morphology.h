// Binary morphology with the 8-connectivity (3x3) structuring element
// (thesis 2.3.4, figure 2.13). Masks are uint8: 0 = background, any other
// value = foreground; outputs are 0 or 255.
//
// Borders: Dilate3x3 sees outside pixels as background, Erode3x3 as
// foreground (an object touching the edge is not eaten away).
#pragma once

#include <cstdint>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe::face {

// Thresholds a probability map: out = 255 where in >= threshold, else 0.
Status Threshold(ConstGrayView in, uint8_t threshold, GrayView out);

// Dilation / erosion by the 3x3 square. `in` and `out` must not overlap and
// have the same size. Separable (row pass then column pass) through the
// caller's `scratch` (same size).
Status Dilate3x3(ConstGrayView in, GrayView scratch, GrayView out);
Status Erode3x3(ConstGrayView in, GrayView scratch, GrayView out);

// Closing = dilation then erosion (fills holes and gaps of one pixel between
// skin pixels), as on the input padded with background; holes on the
// outermost image rows and columns are left open. `tmp` and `scratch` are
// caller-owned images of the same size.
Status Close3x3(ConstGrayView in, GrayView tmp, GrayView scratch, GrayView out);

}  // namespace hpe::face
