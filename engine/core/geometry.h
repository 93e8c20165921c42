// Geometry types shared by every stage: pixel rectangles and the head's
// sampled 3D points.
#pragma once

#include <cstdint>

namespace hpe {

// A pixel rectangle: columns x .. x+w-1, rows y .. y+h-1.
struct Rect {
  int32_t x = 0, y = 0, w = 0, h = 0;
  friend constexpr bool operator==(const Rect&, const Rect&) = default;
};

// One pixel of the head mask with a valid disparity: its 3D point in the left
// camera frame (millimetres; x right, y down, z forward), where it is in the
// rectified left image (pixels) and its gray value there. The pattern stage's
// input (engine/pose, thesis 2.4).
struct HeadSample {
  int32_t x_mm = 0, y_mm = 0, z_mm = 0;
  int16_t u = 0, v = 0;  // column, row
  uint8_t gray = 0;
};

}  // namespace hpe
