// engine/camera/stereo_decode: against plain references written here (and the
// renderer's demosaic where the host tools are built).
#include "engine/camera/stereo_decode.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "engine/core/prng.h"
#include "tests/support/heap_guard.h"
#if defined(HPE_CAMERA_TEST_SYNTH)
#include "tools/lib/sensor/sensor.h"
#endif

namespace hpe::camera {
namespace {

std::vector<uint8_t> RandomBytes(size_t n, uint64_t seed) {
  std::vector<uint8_t> v(n);
  uint64_t s = seed * 0x9e3779b97f4a7c15ull + 1;
  for (auto& b : v) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    b = static_cast<uint8_t>(s >> 24);
  }
  return v;
}

// Builds the interlaced frame from two images the way a camera would.
std::vector<uint8_t> Interlace(const std::vector<uint8_t>& l, const std::vector<uint8_t>& r, int w, int h,
                               int stride, bool iidc) {
  std::vector<uint8_t> raw(static_cast<size_t>(stride) * h, 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      raw[static_cast<size_t>(y) * stride + 2 * x] = iidc ? r[y * w + x] : l[y * w + x];
      raw[static_cast<size_t>(y) * stride + 2 * x + 1] = iidc ? l[y * w + x] : r[y * w + x];
    }
  return raw;
}

TEST(Deinterlace, BothByteOrdersSwapAndStrides) {
  for (int w : {1, 5, 15, 16, 17, 33, 64, 640}) {
    for (int h : {1, 3, 8}) {
      const auto l = RandomBytes(static_cast<size_t>(w) * h, 1u + w);
      const auto r = RandomBytes(static_cast<size_t>(w) * h, 1000u + w);
      for (bool iidc : {true, false}) {
        for (int pad : {0, 3}) {
          const int stride = 2 * w + pad;
          const auto raw = Interlace(l, r, w, h, stride, iidc);
          std::vector<uint8_t> ol(static_cast<size_t>(w) * h), orr(static_cast<size_t>(w) * h);
          const ConstGrayView rv(raw.data(), 2 * w, h, stride);
          const InterlaceOrder order = iidc ? InterlaceOrder::kIidcUyvy : InterlaceOrder::kUvcYuy2;
          int64_t allocs = test::CountAllocations([&] {
            ASSERT_EQ(Deinterlace(rv, order, false, GrayView(ol.data(), w, h), GrayView(orr.data(), w, h)),
                      Status::kOk);
          });
          EXPECT_EQ(allocs, 0);
          EXPECT_EQ(ol, l) << "w " << w << " h " << h << " iidc " << iidc;
          EXPECT_EQ(orr, r);
          ASSERT_EQ(Deinterlace(rv, order, true, GrayView(ol.data(), w, h), GrayView(orr.data(), w, h)),
                    Status::kOk);
          EXPECT_EQ(ol, r);
          EXPECT_EQ(orr, l);
        }
      }
    }
  }
}

TEST(Deinterlace, ByteParityOfEachOrder) {
  // One pixel: bytes {0x11, 0x22}. IIDC: right = 0x11, left = 0x22. YUY2: the reverse.
  const uint8_t raw[2] = {0x11, 0x22};
  uint8_t l = 0, r = 0;
  ASSERT_EQ(Deinterlace(ConstGrayView(raw, 2, 1), InterlaceOrder::kIidcUyvy, false, GrayView(&l, 1, 1),
                        GrayView(&r, 1, 1)),
            Status::kOk);
  EXPECT_EQ(l, 0x22);
  EXPECT_EQ(r, 0x11);
  ASSERT_EQ(Deinterlace(ConstGrayView(raw, 2, 1), InterlaceOrder::kUvcYuy2, false, GrayView(&l, 1, 1),
                        GrayView(&r, 1, 1)),
            Status::kOk);
  EXPECT_EQ(l, 0x11);
  EXPECT_EQ(r, 0x22);
}

TEST(Deinterlace, RejectsBadSizes) {
  std::vector<uint8_t> raw(64), a(32), b(32);
  EXPECT_EQ(Deinterlace(ConstGrayView(raw.data(), 30, 2), InterlaceOrder::kIidcUyvy, false,
                        GrayView(a.data(), 16, 2), GrayView(b.data(), 16, 2)),
            Status::kInvalidArgument);
  EXPECT_EQ(Deinterlace(ConstGrayView(raw.data(), 32, 2), InterlaceOrder::kIidcUyvy, false,
                        GrayView(a.data(), 16, 2), GrayView(b.data(), 15, 2)),
            Status::kInvalidArgument);
  EXPECT_EQ(Deinterlace(ConstGrayView(raw.data(), 32, 2, 16), InterlaceOrder::kIidcUyvy, false,
                        GrayView(a.data(), 16, 2), GrayView(b.data(), 16, 2)),
            Status::kInvalidArgument);
  EXPECT_EQ(Deinterlace(ConstGrayView(raw.data(), 32, 2), static_cast<InterlaceOrder>(7), false,
                        GrayView(a.data(), 16, 2), GrayView(b.data(), 16, 2)),
            Status::kInvalidArgument);
  EXPECT_EQ(Deinterlace(ConstGrayView(), InterlaceOrder::kIidcUyvy, false, GrayView(a.data(), 16, 2),
                        GrayView(b.data(), 16, 2)),
            Status::kInvalidArgument);
}

TEST(SplitPairs, SimdTwinMatchesScalar) {
  for (int n = 0; n < 100; ++n) {
    const auto src = RandomBytes(2 * static_cast<size_t>(n) + 1, 77u + n);
    std::vector<uint8_t> e0(n + 1, 0), o0(n + 1, 0), e1(n + 1, 0), o1(n + 1, 0);
    SplitPairsScalar(src.data(), n, e0.data(), o0.data());
    SplitPairs(src.data(), n, e1.data(), o1.data());
    EXPECT_EQ(e0, e1) << n;
    EXPECT_EQ(o0, o1) << n;
    EXPECT_EQ(e1[n], 0) << "wrote past n";
  }
}

TEST(SideBySide, SplitsAndSwaps) {
  const int w = 7, h = 3;
  const auto raw = RandomBytes(2 * w * h, 5);
  std::vector<uint8_t> l(w * h), r(w * h);
  ASSERT_EQ(DecodeStereo(ConstGrayView(raw.data(), 2 * w, h), {StereoLayout::kSideBySide8, {}, false},
                         GrayView(l.data(), w, h), GrayView(r.data(), w, h)),
            Status::kOk);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      EXPECT_EQ(l[y * w + x], raw[y * 2 * w + x]);
      EXPECT_EQ(r[y * w + x], raw[y * 2 * w + w + x]);
    }
  ASSERT_EQ(SplitSideBySide(ConstGrayView(raw.data(), 2 * w, h), true, GrayView(l.data(), w, h),
                            GrayView(r.data(), w, h)),
            Status::kOk);
  EXPECT_EQ(r[0], raw[0]);
  EXPECT_EQ(l[0], raw[w]);
}

// Plain reference: pad the mosaic by one pixel with the mirror rule, then
// interpolate each missing colour as the mean of its same-colour neighbours
// in a 3x3 window (which for bilinear GRBG is exactly the pair or the four).
struct RefRgb {
  int r, g, b;
};
std::vector<RefRgb> ReferenceDemosaic(const std::vector<uint8_t>& m, int w, int h) {
  auto mir = [](int v, int n) { return v < 0 ? -v : (v >= n ? 2 * (n - 1) - v : v); };
  auto colour = [](int x, int y) {  // 0 R, 1 G, 2 B; GRBG
    const bool even_row = (y % 2) == 0, even_col = (x % 2) == 0;
    if (even_row) return even_col ? 1 : 0;
    return even_col ? 2 : 1;
  };
  std::vector<RefRgb> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sum[3] = {0, 0, 0}, cnt[3] = {0, 0, 0};
      const int own = colour(x, y);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int c = colour(x + dx + 2, y + dy + 2);  // phase of the unmirrored position
          if (c == own) continue;
          // G at an R/B site: only the four cross neighbours are green.
          sum[c] += m[static_cast<size_t>(mir(y + dy, h)) * w + mir(x + dx, w)];
          cnt[c] += 1;
        }
      int v[3];
      for (int c = 0; c < 3; ++c) {
        if (c == own) {
          v[c] = m[static_cast<size_t>(y) * w + x];
        } else {
          // Rounded mean, halves up (all values non-negative).
          v[c] = static_cast<int>((2.0 * sum[c] / cnt[c] + 1.0) / 2.0);
        }
      }
      out[static_cast<size_t>(y) * w + x] = {v[0], v[1], v[2]};
    }
  return out;
}

TEST(Demosaic, MatchesPlainReferenceAndLuma) {
  for (auto [w, h] : {std::pair{2, 2}, {3, 3}, {4, 2}, {9, 7}, {64, 48}}) {
    const auto m = RandomBytes(static_cast<size_t>(w) * h, 31u * w + h);
    std::vector<Rgb888> rgb(static_cast<size_t>(w) * h);
    std::vector<uint8_t> gray(static_cast<size_t>(w) * h), gray2(static_cast<size_t>(w) * h);
    const int64_t allocs = test::CountAllocations([&] {
      ASSERT_EQ(DemosaicGrbg(ConstGrayView(m.data(), w, h), RgbView(rgb.data(), w, h)), Status::kOk);
      ASSERT_EQ(DemosaicGrbgToGray(ConstGrayView(m.data(), w, h), GrayView(gray.data(), w, h)), Status::kOk);
      ASSERT_EQ(RgbToGray(ConstRgbView(rgb.data(), w, h), GrayView(gray2.data(), w, h)), Status::kOk);
    });
    EXPECT_EQ(allocs, 0);
    const auto ref = ReferenceDemosaic(m, w, h);
    for (size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(rgb[i].r, ref[i].r) << w << "x" << h << " i " << i;
      ASSERT_EQ(rgb[i].g, ref[i].g) << i;
      ASSERT_EQ(rgb[i].b, ref[i].b) << i;
      const double y = 0.30078125 * ref[i].r + 0.5859375 * ref[i].g + 0.11328125 * ref[i].b;  // 77/256 ...
      ASSERT_EQ(gray[i], static_cast<int>(y + 0.5)) << i;
      ASSERT_EQ(gray2[i], gray[i]);
    }
  }
}

TEST(Demosaic, KnownValuesOnAFlatColourField) {
  // A GRBG mosaic of a flat colour (R 200, G 100, B 40) demosaics to that
  // colour everywhere, borders included.
  const int w = 6, h = 4;
  std::vector<uint8_t> m(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m[y * w + x] = (y & 1) ? ((x & 1) ? 100 : 40) : ((x & 1) ? 200 : 100);
  std::vector<Rgb888> rgb(w * h);
  std::vector<uint8_t> gray(w * h);
  ASSERT_EQ(DemosaicGrbg(ConstGrayView(m.data(), w, h), RgbView(rgb.data(), w, h)), Status::kOk);
  ASSERT_EQ(DemosaicGrbgToGray(ConstGrayView(m.data(), w, h), GrayView(gray.data(), w, h)), Status::kOk);
  for (int i = 0; i < w * h; ++i) {
    EXPECT_EQ(rgb[i], (Rgb888{200, 100, 40})) << i;
    EXPECT_EQ(gray[i], (77 * 200 + 150 * 100 + 29 * 40 + 128) / 256) << i;  // 124
  }
}

TEST(Demosaic, RejectsTooSmallAndMismatched) {
  uint8_t m[4] = {};
  Rgb888 rgb[4];
  uint8_t g[4];
  EXPECT_EQ(DemosaicGrbg(ConstGrayView(m, 1, 4), RgbView(rgb, 1, 4)), Status::kInvalidArgument);
  EXPECT_EQ(DemosaicGrbg(ConstGrayView(m, 2, 2), RgbView(rgb, 2, 1)), Status::kInvalidArgument);
  EXPECT_EQ(DemosaicGrbgToGray(ConstGrayView(m, 4, 1), GrayView(g, 4, 1)), Status::kInvalidArgument);
}

#if defined(HPE_CAMERA_TEST_SYNTH)
TEST(Demosaic, SameBytesAsTheRenderer) {
  const int w = 40, h = 30;
  const auto m = RandomBytes(static_cast<size_t>(w) * h, 99);
  std::vector<uint8_t> synth_rgb, synth_gray;
  hpe::synth::DemosaicBilinear(m.data(), w, h, &synth_rgb);
  hpe::synth::RgbToGray(synth_rgb, &synth_gray);
  std::vector<Rgb888> rgb(static_cast<size_t>(w) * h);
  std::vector<uint8_t> gray(static_cast<size_t>(w) * h);
  ASSERT_EQ(DemosaicGrbg(ConstGrayView(m.data(), w, h), RgbView(rgb.data(), w, h)), Status::kOk);
  ASSERT_EQ(DemosaicGrbgToGray(ConstGrayView(m.data(), w, h), GrayView(gray.data(), w, h)), Status::kOk);
  for (size_t i = 0; i < rgb.size(); ++i) {
    ASSERT_EQ(rgb[i].r, synth_rgb[3 * i]) << i;
    ASSERT_EQ(rgb[i].g, synth_rgb[3 * i + 1]) << i;
    ASSERT_EQ(rgb[i].b, synth_rgb[3 * i + 2]) << i;
  }
  EXPECT_EQ(gray, synth_gray);
}
#endif

}  // namespace
}  // namespace hpe::camera
