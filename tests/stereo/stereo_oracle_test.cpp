// The whole block matcher against a brute-force reference written here from
// the documented rules (stereo_matcher.h, subpixel.h), with nothing shared
// with the engine: every window cost summed pixel by pixel, every candidate
// compared, the uniqueness test, the parabola fit and both left-right checks
// spelled out. On crops of real pairs (../shared/data) and a synthetic scene,
// SAD and census, the engine's disparity map must equal the reference's bit
// for bit, invalid pixels included.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/core/arena.h"
#include "engine/core/prng.h"
#include "engine/stereo/stereo_matcher.h"
#include "tests/support/shared_data.h"
#include "tools/common/image_io.h"

namespace hpe::stereo {
namespace {

struct Gray {
  int w = 0, h = 0;
  std::vector<uint8_t> p;
  int at(int x, int y) const { return p[static_cast<size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)]; }
};

// x-Sobel, replicated borders, clamped to +-cap, shifted by cap.
std::vector<int> Sobel(const Gray& g, int cap) {
  std::vector<int> out(g.p.size());
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      int v = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        const int wy = dy == 0 ? 2 : 1;
        v += wy * (g.at(x + 1, y + dy) - g.at(x - 1, y + dy));
      }
      out[static_cast<size_t>(y) * g.w + x] = std::clamp(v, -cap, cap) + cap;
    }
  return out;
}

// 3x3 binomial (1 2 1 by 1 2 1), replicated borders, (sum + 8) / 16.
Gray Smooth(const Gray& g) {
  Gray o = g;
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      int s = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) s += (dy == 0 ? 2 : 1) * (dx == 0 ? 2 : 1) * g.at(x + dx, y + dy);
      o.p[static_cast<size_t>(y) * g.w + x] = static_cast<uint8_t>((s + 8) / 16);
    }
  return o;
}

// Sparse 9 wide x 7 high census: the neighbours whose row and column in the
// window (0..6, 0..8) add up to an even number (a checkerboard without the
// centre, 32 of them), in row-major order, the first one the most significant
// bit: 1 = darker than the centre.
std::vector<uint32_t> Census(const Gray& g) {
  std::vector<uint32_t> out(g.p.size());
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      const int c = g.at(x, y);
      uint32_t code = 0;
      for (int i = -3; i <= 3; ++i)
        for (int j = -4; j <= 4; ++j) {
          if ((i + 3 + j + 4) % 2 != 0) continue;
          code = (code << 1) | (g.at(x + j, y + i) < c ? 1u : 0u);
        }
      out[static_cast<size_t>(y) * g.w + x] = code;
    }
  return out;
}

int Bits(uint32_t v) {
  int n = 0;
  for (; v != 0; v &= v - 1) ++n;
  return n;
}

// Every window cost, summed pixel by pixel: cost[(y * w + x) * nd + d] for
// rows [rad, h - rad) and columns [rad, w - rad). Columns from rad + nd - 1
// on (min_disparity 0) are the pixels whose window and candidate windows lie
// inside the image, the only ones that get a disparity; the others compete
// only in the full left-right check.
std::vector<int> CostVolume(const Gray& l, const Gray& r, const MatcherParams& mp) {
  const int w = l.w, h = l.h, nd = mp.num_disparities, rad = mp.block_size / 2;
  const bool sad = mp.cost == CostKind::kSad;
  const std::vector<int> pl = sad ? Sobel(l, mp.prefilter_cap) : std::vector<int>();
  const std::vector<int> pr = sad ? Sobel(r, mp.prefilter_cap) : std::vector<int>();
  const std::vector<uint32_t> cl = sad ? std::vector<uint32_t>() : Census(mp.census_smooth ? Smooth(l) : l);
  const std::vector<uint32_t> cr = sad ? std::vector<uint32_t>() : Census(mp.census_smooth ? Smooth(r) : r);
  // Right pixels left of the image (only the left-right check's border columns read them): column 0.
  auto pixel_cost = [&](int x, int y, int d) {
    const size_t a = static_cast<size_t>(y) * w + x, b = static_cast<size_t>(y) * w + std::max(x - d, 0);
    return sad ? std::abs(pl[a] - pr[b]) : Bits(cl[a] ^ cr[b]);
  };
  std::vector<int> cost(static_cast<size_t>(w) * h * nd, -1);
  for (int y = rad; y < h - rad; ++y)
    for (int x = rad; x < w - rad; ++x)
      for (int d = 0; d < nd; ++d) {
        int s = 0;
        for (int i = -rad; i <= rad; ++i)
          for (int j = -rad; j <= rad; ++j) s += pixel_cost(x + j, y + i, d);
        cost[(static_cast<size_t>(y) * w + x) * nd + d] = s;
      }
  return cost;
}

// The documented decisions on those costs (texture test and speckle filter off).
std::vector<int16_t> Reference(const std::vector<int>& cost, int w, int h, const MatcherParams& mp) {
  const int nd = mp.num_disparities, rad = mp.block_size / 2;
  std::vector<int16_t> out(static_cast<size_t>(w) * h, kInvalidDisparity);
  const int x0 = rad + nd - 1, x1 = w - rad;  // valid columns [x0, x1)
  for (int y = rad; y < h - rad; ++y) {
    std::vector<int> best(w, -1), c1v(w, 0);
    std::vector<bool> pass(w, false);
    std::vector<int16_t> d16(w, kInvalidDisparity);
    for (int x = x0; x < x1; ++x) {
      const int* c = &cost[(static_cast<size_t>(y) * w + x) * nd];
      int b = 0;
      for (int d = 1; d < nd; ++d)
        if (c[d] < c[b]) b = d;  // ties: the smallest disparity
      int c2 = INT16_MAX;
      for (int d = 0; d < nd; ++d)
        if ((d < b - 1 || d > b + 1) && c[d] < c2) c2 = c[d];
      const int c1 = c[b];
      best[x] = b;
      c1v[x] = c1;
      pass[x] = !(mp.uniqueness_ratio > 0 && 100 * (c2 - c1) <= c1 * mp.uniqueness_ratio);
      int v = 16 * b;
      if (mp.subpixel && b > 0 && b < nd - 1) {
        const int cm = c[b - 1], cp = c[b + 1];
        const int den = cm + cp - 2 * c1;
        if (den > 0) {
          const int mag = (16 * std::abs(cm - cp) + den) / (2 * den);  // round(8 |cm - cp| / den), halves up
          v += cm >= cp ? mag : -mag;
        }
      }
      d16[x] = static_cast<int16_t>(v);
    }
    // Right view: for each right pixel q the winning disparity among the left
    // pixels that compete for it, the first (smallest d, leftmost x) on ties.
    std::vector<int> rb_cost(w, INT_MAX), rb_k(w, -1);
    if (mp.lr_check) {
      for (int x = mp.lr_mode == LrMode::kFull ? rad : x0; x < x1; ++x) {
        if (mp.lr_mode == LrMode::kFull) {
          for (int d = 0; d < nd; ++d) {
            const int q = x - d, c = cost[(static_cast<size_t>(y) * w + x) * nd + d];
            if (q >= 0 && c < rb_cost[q]) rb_cost[q] = c, rb_k[q] = d;
          }
        } else if (pass[x]) {
          const int q = x - best[x];
          if (c1v[x] < rb_cost[q]) rb_cost[q] = c1v[x], rb_k[q] = best[x];
        }
      }
    }
    for (int x = x0; x < x1; ++x) {
      if (!pass[x]) continue;
      if (mp.lr_check && std::abs(best[x] - rb_k[x - best[x]]) > mp.lr_max_diff) continue;
      out[static_cast<size_t>(y) * w + x] = d16[x];
    }
  }
  return out;
}

WithScratch<StereoMatcher> g_m;

std::vector<int16_t> Engine(const Gray& l, const Gray& r, const MatcherParams& mp) {
  EXPECT_EQ(g_m.Init(mp), Status::kOk);
  std::vector<int16_t> d(l.p.size());
  EXPECT_EQ(g_m.Compute(ConstGrayView(l.p.data(), l.w, l.h), ConstGrayView(r.p.data(), r.w, r.h),
                        ImageView<int16_t>(d.data(), l.w, l.h), GrayView()),
            Status::kOk);
  return d;
}

Gray Crop(const io::Image& im, int x0, int y0, int w, int h) {
  Gray g;
  g.w = std::min(w, im.width - x0);
  g.h = std::min(h, im.height - y0);
  g.p.resize(static_cast<size_t>(g.w) * g.h);
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) g.p[static_cast<size_t>(y) * g.w + x] = im.row(y0 + y)[x0 + x];
  return g;
}

void ExpectSame(const Gray& l, const Gray& r, int nd, const std::string& what) {
  int compared = 0;
  for (const CostKind cost : {CostKind::kSad, CostKind::kCensus}) {
    MatcherParams base;
    base.num_disparities = nd;
    base.block_size = 9;
    base.cost = cost;
    const std::vector<int> volume = CostVolume(l, r, base);
    for (int variant = 0; variant < (cost == CostKind::kCensus ? 4 : 3); ++variant) {
      MatcherParams mp;  // the engine's defaults: uniqueness 5, LR (winners), parabola subpixel
      mp.num_disparities = nd;
      mp.block_size = 9;
      mp.cost = cost;
      if (variant == 1) mp.lr_mode = LrMode::kFull;
      if (variant == 2) {  // no tests at all: plain winner-take-all, whole pixels
        mp.lr_check = false;
        mp.uniqueness_ratio = 0;
        mp.subpixel = false;
      }
      if (variant == 3) mp.census_cost_ring = false;  // the path for windows the ring cannot hold
      const std::vector<int16_t> ref = Reference(volume, l.w, l.h, mp), eng = Engine(l, r, mp);
      int valid = 0, differ = 0;
      for (size_t i = 0; i < ref.size(); ++i) {
        valid += ref[i] != kInvalidDisparity;
        if (ref[i] != eng[i] && ++differ <= 3) {
          ADD_FAILURE() << what << (cost == CostKind::kSad ? " sad" : " census") << " variant " << variant
                        << ": pixel " << i % static_cast<size_t>(l.w) << "," << i / static_cast<size_t>(l.w)
                        << " engine " << eng[i] << ", reference " << ref[i];
        }
      }
      EXPECT_EQ(differ, 0) << what << " variant " << variant;
      EXPECT_GT(valid * 4, static_cast<int>(ref.size())) << what << ": the reference finds few matches";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 7);
}

TEST(StereoOracle, EngineEqualsTheBruteForceReferenceOnASyntheticScene) {
  Gray l, r;
  l.w = r.w = 120;
  l.h = r.h = 60;
  l.p.resize(static_cast<size_t>(l.w) * l.h);
  Pcg32 rng(5);
  for (auto& v : l.p) v = static_cast<uint8_t>(rng.NextBelow(256));
  r.p = l.p;
  // A square 9 px nearer than the background (3 px), so both checks have occlusions to refuse.
  for (int y = 0; y < l.h; ++y)
    for (int x = 0; x < l.w; ++x) {
      const bool fg = x >= 50 && x < 90 && y >= 15 && y < 45;
      const int d = fg ? 9 : 3;
      r.p[static_cast<size_t>(y) * l.w + x] = l.p[static_cast<size_t>(y) * l.w + std::min(l.w - 1, x + d)];
    }
  // r(x) = l(x + d): the left pixel x matches right pixel x - d.
  ExpectSame(l, r, 16, "synthetic");
}

struct RealCrop {
  const char* set;
  int x0, y0, w, h, nd;
};

class StereoOracleReal : public ::testing::TestWithParam<RealCrop> {};

TEST_P(StereoOracleReal, EngineEqualsTheBruteForceReference) {
  const RealCrop& c = GetParam();
  const std::string dir = std::string("stereo/") + c.set;
  HPE_REQUIRE_SHARED_DATA(dir + "/left.pgm");
  io::Image li, ri;
  std::string err;
  ASSERT_TRUE(io::ReadPnm(hpe::test::SharedData(dir + "/left.pgm"), &li, &err, 1)) << err;
  ASSERT_TRUE(io::ReadPnm(hpe::test::SharedData(dir + "/right.pgm"), &ri, &err, 1)) << err;
  ExpectSame(Crop(li, c.x0, c.y0, c.w, c.h), Crop(ri, c.x0, c.y0, c.w, c.h), c.nd, c.set);
}

// Crops (the brute force costs w h nd 81 operations per cost) of pairs from
// the three Middlebury years; sawtooth and art were never used to tune anything.
// Under qemu (the cross builds) the two smaller crops: the brute force is slow there.
INSTANTIATE_TEST_SUITE_P(Stereo, StereoOracleReal,
                         ::testing::Values(RealCrop{"tsukuba", 100, 80, 160, 100, 16},
                                           RealCrop{"sawtooth", 150, 120, 160, 90, 32}
#if !HPE_STEREO_ORACLE_SMALL
                                           ,
                                           RealCrop{"teddy", 200, 150, 160, 80, 64},
                                           RealCrop{"art", 180, 120, 200, 70, 80}
#endif
                                           ),
                         [](const auto& info) { return std::string(info.param.set); });

}  // namespace
}  // namespace hpe::stereo
