// Host side of rectification (float, then converted once to integers): the
// undistort-rectify maps of an SVS calibration, their Q11.5 remap tables
// (engine/stereo/rectify.h) and the calibration blob payload
// (engine/stereo/calibration.h).
//
// Camera model (as ROS and OpenCV read an SVS file, HAL-NOTES section 2):
//   K = [f  alpha*f  Cx; 0 fy Cy; 0 0 1]   (fy = f when the file says -1)
//   distortion (k1, k2, p1, p2, k3) = (kappa1, kappa2, tau1, tau2, kappa3):
//     r2 = x^2 + y^2, radial = 1 + k1 r2 + k2 r2^2 + k3 r2^3,
//     xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2),
//     yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y
//   R = rect (camera -> rectified), P = proj (rectified camera matrix).
// Map: for every rectified pixel (u, v): ray = R^T P33^-1 (u, v, 1); (x, y) =
// ray / ray.z (ray.z <= 0: no source pixel); distort; source = K (xd, yd, 1).
// This is cv::initUndistortRectifyMap's map.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/lib/calib/svs_ini.h"

namespace hpe::calib {

struct CameraModel {
  double fx = 0, fy = 0, skew = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  Mat33 R{};  // rect
  Mat34 P{};  // proj
};

CameraModel CameraFromSvs(const SvsCamera& c);

// Source pixel (sx, sy) of rectified pixel (u, v); false when the ray points
// behind the camera or P's 3x3 part is singular.
bool RectifiedToSource(const CameraModel& cam, double u, double v, double* sx, double* sy);

// Float maps: source coordinates per rectified pixel, row-major; NaN where
// there is no source pixel.
struct FloatMap {
  int width = 0, height = 0;
  std::vector<float> x, y;
};
FloatMap MakeFloatMap(const CameraModel& cam, int width, int height);

// Q11.5 table bytes (rectify.h layout): round(32 * s) saturated to int16,
// kRemapOutside for NaN.
std::vector<uint8_t> QuantizeMap(const FloatMap& map);
// The identity table of a width x height image.
std::vector<uint8_t> IdentityTable(int width, int height);

// The calibration payload's fields (calibration.h), as real numbers before
// conversion, plus the table bytes.
struct CalibrationPayload {
  int width = 0, height = 0;
  bool rectified_input = false;
  bool swap_inputs = false;
  double focal_px = 0;
  double baseline_mm = 0;
  double cx_left = 0, cy = 0, cx_right = 0;
  std::vector<uint8_t> left_table, right_table;  // empty when rectified_input
};

// From a parsed .ini: geometry from the left proj (f, Cx, Cy) and the right
// proj (Cx', baseline = -P'[0][3] / P'[0][0]); for rectified files without a
// usable right proj, baseline = -Tx. Refuses (false, *error) sizes above the
// engine capacity (max_width x max_height), non-positive baselines, and
// proj pairs that are not a rectified pair (f or cy differ).
bool BuildCalibration(const SvsIni& ini, bool swap_inputs, int max_width, int max_height,
                      CalibrationPayload* out, std::string* error);

// The payload bytes (calibration.h layout, payload version 1). Empty if a
// value does not fit its field.
std::vector<uint8_t> EncodeCalibrationPayload(const CalibrationPayload& p);

// Fills both cameras' rect and proj from their intrinsics and [external]
// (T = (Tx, Ty, Tz) mm and the Rodrigues vector (Rx, Ry, Rz) rad of the right
// camera relative to the left: X_right = R X_left + T), by Bouguet's method
// as cv::stereoRectify does (zero disparity at infinity: both projs share f,
// Cx, Cy; the new f is the smaller of the cameras' fy).
void RectifyFromExtrinsics(SvsIni* ini);

// The same cameras at another image size (the board runs at 320x240 with a
// 640x480 calibration, say): f, fy, Cx, Cy, pwidth, pheight and the first two
// rows of proj scale by new/old size per axis, with pixel centres kept
// (c' = s (c + 0.5) - 0.5, exact for binning); distortion is normalised and
// does not change. False if the size is not 1..16384.
bool ScaleSvsIni(SvsIni* ini, int width, int height);

// A plausible 640x480 Videre head (HAL-NOTES section 2 typical values): f
// about 515 px, baseline 89 mm, kappa1 -0.16, kappa2 0.15, a small relative
// rotation, rect and proj from RectifyFromExtrinsics. For tests, fuzz seeds
// and `hpe synth`.
SvsIni ExampleSvsIni();

}  // namespace hpe::calib
