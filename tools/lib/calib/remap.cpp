#include "tools/lib/calib/remap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Dense>

#include "engine/core/byte_io.h"
#include "engine/stereo/calibration.h"
#include "engine/stereo/rectify.h"

namespace hpe::calib {
namespace {

// The geometry in Eigen's types (Debian's libeigen3-dev): transposes, cross
// products, norms and scaling are Eigen's. What rounds differently in Eigen
// stays written out in the order it always had, so every calibration blob and
// `hpe calib --write-example` keep their bytes: the matrix products (Eigen's
// 3x3 product changed the example's rectification in the 17th digit), the
// 3x3 inverse (cofactors divided by the determinant, expanded along the first
// row; Eigen multiplies by 1/det and expands along the first column) and
// Rodrigues' formula.
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// r(i, j) = sum over k = 0, 1, 2 of a(i, k) b(k, j), summed in that order.
Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 r = Mat3::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r(i, j) += a(i, k) * b(k, j);
  return r;
}

Vec3 Mul(const Mat3& a, const Vec3& v) {
  Vec3 r = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r(i) += a(i, k) * v(k);
  return r;
}

Mat3 ToEigen(const Mat33& a) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a[i][j];
  return r;
}

Mat33 FromEigen(const Mat3& a) {
  Mat33 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a(i, j);
  return r;
}

bool Invert(const Mat3& m, Mat3* inv) {
  const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  if (!std::isfinite(det) || std::fabs(det) < 1e-12) return false;
  Mat3& r = *inv;
  r(0, 0) = (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) / det;
  r(0, 1) = (m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2)) / det;
  r(0, 2) = (m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1)) / det;
  r(1, 0) = (m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2)) / det;
  r(1, 1) = (m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)) / det;
  r(1, 2) = (m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2)) / det;
  r(2, 0) = (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0)) / det;
  r(2, 1) = (m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1)) / det;
  r(2, 2) = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) / det;
  return true;
}

// R = cos(th) I + (1 - cos(th)) k k^T + sin(th) [k]x, k = om / th.
Mat3 Rodrigues(const Vec3& om) {
  const double th = om.norm();
  if (th < 1e-15) return Mat3::Identity();
  const Vec3 k = om / th;
  const double c = std::cos(th), s = std::sin(th), t = 1 - c;
  Mat3 kx;
  kx << 0, -k(2), k(1), k(2), 0, -k(0), -k(1), k(0), 0;
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = (i == j ? c : 0) + t * k(i) * k(j) + s * kx(i, j);
  return r;
}

void PutLe16(uint8_t* p, int16_t v) {
  const uint16_t u = static_cast<uint16_t>(v);
  p[0] = static_cast<uint8_t>(u);
  p[1] = static_cast<uint8_t>(u >> 8);
}

int16_t ToQ5(float s) {
  if (std::isnan(s)) return stereo::kRemapOutside;
  const double q = std::round(static_cast<double>(s) * stereo::kRemapOne);
  // -32768 is kept for "outside"; far-away points saturate (outside any image anyway).
  return static_cast<int16_t>(std::clamp(q, -32767.0, 32767.0));
}

bool ToFixed(double v, double scale, int64_t lo, int64_t hi, int32_t* out) {
  const double q = std::round(v * scale);
  if (!std::isfinite(q) || q < static_cast<double>(lo) || q > static_cast<double>(hi)) return false;
  *out = static_cast<int32_t>(q);
  return true;
}

}  // namespace

CameraModel CameraFromSvs(const SvsCamera& c) {
  CameraModel m;
  m.fx = c.f;
  m.fy = c.FocalY();
  m.skew = c.alpha * c.f;
  m.cx = c.Cx;
  m.cy = c.Cy;
  m.k1 = c.kappa1;
  m.k2 = c.kappa2;
  m.k3 = c.kappa3;
  m.p1 = c.tau1;
  m.p2 = c.tau2;
  m.R = c.rect;
  m.P = c.proj;
  return m;
}

bool RectifiedToSource(const CameraModel& cam, double u, double v, double* sx, double* sy) {
  Mat3 p33;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p33(i, j) = cam.P[i][j];
  Mat3 pinv;
  if (!Invert(p33, &pinv)) return false;
  const Vec3 ray = Mul(Mat3(ToEigen(cam.R).transpose()), Mul(pinv, Vec3(u, v, 1.0)));
  if (!(ray(2) > 0)) return false;
  const double x = ray(0) / ray(2), y = ray(1) / ray(2);
  const double x2 = x * x, y2 = y * y, r2 = x2 + y2, xy = x * y;
  const double radial = 1 + r2 * (cam.k1 + r2 * (cam.k2 + r2 * cam.k3));
  const double xd = x * radial + 2 * cam.p1 * xy + cam.p2 * (r2 + 2 * x2);
  const double yd = y * radial + cam.p1 * (r2 + 2 * y2) + 2 * cam.p2 * xy;
  *sx = cam.fx * xd + cam.skew * yd + cam.cx;
  *sy = cam.fy * yd + cam.cy;
  return std::isfinite(*sx) && std::isfinite(*sy);
}

FloatMap MakeFloatMap(const CameraModel& cam, int width, int height) {
  FloatMap m;
  m.width = width;
  m.height = height;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  m.x.assign(n, std::numeric_limits<float>::quiet_NaN());
  m.y.assign(n, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double sx = 0, sy = 0;
      if (RectifiedToSource(cam, u, v, &sx, &sy)) {
        const size_t i = static_cast<size_t>(v) * width + u;
        m.x[i] = static_cast<float>(sx);
        m.y[i] = static_cast<float>(sy);
      }
    }
  }
  return m;
}

std::vector<uint8_t> QuantizeMap(const FloatMap& map) {
  const size_t n = static_cast<size_t>(map.width) * static_cast<size_t>(map.height);
  std::vector<uint8_t> t(n * stereo::kRemapEntryBytes);
  for (size_t i = 0; i < n; ++i) {
    int16_t qx = ToQ5(map.x[i]), qy = ToQ5(map.y[i]);
    if (qx == stereo::kRemapOutside || qy == stereo::kRemapOutside) qx = qy = stereo::kRemapOutside;
    PutLe16(&t[4 * i], qx);
    PutLe16(&t[4 * i + 2], qy);
  }
  return t;
}

std::vector<uint8_t> IdentityTable(int width, int height) {
  std::vector<uint8_t> t(static_cast<size_t>(width) * height * stereo::kRemapEntryBytes);
  size_t i = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x, i += 4) {
      PutLe16(&t[i], static_cast<int16_t>(x * stereo::kRemapOne));
      PutLe16(&t[i + 2], static_cast<int16_t>(y * stereo::kRemapOne));
    }
  }
  return t;
}

bool BuildCalibration(const SvsIni& ini, bool swap_inputs, int max_width, int max_height,
                      CalibrationPayload* out, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (ini.width > max_width || ini.height > max_height) {
    return fail("image " + std::to_string(ini.width) + "x" + std::to_string(ini.height) +
                " is larger than the engine's capacity " + std::to_string(max_width) + "x" +
                std::to_string(max_height));
  }
  const Mat34& pl = ini.left.proj;
  const Mat34& pr = ini.right.proj;
  CalibrationPayload p;
  p.width = ini.width;
  p.height = ini.height;
  p.rectified_input = ini.rectified;
  p.swap_inputs = swap_inputs;
  p.focal_px = pl[0][0];
  p.cx_left = pl[0][2];
  p.cy = pl[1][2];
  p.cx_right = pr[0][2];
  if (pr[0][3] != 0) {
    p.baseline_mm = -pr[0][3] / pr[0][0];
  } else if (ini.rectified) {
    p.baseline_mm = -ini.Tx;
  } else {
    return fail("[right camera] proj[0][3] is 0: it must be -f * baseline (mm)");
  }
  if (!(p.baseline_mm > 0)) {
    return fail("baseline " + std::to_string(p.baseline_mm) +
                " mm is not positive ([right camera] proj[0][3] must be -f * baseline): "
                "are the left and right cameras exchanged in the file?");
  }
  if (std::fabs(pl[0][0] - pr[0][0]) > 1e-3 * pl[0][0] || std::fabs(pl[1][2] - pr[1][2]) > 0.5) {
    return fail("the left and right proj matrices are not a rectified pair (f " + std::to_string(pl[0][0]) +
                " vs " + std::to_string(pr[0][0]) + ", Cy " + std::to_string(pl[1][2]) + " vs " +
                std::to_string(pr[1][2]) + ")");
  }
  const auto in_range = [](double c, int size) { return c >= -size && c <= 2.0 * size; };
  if (!in_range(p.cx_left, p.width) || !in_range(p.cx_right, p.width) || !in_range(p.cy, p.height)) {
    return fail("the rectified principal point (" + std::to_string(p.cx_left) + ", " + std::to_string(p.cy) +
                ") is far outside the " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                " image: do [image] width and height match the calibration?");
  }
  if (!(p.focal_px > 0 && p.focal_px < 16384) || !(p.baseline_mm <= 10000)) {
    return fail("focal length " + std::to_string(p.focal_px) + " px or baseline " +
                std::to_string(p.baseline_mm) + " mm outside the blob's range (0..16384 px, 0..10000 mm)");
  }
  if (!p.rectified_input) {
    // A rectified view must come mostly from inside the camera's image: a
    // calibration whose maps leave most of it outside (a distortion or a
    // rotation far too large, the wrong image size) is not this camera's.
    const auto inside_percent = [&](const FloatMap& m) {
      size_t in = 0;
      for (size_t i = 0; i < m.x.size(); ++i) {
        in += m.x[i] >= 0 && m.x[i] <= p.width - 1 && m.y[i] >= 0 && m.y[i] <= p.height - 1;
      }
      return m.x.empty() ? 0.0 : 100.0 * static_cast<double>(in) / static_cast<double>(m.x.size());
    };
    const FloatMap maps[2] = {MakeFloatMap(CameraFromSvs(ini.left), p.width, p.height),
                              MakeFloatMap(CameraFromSvs(ini.right), p.width, p.height)};
    for (int k = 0; k < 2; ++k) {
      const double in = inside_percent(maps[k]);
      const SvsCamera& cam = k == 0 ? ini.left : ini.right;
      if (in < 50.0) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "the %s rectified image comes only %.1f %% from inside the %dx%d camera image (f %g, "
                      "Cx %g, Cy %g, kappa1 %g, kappa2 %g): not a calibration of this camera",
                      k == 0 ? "left" : "right", in, p.width, p.height, cam.f, cam.Cx, cam.Cy, cam.kappa1,
                      cam.kappa2);
        return fail(b);
      }
    }
    p.left_table = QuantizeMap(maps[0]);
    p.right_table = QuantizeMap(maps[1]);
  }
  *out = std::move(p);
  return true;
}

std::vector<uint8_t> EncodeCalibrationPayload(const CalibrationPayload& p) {
  int32_t focal = 0, baseline = 0, cxl = 0, cy = 0, cxr = 0;
  if (p.width <= 0 || p.height <= 0 || p.width > 65535 || p.height > 65535) return {};
  if (!ToFixed(p.focal_px, 65536.0, 1, stereo::kCalibMaxFocalQ16 - 1, &focal) ||
      !ToFixed(p.baseline_mm, 1000.0, 1, stereo::kCalibMaxBaselineUm, &baseline) ||
      !ToFixed(p.cx_left, 65536.0, INT32_MIN, INT32_MAX, &cxl) ||
      !ToFixed(p.cy, 65536.0, INT32_MIN, INT32_MAX, &cy) ||
      !ToFixed(p.cx_right, 65536.0, INT32_MIN, INT32_MAX, &cxr)) {
    return {};
  }
  const size_t table = p.rectified_input ? 0 : stereo::kRemapEntryBytes * static_cast<size_t>(p.width) * p.height;
  if (p.left_table.size() != table || p.right_table.size() != table) return {};
  std::vector<uint8_t> out(stereo::kCalibrationHeaderBytes + 2 * table);
  ByteWriter w(out);
  w.U16(static_cast<uint16_t>(p.width));
  w.U16(static_cast<uint16_t>(p.height));
  w.U8(static_cast<uint8_t>((p.rectified_input ? stereo::kCalibFlagRectifiedInput : 0) |
                            (p.swap_inputs ? stereo::kCalibFlagSwapInputs : 0)));
  w.U8(stereo::kRemapFracBits);
  w.U16(0);
  w.I32(focal);
  w.I32(baseline);
  w.I32(cxl);
  w.I32(cy);
  w.I32(cxr);
  w.U32(static_cast<uint32_t>(table));
  w.Bytes(p.left_table);
  w.Bytes(p.right_table);
  if (!w.ok() || w.position() != out.size()) return {};
  return out;
}

void RectifyFromExtrinsics(SvsIni* ini) {
  const Vec3 om(ini->Rx, ini->Ry, ini->Rz);
  const Vec3 T(ini->Tx, ini->Ty, ini->Tz);
  const Mat3 r_r = Rodrigues(-0.5 * om);
  const Vec3 t = Mul(r_r, T);
  const int idx = std::fabs(t(0)) > std::fabs(t(1)) ? 0 : 1;
  const double c = t(idx);
  const double nt = t.norm();
  Vec3 uu = Vec3::Zero();
  uu(idx) = c > 0 ? 1 : -1;
  Vec3 ww = t.cross(uu);
  const double nw = ww.norm();
  if (nw > 0 && nt > 0) ww *= std::acos(std::min(1.0, std::fabs(c) / nt)) / nw;
  const Mat3 wR = Rodrigues(ww);
  const Mat33 R1 = FromEigen(Mul(wR, Mat3(r_r.transpose())));
  const Mat33 R2 = FromEigen(Mul(wR, r_r));
  const Vec3 t2 = Mul(ToEigen(R2), T);
  const double fc = std::min(ini->left.FocalY(), ini->right.FocalY());
  const double cx = 0.5 * (ini->left.Cx + ini->right.Cx);
  const double cy = 0.5 * (ini->left.Cy + ini->right.Cy);
  ini->left.rect = R1;
  ini->right.rect = R2;
  ini->left.proj = Mat34{{{fc, 0, cx, 0}, {0, fc, cy, 0}, {0, 0, 1, 0}}};
  ini->right.proj = Mat34{{{fc, 0, cx, 0}, {0, fc, cy, 0}, {0, 0, 1, 0}}};
  ini->right.proj[idx][3] = t2(idx) * fc;
}

bool ScaleSvsIni(SvsIni* ini, int width, int height) {
  if (width < 1 || height < 1 || width > kSvsMaxImageSide || height > kSvsMaxImageSide) return false;
  const double sx = static_cast<double>(width) / ini->width, sy = static_cast<double>(height) / ini->height;
  const auto centre = [](double c, double s) { return s * (c + 0.5) - 0.5; };
  for (SvsCamera* c : {&ini->left, &ini->right}) {
    const double fy = c->FocalY();
    c->f *= sx;
    c->fy = fy * sy;
    c->Cx = centre(c->Cx, sx);
    c->Cy = centre(c->Cy, sy);
    if (c->pwidth != 0) c->pwidth = std::max(1.0, std::round(c->pwidth * sx));
    if (c->pheight != 0) c->pheight = std::max(1.0, std::round(c->pheight * sy));
    // Every pixel coordinate maps by u' = s u + (s - 1) / 2: P' = S P with
    // S = [sx 0 (sx-1)/2; 0 sy (sy-1)/2; 0 0 1].
    for (int k = 0; k < 4; ++k) {
      c->proj[0][k] = sx * c->proj[0][k] + (sx - 1) * 0.5 * c->proj[2][k];
      c->proj[1][k] = sy * c->proj[1][k] + (sy - 1) * 0.5 * c->proj[2][k];
    }
  }
  ini->width = width;
  ini->height = height;
  return true;
}

SvsIni ExampleSvsIni() {
  SvsIni ini;
  ini.version = "4.4";
  ini.width = 640;
  ini.height = 480;
  ini.rectified = false;
  ini.image = {{"max_linelen", 640}, {"max_lines", 480}, {"linelen", 640}, {"lines", 480},
               {"decimation", 1},    {"binning", 1},     {"gamma", 0.85},  {"color", 0},
               {"have_rect", 1},     {"gain", 30},       {"exposure", 80}};
  ini.stereo = {{"convx", 7},        {"convy", 7},        {"corrxsize", 11}, {"corrysize", 11},
                {"thresh", 12},      {"unique", 10},      {"lr", 1},         {"specklediff", 8},
                {"specklesize", 100}, {"ndisp", 64},      {"dpp", 16},       {"offx", 0},
                {"offy", 0},         {"frame", 1}};
  ini.Tx = -89.12;
  ini.Ty = 0.153;
  ini.Tz = -0.347;
  ini.Rx = 0.0021;
  ini.Ry = -0.0043;
  ini.Rz = 0.0012;
  SvsCamera& l = ini.left;
  l.pwidth = 640;
  l.pheight = 480;
  l.dpx = l.dpy = 0.006;
  l.sx = 1;
  l.Cx = 318.42;
  l.Cy = 241.73;
  l.f = 514.86;
  l.fy = 515.31;
  l.kappa1 = -0.1623;
  l.kappa2 = 0.1514;
  l.tau1 = 0.00041;
  l.tau2 = -0.00027;
  SvsCamera& r = ini.right;
  r = l;
  r.Cx = 322.07;
  r.Cy = 238.91;
  r.f = 516.12;
  r.fy = 516.44;
  r.kappa1 = -0.1581;
  r.kappa2 = 0.1472;
  r.tau1 = -0.00019;
  r.tau2 = 0.00012;
  RectifyFromExtrinsics(&ini);
  return ini;
}

}  // namespace hpe::calib
