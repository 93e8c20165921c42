// A small synthetic stereo scene for the face-stage tests: colour image and
// left-view disparity (1/16 px) of a room wall, optionally a person (skin
// head, dark hair, shirt torso), a skin-coloured hand nearer the camera and a
// wooden panel on the wall. Geometry: f = 400 px at 320x240 (800 at 640x480),
// B = 90 mm; all sizes scale with the image.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/image_view.h"
#include "engine/face/head_model.h"

namespace hpe::test {

struct Scene {
  int kW = 320, kH = 240, k = 1;  // size and scale (1 = 320x240, 2 = 640x480)
  std::vector<Rgb888> rgb;
  std::vector<int16_t> disp;
  Rect head;       // true head box (skin part)
  Rect head_full;  // the whole head: crown (hair) to chin
  RgbView rgb_view() { return RgbView(rgb.data(), kW, kH); }
  ImageView<const int16_t> disp_view() const { return ImageView<const int16_t>(disp.data(), kW, kH); }
  DisparityView disparity() const { return DisparityView{disp_view(), -1}; }
  CameraGeometry geometry() const {
    return CameraGeometry{400 * 16 * k, 90'000, 160 * 16 * k, 120 * 16 * k};
  }
  static CameraGeometry Geometry() { return CameraGeometry{400 * 16, 90'000, 160 * 16, 120 * 16}; }
};

struct SceneOptions {
  bool person = true;
  bool hand = false;
  bool panel = false;
  int head_cx = 160, head_cy = 80;  // at 320x240
  int z_mm = 1500;
  int scale = 1;  // 2: 640x480
  // What real people have (issue 16): a bare neck this long (mm) between the
  // chin and the shirt, a V of skin in an open collar, a beard over the lower
  // quarter of the face, the neck in the shirt's colour (a turtleneck), no
  // hair (bald).
  int neck_mm = 4;
  bool open_collar = false;
  bool beard = false;
  bool turtleneck = false;
  bool bald = false;
};

inline int16_t DispQ4(int z_mm, int k = 1) { return static_cast<int16_t>((400 * 16 * k * 90'000) / (z_mm * 1000)); }

inline Scene MakeScene(const SceneOptions& in) {
  Scene s;
  const int k = in.scale;
  s.k = k;
  s.kW = 320 * k;
  s.kH = 240 * k;
  s.rgb.assign(static_cast<size_t>(s.kW) * s.kH, Rgb888{});
  s.disp.assign(static_cast<size_t>(s.kW) * s.kH, 0);
  SceneOptions o = in;
  o.head_cx *= k;
  o.head_cy *= k;
  const auto set = [&](int x, int y, Rgb888 c, int z) {
    if (x < 0 || y < 0 || x >= s.kW || y >= s.kH) return;
    s.rgb[static_cast<size_t>(y) * s.kW + x] = c;
    s.disp[static_cast<size_t>(y) * s.kW + x] = z > 0 ? DispQ4(z, k) : -1;
  };
  // Wall at 4 m: blue-gray with a deterministic texture.
  for (int y = 0; y < s.kH; ++y) {
    for (int x = 0; x < s.kW; ++x) {
      const uint8_t t = static_cast<uint8_t>(((x * 7 + y * 13) ^ (x * y)) & 31);
      set(x, y, Rgb888{static_cast<uint8_t>(90 + t), static_cast<uint8_t>(100 + t), static_cast<uint8_t>(130 + t)}, 4000);
    }
  }
  if (o.panel) {  // wooden panel on the wall: skin-like hue, 1 m x 0.6 m at 4 m
    for (int y = 20 * k; y < 80 * k; ++y) {
      for (int x = 10 * k; x < 110 * k; ++x) set(x, y, Rgb888{180, 120, 80}, 4000);
    }
  }
  const int z = o.z_mm;
  const int f = 400 * k;
  const int hw = 200 * f / z, hh = 260 * f / z;  // head size in px
  if (o.person) {
    // Torso: 0.45 m wide, from the neck down, shirt green.
    const int tw = 450 * f / z;
    const int torso_y = o.head_cy + hh / 2 + o.neck_mm * f / z;
    const Rgb888 shirt{40, 120, 60}, neck_skin{150, 100, 80};
    for (int y = torso_y; y < s.kH; ++y) {
      for (int x = o.head_cx - tw / 2; x < o.head_cx + tw / 2; ++x) set(x, y, shirt, z + 100);
    }
    if (o.open_collar) {  // a V of skin 140 mm wide at the top and 150 mm deep
      const int depth = 150 * f / z, half = 70 * f / z;
      for (int y = torso_y; y < torso_y + depth && y < s.kH; ++y) {
        const int hwv = half * (torso_y + depth - y) / depth;
        for (int x = o.head_cx - hwv; x <= o.head_cx + hwv; ++x) set(x, y, neck_skin, z + 90);
      }
    }
    // Neck.
    for (int y = o.head_cy + hh / 2 - 2; y < torso_y; ++y) {
      for (int x = o.head_cx - hw / 5; x < o.head_cx + hw / 5; ++x) set(x, y, o.turtleneck ? shirt : neck_skin, z + 50);
    }
    // Head: skin ellipse with small texture, dark hair on the top fifth.
    for (int y = o.head_cy - hh / 2; y <= o.head_cy + hh / 2; ++y) {
      for (int x = o.head_cx - hw / 2; x <= o.head_cx + hw / 2; ++x) {
        const int64_t dx = x - o.head_cx, dy = y - o.head_cy, a = hw, b = hh;  // near heads overflow int
        if (4 * dx * dx * b * b + 4 * dy * dy * a * a > a * a * b * b) continue;
        const uint8_t t = static_cast<uint8_t>((x * 3 + y * 5) & 7);
        if ((!o.bald && y < o.head_cy - hh / 2 + hh / 5) || (o.beard && y > o.head_cy + hh / 4)) {
          set(x, y, Rgb888{40, 30, 25}, z);
        } else {
          set(x, y, Rgb888{static_cast<uint8_t>(200 + t), static_cast<uint8_t>(140 + t), static_cast<uint8_t>(115 + t)}, z);
        }
      }
    }
    s.head = Rect{o.head_cx - hw / 2, o.head_cy - hh / 2 + hh / 5, hw + 1, hh - hh / 5 + 1};
    s.head_full = Rect{o.head_cx - hw / 2, o.head_cy - hh / 2, hw + 1, hh + 1};
  }
  if (o.hand) {  // a hand 9 x 10 cm at 1 m, beside the person
    for (int y = 130 * k; y < (130 + 40) * k; ++y) {
      for (int x = 250 * k; x < (250 + 36) * k; ++x) set(x, y, Rgb888{205, 142, 118}, 1000);
    }
  }
  return s;
}

}  // namespace hpe::test
