// The calibration blob (BlobKind::kCalibration, payload version 1): the
// rectified stereo geometry the engine needs, in integers, and the two remap
// tables that rectify the cameras' images (engine/stereo/rectify.h). Made on
// the host by `hpe calib` from an SVS .ini (tools/calib/).
//
// Payload layout, all fields little-endian, 32-byte header then the tables:
//
//   offset size type  field
//        0    2 u16   width           image width in pixels, 1..kMaxImageWidth
//        2    2 u16   height          image height in pixels, 1..kMaxImageHeight
//                                     (input and rectified images have this size)
//        4    1 u8    flags           bit 0 kCalibFlagRectifiedInput: the camera
//                                     delivers rectified images; no tables follow.
//                                     bit 1 kCalibFlagSwapInputs: the camera sends
//                                     the left imager on the stream its driver
//                                     calls right: exchange the two input images
//                                     before rectification (RectifyStereo does).
//                                     Other bits must be 0.
//        5    1 u8    frac_bits       remap coordinate fraction bits, must be
//                                     kRemapFracBits (5)
//        6    2 u16   reserved        0
//        8    4 i32   focal_q16       rectified focal length f (pixels), Q16.16,
//                                     (0, 16384) px
//       12    4 i32   baseline_um     baseline B (micrometres), 1..10^7 (10 m)
//       16    4 i32   cx_left_q16     rectified principal point x of the left
//                                     camera (pixels), Q16.16, in [-width, 2*width]
//       20    4 i32   cy_q16          rectified principal point y (both cameras,
//                                     pixels), Q16.16, in [-height, 2*height]
//       24    4 i32   cx_right_q16    rectified principal point x of the right
//                                     camera, Q16.16, same range as cx_left. A
//                                     point at disparity d (pixels) lies at depth
//                                     Z = f * B / (d - (cx_left - cx_right)).
//       28    4 u32   table_bytes     bytes of EACH remap table: 0 when flag bit 0
//                                     is set, else exactly 4 * width * height
//       32    table_bytes             left camera's table  (rectify.h layout)
//  32 + t     table_bytes             right camera's table
//
// The payload size must be exactly 32 + 2 * table_bytes. Tables are in camera
// order (left, right) whatever the swap flag says. Remap entries need no
// validation: any int16 pair is a safe coordinate (out of image -> 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/core/blob.h"
#include "engine/core/geometry.h"
#include "engine/core/image_view.h"
#include "engine/core/refusal.h"
#include "engine/core/status.h"
#include "engine/stereo/rectify.h"

namespace hpe::stereo {

inline constexpr uint16_t kCalibrationPayloadVersion = 1;
inline constexpr size_t kCalibrationHeaderBytes = 32;
inline constexpr uint8_t kCalibFlagRectifiedInput = 1u << 0;
inline constexpr uint8_t kCalibFlagSwapInputs = 1u << 1;
inline constexpr uint8_t kCalibKnownFlags = kCalibFlagRectifiedInput | kCalibFlagSwapInputs;
inline constexpr int32_t kCalibMaxFocalQ16 = 16384 << 16;  // exclusive
inline constexpr int32_t kCalibMaxBaselineUm = 10000000;   // 10 m
// Largest payload this build accepts (two tables at the capacity).
inline constexpr size_t kMaxCalibrationPayloadBytes = kCalibrationHeaderBytes + 2 * kMaxRemapTableBytes;

// A parsed calibration. The tables view into the parsed bytes: keep the blob
// alive (and unchanged) as long as the Calibration is used.
struct Calibration {
  int32_t width = 0;
  int32_t height = 0;
  bool rectified_input = false;
  bool swap_inputs = false;
  int32_t focal_q16 = 0;     // pixels, Q16.16
  int32_t baseline_um = 0;   // micrometres
  int32_t cx_left_q16 = 0;   // pixels, Q16.16
  int32_t cy_q16 = 0;        // pixels, Q16.16
  int32_t cx_right_q16 = 0;  // pixels, Q16.16
  RemapTable left;           // empty when rectified_input
  RemapTable right;          // empty when rectified_input
};

// The camera geometry of a calibration in the stages' units (1/16 px,
// micrometres), rounded by the engine's rule from the Q16.16 values.
CameraGeometry GeometryOf(const Calibration& calibration);

// Parses a payload (the bytes after the blob header). Checks, in this order:
//   fewer than 32 bytes                                  -> kBlobTruncated
//   width/height 0                                       -> kMalformed
//   width/height above the build's capacity              -> kCapacityExceeded
//   unknown flag bits, frac_bits != 5, reserved != 0     -> kMalformed
//   focal, baseline or principal point out of range      -> kMalformed
//   table_bytes not 0 (rectified) / not 4*w*h (tables)   -> kMalformed
//   payload shorter than 32 + 2 * table_bytes            -> kBlobTruncated
//   payload longer than that                             -> kMalformed
// On failure *out is unchanged. Reads only inside `payload`.
// why (optional): the field refused, with its value and range (core/refusal.h).
Status ParseCalibrationPayload(std::span<const uint8_t> payload, Calibration* out, Refusal* why = nullptr);

// ParseBlob (kind kCalibration, payload version 1) then ParseCalibrationPayload.
Status ParseCalibrationBlob(std::span<const uint8_t> blob, Calibration* out, Refusal* why = nullptr);

// Rectifies a stereo pair as the calibration says. in_first / in_second are
// the camera's two streams in the driver's order; with swap_inputs they are
// exchanged first. Rectified input (no tables) is copied. All four views must
// have the calibration's size (kInvalidArgument otherwise); no heap, no float.
Status RectifyStereo(const Calibration& calib, ConstGrayView in_first, ConstGrayView in_second,
                     GrayView out_left, GrayView out_right);

// Rectifies the left camera's colour image through the left table (the
// camera the colour comes from is the rectified left one, after the swap);
// rectified input is copied. Both views of the calibration's size
// (kInvalidArgument otherwise).
Status RectifyColour(const Calibration& calib, ConstRgbView in_left, RgbView out_left);

}  // namespace hpe::stereo
