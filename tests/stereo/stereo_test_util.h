// Synthetic scenes for the stereo tests.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/prng.h"
#include "engine/stereo/stereo_matcher.h"

namespace hpe::stereo::test {

struct Pair {
  int w = 0, h = 0;
  std::vector<uint8_t> left, right;
  ConstGrayView lv() const { return ConstGrayView(left.data(), w, h); }
  ConstGrayView rv() const { return ConstGrayView(right.data(), w, h); }
};

// Random texture, box-smoothed over 2x2 so it is not pure noise.
inline std::vector<uint8_t> Texture(int w, int h, uint64_t seed) {
  Pcg32 rng(seed);
  std::vector<uint8_t> raw(static_cast<size_t>(w + 1) * (h + 1));
  for (auto& v : raw) v = static_cast<uint8_t>(rng.NextBelow(256));
  std::vector<uint8_t> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int s = raw[y * (w + 1) + x] + raw[y * (w + 1) + x + 1] + raw[(y + 1) * (w + 1) + x] +
                    raw[(y + 1) * (w + 1) + x + 1];
      out[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(s / 4);
    }
  }
  return out;
}

// Fronto-parallel plane at integer disparity d: right(x) = left(x + d).
inline Pair ShiftedPair(int w, int h, int d, uint64_t seed) {
  Pair p;
  p.w = w;
  p.h = h;
  const std::vector<uint8_t> tex = Texture(w + d, h, seed);
  p.left.resize(static_cast<size_t>(w) * h);
  p.right.resize(static_cast<size_t>(w) * h);
  // left(x) = tex(x), right(x) = tex(x + d): right(x - d) = left(x).
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      p.left[static_cast<size_t>(y) * w + x] = tex[static_cast<size_t>(y) * (w + d) + x];
      p.right[static_cast<size_t>(y) * w + x] = tex[static_cast<size_t>(y) * (w + d) + x + d];
    }
  }
  return p;
}

// A textured square [sx0, sx1] x [sy0, sy1] at disparity dfg over a textured
// background at disparity dbg (< dfg). Background pixels x in
// [sx0 - (dfg - dbg), sx0 - 1] of those rows are occluded in the right view.
inline Pair OcclusionPair(int w, int h, int dbg, int dfg, int sx0, int sx1, int sy0, int sy1) {
  Pair p;
  p.w = w;
  p.h = h;
  const int tw = w + dfg;
  const std::vector<uint8_t> bg = Texture(tw, h, 11);
  const std::vector<uint8_t> fg = Texture(tw, h, 22);
  auto L = [&](int x, int y) -> uint8_t {
    const bool in = x >= sx0 && x <= sx1 && y >= sy0 && y <= sy1;
    return in ? fg[static_cast<size_t>(y) * tw + x] : bg[static_cast<size_t>(y) * tw + x];
  };
  p.left.resize(static_cast<size_t>(w) * h);
  p.right.resize(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      p.left[static_cast<size_t>(y) * w + x] = L(x, y);
      // Right pixel x' shows the foreground at left x' + dfg when that is in
      // the square, else the background at left x' + dbg.
      const int xf = x + dfg;
      const bool fg_here = xf >= sx0 && xf <= sx1 && y >= sy0 && y <= sy1;
      p.right[static_cast<size_t>(y) * w + x] =
          fg_here ? fg[static_cast<size_t>(y) * tw + xf] : bg[static_cast<size_t>(y) * tw + x + dbg];
    }
  }
  return p;
}

}  // namespace hpe::stereo::test
