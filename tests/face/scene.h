// A small synthetic stereo scene for the face-stage tests: colour image and
// left-view disparity (1/16 px) of a room wall, optionally a person (skin
// head, dark hair, shirt torso), a skin-coloured hand nearer the camera and a
// wooden panel on the wall. Geometry: f = 400 px, B = 90 mm.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/image_view.h"
#include "engine/face/head_model.h"

namespace hpe::test {

struct Scene {
  static constexpr int kW = 320, kH = 240;
  std::vector<Rgb888> rgb = std::vector<Rgb888>(kW * kH);
  std::vector<int16_t> disp = std::vector<int16_t>(kW * kH, 0);
  face::FaceBox head;  // true head box (skin part)
  RgbView rgb_view() { return RgbView(rgb.data(), kW, kH); }
  ImageView<const int16_t> disp_view() const { return ImageView<const int16_t>(disp.data(), kW, kH); }
  static face::StereoGeometry Geometry() { return face::StereoGeometry{400 * 16, 90'000, 160 * 16, 120 * 16}; }
};

struct SceneOptions {
  bool person = true;
  bool hand = false;
  bool panel = false;
  int head_cx = 160, head_cy = 80;
  int z_mm = 1500;
};

inline int16_t DispQ4(int z_mm) { return static_cast<int16_t>((400 * 16 * 90'000) / (z_mm * 1000)); }

inline Scene MakeScene(const SceneOptions& o) {
  Scene s;
  const auto set = [&](int x, int y, Rgb888 c, int z) {
    if (x < 0 || y < 0 || x >= Scene::kW || y >= Scene::kH) return;
    s.rgb[static_cast<size_t>(y) * Scene::kW + x] = c;
    s.disp[static_cast<size_t>(y) * Scene::kW + x] = z > 0 ? DispQ4(z) : -1;
  };
  // Wall at 4 m: blue-gray with a deterministic texture.
  for (int y = 0; y < Scene::kH; ++y) {
    for (int x = 0; x < Scene::kW; ++x) {
      const uint8_t t = static_cast<uint8_t>(((x * 7 + y * 13) ^ (x * y)) & 31);
      set(x, y, Rgb888{static_cast<uint8_t>(90 + t), static_cast<uint8_t>(100 + t), static_cast<uint8_t>(130 + t)}, 4000);
    }
  }
  if (o.panel) {  // wooden panel on the wall: skin-like hue, 1 m x 0.6 m at 4 m
    for (int y = 20; y < 80; ++y) {
      for (int x = 10; x < 110; ++x) set(x, y, Rgb888{180, 120, 80}, 4000);
    }
  }
  const int z = o.z_mm;
  const int hw = 200 * 400 / z, hh = 260 * 400 / z;  // head size in px
  if (o.person) {
    // Torso: 0.45 m wide, from the chin down, shirt green.
    const int tw = 450 * 400 / z;
    for (int y = o.head_cy + hh / 2 + 4 * 400 / z; y < Scene::kH; ++y) {
      for (int x = o.head_cx - tw / 2; x < o.head_cx + tw / 2; ++x) set(x, y, Rgb888{40, 120, 60}, z + 100);
    }
    // Neck.
    for (int y = o.head_cy + hh / 2 - 2; y < o.head_cy + hh / 2 + 4 * 400 / z; ++y) {
      for (int x = o.head_cx - hw / 5; x < o.head_cx + hw / 5; ++x) set(x, y, Rgb888{150, 100, 80}, z + 50);
    }
    // Head: skin ellipse with small texture, dark hair on the top fifth.
    for (int y = o.head_cy - hh / 2; y <= o.head_cy + hh / 2; ++y) {
      for (int x = o.head_cx - hw / 2; x <= o.head_cx + hw / 2; ++x) {
        const int dx = x - o.head_cx, dy = y - o.head_cy;
        if (4 * dx * dx * hh * hh + 4 * dy * dy * hw * hw > hw * hw * hh * hh) continue;
        const uint8_t t = static_cast<uint8_t>((x * 3 + y * 5) & 7);
        if (y < o.head_cy - hh / 2 + hh / 5) {
          set(x, y, Rgb888{40, 30, 25}, z);
        } else {
          set(x, y, Rgb888{static_cast<uint8_t>(200 + t), static_cast<uint8_t>(140 + t), static_cast<uint8_t>(115 + t)}, z);
        }
      }
    }
    s.head = face::FaceBox{o.head_cx - hw / 2, o.head_cy - hh / 2 + hh / 5, hw + 1, hh - hh / 5 + 1};
  }
  if (o.hand) {  // a hand 9 x 10 cm at 1 m, beside the person
    for (int y = 130; y < 130 + 40; ++y) {
      for (int x = 250; x < 250 + 36; ++x) set(x, y, Rgb888{205, 142, 118}, 1000);
    }
  }
  return s;
}

}  // namespace hpe::test
