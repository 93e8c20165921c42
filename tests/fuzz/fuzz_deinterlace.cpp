// Fuzz target for engine/camera/stereo_decode: sizes, strides, byte orders,
// layouts and the demosaic, on buffers exactly as large as the views claim
// (ASan catches any read or write outside them).
#include <cstdlib>
#include <cstring>
#include <vector>

#include "engine/camera/stereo_decode.h"
#include "tests/fuzz/fuzz_target.h"

using hpe::ConstGrayView;
using hpe::GrayView;
using hpe::Rgb888;
using hpe::RgbView;
using hpe::Status;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 6) return 0;
  const int32_t w = 1 + data[0] % 80;        // output width
  const int32_t h = 1 + data[1] % 40;        // rows
  const int32_t pad = data[2] % 9;           // raw stride padding
  const int32_t out_w_delta = (data[3] & 3) == 3 ? 1 : 0;  // sometimes mismatched
  const uint8_t flags = data[4];
  data += 5;
  size -= 5;
  const int32_t stride = 2 * w + pad;
  std::vector<uint8_t> raw(static_cast<size_t>(stride) * h);
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = size ? data[i % size] : 0;
  const int32_t ow = w + out_w_delta;
  std::vector<uint8_t> l(static_cast<size_t>(ow) * h), r(static_cast<size_t>(ow) * h);
  hpe::camera::StereoDecodeParams p;
  p.layout = (flags & 1) ? hpe::camera::StereoLayout::kSideBySide8 : hpe::camera::StereoLayout::kInterlaced16;
  p.order = (flags & 2) ? hpe::camera::InterlaceOrder::kUvcYuy2 : hpe::camera::InterlaceOrder::kIidcUyvy;
  p.swap_left_right = (flags & 4) != 0;
  const Status s = hpe::camera::DecodeStereo(ConstGrayView(raw.data(), 2 * w, h, stride), p,
                                             GrayView(l.data(), ow, h), GrayView(r.data(), ow, h));
  if ((s == Status::kOk) != (out_w_delta == 0)) std::abort();
  if (s == Status::kOk && p.layout == hpe::camera::StereoLayout::kInterlaced16) {
    // Every raw byte lands in exactly one output.
    const bool even_left = (p.order == hpe::camera::InterlaceOrder::kUvcYuy2) != p.swap_left_right;
    for (int32_t y = 0; y < h; ++y)
      for (int32_t x = 0; x < w; ++x) {
        const uint8_t e = raw[static_cast<size_t>(y) * stride + 2 * x];
        const uint8_t o = raw[static_cast<size_t>(y) * stride + 2 * x + 1];
        const uint8_t L = l[static_cast<size_t>(y) * w + x], R = r[static_cast<size_t>(y) * w + x];
        if ((even_left ? L : R) != e || (even_left ? R : L) != o) std::abort();
      }
  }
  // The demosaic on the raw bytes taken as a mosaic (2w x h).
  std::vector<Rgb888> rgb(static_cast<size_t>(2 * w) * h);
  std::vector<uint8_t> gray(static_cast<size_t>(2 * w) * h), gray2(static_cast<size_t>(2 * w) * h);
  const ConstGrayView m(raw.data(), 2 * w, h, stride);
  const Status d = hpe::camera::DemosaicGrbg(m, RgbView(rgb.data(), 2 * w, h));
  const Status g = hpe::camera::DemosaicGrbgToGray(m, GrayView(gray.data(), 2 * w, h));
  if (d != g || (d == Status::kOk) != (h >= 2)) std::abort();
  if (d == Status::kOk) {
    if (hpe::camera::RgbToGray(hpe::ConstRgbView(rgb.data(), 2 * w, h), GrayView(gray2.data(), 2 * w, h)) !=
        Status::kOk)
      std::abort();
    if (gray != gray2) std::abort();
  }
  return 0;
}

std::vector<std::vector<uint8_t>> FuzzSeeds() {
  std::vector<uint8_t> a = {16, 4, 0, 0, 0};
  for (int i = 0; i < 64; ++i) a.push_back(static_cast<uint8_t>(i * 7));
  std::vector<uint8_t> b = {33, 3, 5, 1, 6, 1, 2, 3, 250, 251};
  std::vector<uint8_t> c = {1, 1, 0, 3, 1, 9};
  return {a, b, c};
}
