// The pixel kernels of the skin and mask stages: the SIMD twins against the
// scalar reference, bit for bit, and both against plain per-pixel oracles
// (the bin rule by division, the 3x3 passes pixel by pixel).
#include "engine/face/pixel_kernels.h"

#include <gtest/gtest.h>

#include <vector>

#include "engine/core/prng.h"
#include "engine/face/skin_model.h"

namespace hpe::face::kernels {
namespace {

const PixelKernels& S() { return ScalarPixelKernels(); }
const PixelKernels& V() { return SimdPixelKernels(); }

// The bin of DESIGN's rule by plain division: floor(64 c / s), at most 63; black -> 0.
int OracleBin(int r, int g, int b) {
  const int s = r + g + b;
  if (s == 0) return 0;
  const int rb = 64 * r / s < 63 ? 64 * r / s : 63;
  const int gb = 64 * g / s < 63 ? 64 * g / s : 63;
  return gb * kSkinBins + rb;
}

TEST(PixelKernels, SkinLookupEveryChromaticityPair) {
  // r and g over 0..255 with b = 0 and b = 255 meet every (c, s) pair with
  // c <= s <= c + 510 for both channels; a third pass with random b mixes.
  Pcg32 rng(4242);
  std::vector<uint8_t> lut(kSkinLutSize);
  for (auto& v : lut) v = static_cast<uint8_t>(rng.NextBelow(256));
  std::vector<Rgb888> row(256);
  std::vector<uint8_t> a(256), b(256);
  for (int pass = 0; pass < 3; ++pass) {
    for (int g = 0; g < 256; ++g) {
      for (int r = 0; r < 256; ++r) {
        const int bl = pass == 0 ? 0 : pass == 1 ? 255 : static_cast<int>(rng.NextBelow(256));
        row[static_cast<size_t>(r)] = Rgb888{static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(bl)};
        ASSERT_EQ(SkinBin(static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(bl)), OracleBin(r, g, bl))
            << r << " " << g << " " << bl;
      }
      S().skin_lookup_row(row.data(), 256, lut.data(), a.data());
      V().skin_lookup_row(row.data(), 256, lut.data(), b.data());
      ASSERT_EQ(a, b) << V().name << " g " << g << " pass " << pass;
      for (int r = 0; r < 256; ++r) {
        const Rgb888 p = row[static_cast<size_t>(r)];
        ASSERT_EQ(a[static_cast<size_t>(r)], lut[static_cast<size_t>(OracleBin(p.r, p.g, p.b))]);
      }
    }
  }
}

// Every row length 0..70, random contents; nothing written past n.
TEST(PixelKernels, RowKernelsMatchTheReferenceAndTheOracleAtEveryLength) {
  Pcg32 rng(99);
  std::vector<uint8_t> lut(kSkinLutSize);
  for (auto& v : lut) v = static_cast<uint8_t>(rng.NextBelow(256));
  for (int n = 0; n <= 70; ++n) {
    for (int round = 0; round < 8; ++round) {
      const size_t len = static_cast<size_t>(n) + 1;  // one sentinel byte
      std::vector<Rgb888> px(len);
      std::vector<uint8_t> in(len), up(len), dn(len);
      const uint32_t density = 1 + rng.NextBelow(8);  // foreground in about density/8 of the pixels
      for (size_t i = 0; i < len; ++i) {
        px[i] = Rgb888{static_cast<uint8_t>(rng.NextBelow(256)), static_cast<uint8_t>(rng.NextBelow(256)),
                       static_cast<uint8_t>(rng.NextBelow(256))};
        in[i] = rng.NextBelow(8) < density ? static_cast<uint8_t>(1 + rng.NextBelow(255)) : 0;
        up[i] = rng.NextBelow(8) < density ? 255 : 0;
        dn[i] = rng.NextBelow(8) < density ? 255 : 0;
      }
      std::vector<uint8_t> a(len, 0xAB), b(len, 0xAB);
      S().skin_lookup_row(px.data(), n, lut.data(), a.data());
      V().skin_lookup_row(px.data(), n, lut.data(), b.data());
      ASSERT_EQ(a, b) << "skin n " << n;

      const uint8_t thr = static_cast<uint8_t>(rng.NextBelow(256));
      a.assign(len, 0xAB);
      b.assign(len, 0xAB);
      S().threshold_row(in.data(), n, thr, a.data());
      V().threshold_row(in.data(), n, thr, b.data());
      ASSERT_EQ(a, b) << "threshold n " << n;
      for (int x = 0; x < n; ++x) ASSERT_EQ(a[static_cast<size_t>(x)], in[static_cast<size_t>(x)] >= thr ? 255 : 0);

      for (bool dilate : {true, false}) {
        for (uint8_t border : {uint8_t{0}, uint8_t{255}}) {
          a.assign(len, 0xAB);
          b.assign(len, 0xAB);
          S().binary_1x3_row(in.data(), n, dilate, border, a.data());
          V().binary_1x3_row(in.data(), n, dilate, border, b.data());
          ASSERT_EQ(a, b) << "1x3 n " << n << " dilate " << dilate << " border " << int{border};
          for (int x = 0; x < n; ++x) {
            auto m = [&](int i) { return i < 0 || i >= n ? border : (in[static_cast<size_t>(i)] ? 255 : 0); };
            const int want = dilate ? (m(x - 1) | m(x) | m(x + 1)) : (m(x - 1) & m(x) & m(x + 1));
            ASSERT_EQ(a[static_cast<size_t>(x)], want) << x;
          }
          for (int nulls = 0; nulls < 4; ++nulls) {
            const uint8_t* u = nulls & 1 ? nullptr : up.data();
            const uint8_t* d = nulls & 2 ? nullptr : dn.data();
            a.assign(len, 0xAB);
            b.assign(len, 0xAB);
            S().binary_3x1_row(u, up.data(), d, n, dilate, border, a.data());
            V().binary_3x1_row(u, up.data(), d, n, dilate, border, b.data());
            ASSERT_EQ(a, b) << "3x1 n " << n;
            for (int x = 0; x < n; ++x) {
              const int uu = u ? u[x] : border, dd = d ? d[x] : border, mm = up[static_cast<size_t>(x)];
              ASSERT_EQ(a[static_cast<size_t>(x)], dilate ? (uu | mm | dd) : (uu & mm & dd));
            }
          }
        }
      }

      std::vector<uint8_t> base(len);
      for (auto& v : base) v = rng.NextBelow(2) ? 255 : 0;
      a = base;
      b = base;
      S().or_mask_row(in.data(), n, a.data());
      V().or_mask_row(in.data(), n, b.data());
      ASSERT_EQ(a, b) << "or n " << n;
      for (int x = 0; x < n; ++x) ASSERT_EQ(a[static_cast<size_t>(x)], (in[static_cast<size_t>(x)] ? 255 : 0) | base[static_cast<size_t>(x)]);
      ASSERT_EQ(a[static_cast<size_t>(n)], base[static_cast<size_t>(n)]);
    }
  }
}

}  // namespace
}  // namespace hpe::face::kernels
