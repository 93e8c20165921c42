// Geometry shared by every stage: pixel rectangles, the rectified stereo
// camera in one unit system, disparity maps with their invalid value, and the
// head's sampled 3D points.
//
// Camera frame: x right, y down, z forward, millimetres, origin at the left
// camera's centre of projection. Disparity: int16, 1/16 px (Z = f B / d).
#pragma once

#include <cstdint>

#include "engine/core/image_view.h"
#include "engine/core/status.h"

namespace hpe {

// A pixel rectangle: columns x .. x+w-1, rows y .. y+h-1.
struct Rect {
  int32_t x = 0, y = 0, w = 0, h = 0;
  friend constexpr bool operator==(const Rect&, const Rect&) = default;
};

// The rectified pair, in the units the per-pixel arithmetic wants (integers
// chosen on the host, from the calibration blob's Q16.16 values).
struct CameraGeometry {
  int32_t focal_q4 = 0;     // focal length, 1/16 px; 16*100 .. 16*4000
  int32_t baseline_um = 0;  // baseline, micrometres; 10'000 .. 1'000'000
  int32_t cx_q4 = 0;        // principal point of the left camera, 1/16 px; 0 .. 16 * max width
  int32_t cy_q4 = 0;        // 0 .. 16 * max height
  Status Validate() const;
};

// Depth from a disparity (1/16 px, > 0): millimetres, rounded; 0 if d <= 0.
//   Z = round(focal_q4 * baseline_um / (d * 1000))
int32_t DepthMm(const CameraGeometry& g, int32_t disparity_q4);
// Disparity (1/16 px) of depth z_mm > 0, truncated (a depth band [z0, z1]
// is the disparity band [DisparityQ4(z1), DisparityQ4(z0)]).
int32_t DisparityQ4(const CameraGeometry& g, int32_t z_mm);
// Real-world size of `pixels` at depth z_mm: millimetres, rounded.
int32_t SizeMm(const CameraGeometry& g, int32_t pixels, int32_t z_mm);
// Pixels spanned by mm (may be negative) at depth z_mm, rounded (0 if
// z_mm <= 0): the inverse of SizeMm.
int32_t PixelsOfMm(const CameraGeometry& g, int32_t mm, int32_t z_mm);
// Camera-frame X (or Y) in millimetres of image coordinate coord_q4 (1/16 px)
// at depth z_mm, against the principal point's coordinate principal_q4
// (g.cx_q4 or g.cy_q4): (coord - principal) * Z / f, rounded.
int32_t CameraMm(const CameraGeometry& g, int32_t coord_q4, int32_t principal_q4, int32_t z_mm);

// A left-view disparity map (int16, 1/16 px; borrowed) and the value its
// producer writes where there is no match (stereo::kInvalidDisparity for the
// engine's matcher). Negative values are no match either.
struct DisparityView {
  ImageView<const int16_t> map;
  int16_t invalid = -1;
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
