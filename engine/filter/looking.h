// Does the person look at the robot? From the filtered pan and tilt and the
// head's position: the direction the face points must lie within a cone
// around the line from the head to the camera, so a head off to the side has
// to turn toward the camera (issue 11, "Looking at the robot").
//
// Geometry (README "Angle convention", tools/synth/synth_math.h HeadRotation):
// camera frame x right, y down, z forward, millimetres. The face of a head
// with angles (pan, tilt) points along
//     d = (sin pan cos tilt, -sin tilt, -cos pan cos tilt)
// (roll turns the face about d and does not matter). The head at h = (x, y, z)
// sees the camera along -h. The off-axis angle is the angle between d and -h,
// atan2(|d x -h|, d . -h), 0..180 degrees. A head 1 m to the right at 2 m
// looks at the camera with pan = -atan(0.5) = -26.6 degrees, tilt 0.
//
// Decision with hysteresis and a minimum duration:
//   looking  -> not looking  when the angle is above cone + exit_margin (or
//                            there is no pose) for min_frames frames in a row;
//   not looking -> looking   when the angle is at most cone for min_frames
//                            frames in a row.
// The flag starts false.
//
// Integers only: sin/cos/atan2 from angle_math.h (error below 0.001 degree).
#pragma once

#include <cstdint>

#include "engine/core/fixed_point.h"
#include "engine/core/status.h"

namespace hpe::filter {

struct LookingParams {
  // Half-angle of the cone, degrees Q24.8. 1 .. 90 * 256. Default 15 degrees.
  int32_t cone_deg_q8 = 15 * 256;
  // Hysteresis: the flag drops only above cone + exit_margin, degrees Q24.8.
  // 0 .. 30 * 256. Default 5 degrees.
  int32_t exit_margin_deg_q8 = 5 * 256;
  // Frames in a row the new decision must hold before the flag changes.
  // 1 .. 1000 (1 = change at once). Default 3 (0.2 s at 15 frames/s).
  int32_t min_frames = 3;
  Status Validate() const;
};

// A head with a pose: filtered pan and tilt (degrees Q8.8) and the head centre
// in the camera frame (mm; z_mm > 0, |x_mm|, |y_mm|, z_mm <= 100'000, larger
// values are clamped).
struct GazeInput {
  AngleQ8 pan;
  AngleQ8 tilt;
  int32_t x_mm = 0;
  int32_t y_mm = 0;
  int32_t z_mm = 1;
};

// The angle between the face direction and the line from the head to the
// camera, degrees Q24.8 in [0, 180 * 256]. A head with z_mm <= 0 (behind or in
// the camera plane) gives 180 degrees (never looking).
int32_t OffAxisDegQ8(const GazeInput& in);

class LookingDetector {
 public:
  Status Init(const LookingParams& params);

  // One frame with a pose; returns the flag after this frame. Before a
  // successful Init: false and nothing changes.
  bool Update(const GazeInput& in);
  // One frame without a pose (no head, no angles): counts as "not looking".
  bool UpdateNoPose();
  void Reset();

  bool looking() const { return looking_; }
  // The last frame's off-axis angle (degrees Q24.8); 180 * 256 after a frame
  // without a pose.
  int32_t last_off_axis_deg_q8() const { return last_off_axis_; }

 private:
  bool Decide(bool inside_enter, bool inside_exit);

  LookingParams params_;
  bool initialised_ = false;
  bool looking_ = false;
  int32_t pending_ = 0;  // consecutive frames whose decision differs from looking_
  int32_t last_off_axis_ = 180 * 256;
};

}  // namespace hpe::filter
