// SVS calibration files (.ini), as Videre's SVS engine writes them and keeps
// them in the camera (../shared/HAL-NOTES.md section 2). Host only.
//
// Grammar, as this parser reads it:
//   - the text ends at the first NUL byte, if any (the camera's 4 KB register
//     block is NUL-padded, HAL-NOTES section 1);
//   - line 1 starts "# SVS Engine v X.Y" with X.Y >= 2.1;
//   - lines starting with '#' or a space/tab, and blank lines, are skipped
//     (except the rows of a matrix, see below); "\r\n" line ends are accepted;
//   - "[name]" starts a section; names match case-insensitively; the sections
//     read are [image], [stereo], [external], [left camera], [right camera] and
//     [global]; another section is skipped with a warning; a section appearing
//     twice is an error;
//   - "key value" entries, one a line, key and value separated by spaces or
//     tabs; keys match case-insensitively; a known key takes exactly one finite
//     number; an unknown key is kept (SvsIni::unknown) with a warning;
//   - "proj" (3x4) and "rect" (3x3) take no value on their own line and are
//     followed by exactly their rows on the next 3 lines (leading whitespace
//     allowed, each row exactly 4 or 3 finite numbers).
// Required: [image] with width and height (integers 1..16384), [external],
// [left camera] and [right camera], each camera with f, Cx, Cy and proj, and
// rect unless [image] rectified is 1 (then rect defaults to the identity).
// Defaults (HAL-NOTES): fy = -1 (use f), kappa1..3 = tau1..2 = 0, alpha = 0,
// [stereo] frame = 1.0, [image] gamma = 0.85, rectified = 0, T/R = 0.
// Checks: f > 0; fy = -1 or > 0; pwidth/pheight, when given, 1..16384;
// no key twice in one section; entries before the first section are errors.
// Every error names the line: "line 12: [left camera] f: ...".
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace hpe::calib {

using Mat34 = std::array<std::array<double, 4>, 3>;
using Mat33 = std::array<std::array<double, 3>, 3>;

inline constexpr int kSvsMaxImageSide = 16384;
// Larger texts are refused before parsing (the camera keeps 4 KB).
inline constexpr size_t kSvsMaxFileBytes = 256 * 1024;

struct SvsCamera {
  double pwidth = 0, pheight = 0;  // sensor size in pixels (0: not given)
  double dpx = 0, dpy = 0, sx = 1;  // pixel pitch (mm), aspect
  double Cx = 0, Cy = 0;            // principal point (pixels)
  double f = 0;                     // focal length (pixels)
  double fy = -1;                   // vertical focal length (pixels); -1: same as f
  double alpha = 0;                 // skew (Bouguet's alpha_c: K[0][1] = alpha * f)
  double kappa1 = 0, kappa2 = 0, kappa3 = 0;  // radial distortion k1, k2, k3
  double tau1 = 0, tau2 = 0;                  // tangential distortion p1, p2
  Mat34 proj{};  // rectified projection P (pixels; right: P[0][3] = -f' * baseline mm)
  Mat33 rect{};  // rectifying rotation R (camera -> rectified)

  double FocalY() const { return fy == -1 ? f : fy; }
  friend bool operator==(const SvsCamera&, const SvsCamera&) = default;
};

struct SvsIni {
  std::string version = "4.0";  // "X.Y" after "# SVS Engine v"
  // [image]
  int width = 0, height = 0;
  bool rectified = false;
  std::map<std::string, double> image;   // every other numeric [image] key, lower case
  // [stereo]
  std::map<std::string, double> stereo;  // lower-case key -> value (ndisp, corrxsize, ...)
  // [external]: the right camera relative to the left (mm, radians)
  double Tx = 0, Ty = 0, Tz = 0, Rx = 0, Ry = 0, Rz = 0;
  SvsCamera left, right;
  // [global]
  bool has_global = false;
  double GTx = 0, GTy = 0, GTz = 0, GRx = 0, GRy = 0, GRz = 0;
  // "section/key" -> raw value text, for keys this parser does not know.
  std::map<std::string, std::string> unknown;

  friend bool operator==(const SvsIni&, const SvsIni&) = default;
};

// Parses `text`. False with *error = "line N: ..." on the first problem (out
// is then unspecified). Warnings (unknown sections and keys) go to *warnings
// when it is not null. Never throws, never reads outside `text`.
bool ParseSvsIni(const std::string& text, SvsIni* out, std::string* error,
                 std::vector<std::string>* warnings = nullptr);

// Reads the file and parses it; errors are prefixed with the path.
bool ReadSvsIni(const std::string& path, SvsIni* out, std::string* error,
                std::vector<std::string>* warnings = nullptr);

// The .ini text of `ini`, in SVS's layout (numbers in shortest round-trip
// form, so ParseSvsIni(WriteSvsIni(x)) == x). Unknown keys are not written.
std::string WriteSvsIni(const SvsIni& ini);

// ExampleSvsIni() (tools/lib/calib/remap.h) makes a realistic file.

}  // namespace hpe::calib
