// The 2x24x32 pattern: exact values on hand-built heads, a plain double
// reference of the documented rule on random clouds, the variants' layout,
// refusals, guard bytes around the output and zero heap.
#include "engine/pose/pattern.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "engine/core/prng.h"
#include "tests/support/heap_guard.h"

namespace hpe::pose {
namespace {

HeadSample S(int32_t x, int32_t y, int32_t z, int u, int v, int gray) {
  HeadSample s;
  s.x_mm = x;
  s.y_mm = y;
  s.z_mm = z;
  s.u = static_cast<int16_t>(u);
  s.v = static_cast<int16_t>(v);
  s.gray = static_cast<uint8_t>(gray);
  return s;
}

PatternBuilder Builder(const PatternParams& p) {
  PatternBuilder b;
  EXPECT_EQ(b.Init(p), Status::kOk);
  return b;
}

// ---- the plain double reference of pattern.h's rule -------------------------

std::vector<uint8_t> Reference(const std::vector<HeadSample>& head, const PatternParams& p, PatternVariant v,
                               PatternStats* st, const PointMm* centre = nullptr) {
  struct P {
    double x, y;
    double z, g;
  };
  std::vector<P> pts;
  for (const HeadSample& s : head) {
    if (s.z_mm < 1 || s.z_mm > kMaxSampleDepthMm) continue;
    if (p.grid == PatternGrid::kPixels) {
      if (s.u < 0 || s.v < 0) continue;
      pts.push_back({double(s.u), double(s.v), double(s.z_mm), double(s.gray)});
    } else {
      pts.push_back({double(s.x_mm), double(s.y_mm), double(s.z_mm), double(s.gray)});
    }
  }
  if (pts.size() < size_t(p.min_samples)) return {};
  std::vector<double> xs, ys;
  for (const P& q : pts) xs.push_back(q.x), ys.push_back(q.y);
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  const size_t n = pts.size();
  const size_t k = size_t(std::floor(double(n) * p.box_trim_per_mille / 1000.0));
  double xlo = xs[k], xhi = xs[n - 1 - k], ylo = ys[k], yhi = ys[n - 1 - k];
  if (p.centred_window) {  // the 240 x 320 mm window on the centre
    xlo = centre->x_mm - 120.0, xhi = centre->x_mm + 119.0, ylo = centre->y_mm - 160.0, yhi = centre->y_mm + 159.0;
  }
  const double w = xhi - xlo + 1, h = yhi - ylo + 1;
  std::vector<double> sz(768, 0), sg(768, 0), cnt(768, 0), best(768, 1e300);
  int used = 0;
  for (const P& q : pts) {
    if (q.x < xlo || q.x > xhi || q.y < ylo || q.y > yhi) continue;
    ++used;
    const int c = int(std::floor(24 * (q.x - xlo) / w)), r = int(std::floor(32 * (q.y - ylo) / h));
    const int i = r * 24 + c;
    if (p.cell_rule == CellRule::kMean) {
      sz[i] += q.z, sg[i] += q.g, cnt[i] += 1;
    } else {
      const double ex = std::round(1024 * (24 * (q.x - xlo) / w - c - 0.5));
      const double ey = std::round(1024 * (32 * (q.y - ylo) / h - r - 0.5));
      const double d = ex * ex + ey * ey;
      if (d < best[i]) best[i] = d, sz[i] = q.z, sg[i] = q.g, cnt[i] = 1;
    }
  }
  if (p.centred_window && used < p.min_samples) return {};
  std::vector<int> full(768, 0);
  for (int i = 0; i < 768; ++i) {
    if (cnt[i] == 0) continue;
    full[i] = 1;
    sz[i] = std::round(sz[i] / cnt[i]);
    sg[i] = std::round(sg[i] / cnt[i]);
  }
  int holes = 0;
  if (p.fill_holes) {
    const std::vector<int> was = full;
    auto at = [&](int r, int c) { return r >= 0 && r < 32 && c >= 0 && c < 24 && was[r * 24 + c]; };
    for (int r = 0; r < 32; ++r) {
      for (int c = 0; c < 24; ++c) {
        if (was[r * 24 + c] || !((at(r, c - 1) && at(r, c + 1)) || (at(r - 1, c) && at(r + 1, c)))) continue;
        double z = 0, g = 0, neighbours = 0;
        for (auto [dr, dc] : {std::pair{0, -1}, {0, 1}, {-1, 0}, {1, 0}}) {
          if (!at(r + dr, c + dc)) continue;
          z += sz[(r + dr) * 24 + c + dc], g += sg[(r + dr) * 24 + c + dc], neighbours += 1;
        }
        sz[r * 24 + c] = std::round(z / neighbours);
        sg[r * 24 + c] = std::round(g / neighbours);
        full[r * 24 + c] = 1;
        ++holes;
      }
    }
  }
  if (p.fill_spans) {
    // Rows, then columns: between filled cells a (at j = 0) and b (at j = g),
    // v_j = v_a + (v_b - v_a) j / g, rounded half away from zero.
    auto round_away = [](double x) { return x < 0 ? -std::floor(-x + 0.5) : std::floor(x + 0.5); };
    for (int pass = 0; pass < 2; ++pass) {
      const int lines = pass == 0 ? 32 : 24, len = pass == 0 ? 24 : 32;
      for (int line = 0; line < lines; ++line) {
        auto cell = [&](int at) { return pass == 0 ? line * 24 + at : at * 24 + line; };
        int prev = -1;
        for (int t = 0; t < len; ++t) {
          if (!full[cell(t)]) continue;
          if (prev >= 0 && t - prev > 1) {
            const int a = cell(prev), b = cell(t), g = t - prev;
            for (int j = 1; j < g; ++j) {
              sz[cell(prev + j)] = sz[a] + round_away((sz[b] - sz[a]) * j / g);
              sg[cell(prev + j)] = sg[a] + round_away((sg[b] - sg[a]) * j / g);
              full[cell(prev + j)] = 1;
              ++holes;
            }
          }
          prev = t;
        }
      }
    }
  }
  std::vector<double> cz, cg;
  for (int i = 0; i < 768; ++i) {
    if (!full[i]) continue;
    cz.push_back(sz[i]);
    cg.push_back(sg[i]);
  }
  std::sort(cz.begin(), cz.end());
  const size_t f = cz.size();
  const size_t kz = size_t(std::floor(double(f) * p.depth_trim_per_mille / 1000.0));
  const double znear = cz[kz];
  double zfar = p.depth_span_mm > 0 ? znear + p.depth_span_mm : cz[f - 1 - kz];
  zfar = std::max(zfar, znear + 1);
  const double darkest = *std::min_element(cg.begin(), cg.end());
  const double cdf_min = double(std::count(cg.begin(), cg.end(), darkest));
  std::vector<uint8_t> depth(768), gray(768);
  for (int i = 0; i < 768; ++i) {
    if (!full[i]) {
      depth[i] = p.empty_depth;
      gray[i] = p.empty_gray;
      continue;
    }
    depth[i] = uint8_t(std::clamp(std::round(255 * (zfar - sz[i]) / (zfar - znear)), 0.0, 255.0));
    const double cdf = double(std::count_if(cg.begin(), cg.end(), [&](double g) { return g <= sg[i]; }));
    gray[i] = double(f) == cdf_min ? 128 : uint8_t(std::round(255 * (cdf - cdf_min) / (double(f) - cdf_min)));
  }
  if (st) {
    st->samples = used;
    st->filled_cells = int32_t(f);
    st->filled_holes = holes;
    st->z_min_mm = int32_t(znear);
    st->z_max_mm = int32_t(zfar);
  }
  std::vector<uint8_t> out;
  if (v != PatternVariant::kGray) out.insert(out.end(), depth.begin(), depth.end());
  if (v != PatternVariant::kDepth) out.insert(out.end(), gray.begin(), gray.end());
  return out;
}

// ---- exact values ----------------------------------------------------------

TEST(Pattern, Sizes) {
  EXPECT_EQ(PatternInputs(PatternVariant::kGrayDepth), 1536);
  EXPECT_EQ(PatternInputs(PatternVariant::kGray), 768);
  EXPECT_EQ(PatternInputs(PatternVariant::kDepth), 768);
  EXPECT_EQ(PatternInputs(static_cast<PatternVariant>(3)), 0);
  EXPECT_STREQ(PatternVariantName(PatternVariant::kGrayDepth), "gray+depth");
  EXPECT_STREQ(PatternVariantName(PatternVariant::kGray), "gray");
  EXPECT_STREQ(PatternVariantName(PatternVariant::kDepth), "depth");
}

// Four corner samples of a 24 x 32 px box: cell (row v, column u).
TEST(Pattern, FourCornersExact) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.depth_trim_per_mille = 0;
  p.min_samples = 4;
  p.empty_depth = 7;
  p.empty_gray = 9;
  const PatternBuilder b = Builder(p);
  const std::vector<HeadSample> head = {S(0, 0, 1000, 0, 0, 10), S(0, 0, 1100, 23, 0, 20),
                                        S(0, 0, 1200, 0, 31, 30), S(0, 0, 1000, 23, 31, 40)};
  std::vector<uint8_t> out(1536, 0xAA);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.samples, 4);
  EXPECT_EQ(st.filled_cells, 4);
  EXPECT_EQ(st.z_min_mm, 1000);
  EXPECT_EQ(st.z_max_mm, 1200);
  EXPECT_EQ(st.box_x_lo, 0);
  EXPECT_EQ(st.box_x_hi, 23);
  EXPECT_EQ(st.box_y_lo, 0);
  EXPECT_EQ(st.box_y_hi, 31);
  const int tl = 0, tr = 23, bl = 31 * 24, br = 31 * 24 + 23;
  EXPECT_EQ(out[tl], 255);  // nearest
  EXPECT_EQ(out[tr], 128);  // 255 * 100 / 200 = 127.5 -> 128
  EXPECT_EQ(out[bl], 0);    // farthest
  EXPECT_EQ(out[br], 255);
  EXPECT_EQ(out[768 + tl], 0);    // gray 10: darkest
  EXPECT_EQ(out[768 + tr], 85);   // 255 * 1 / 3
  EXPECT_EQ(out[768 + bl], 170);  // 255 * 2 / 3
  EXPECT_EQ(out[768 + br], 255);
  int empty_depth = 0, empty_gray = 0;
  for (int i = 0; i < 768; ++i) {
    empty_depth += out[i] == 7;
    empty_gray += out[768 + i] == 9;
  }
  EXPECT_EQ(empty_depth, 764);
  EXPECT_EQ(empty_gray, 764);
}

// Millimetres, a 48 x 64 mm box: 2 mm per cell; the mean of a cell's samples.
TEST(Pattern, MillimetreCellsAndMeans) {
  PatternParams p;
  p.depth_trim_per_mille = 0;
  p.min_samples = 1;
  const PatternBuilder b = Builder(p);
  std::vector<HeadSample> head = {
      S(-24, -32, 900, 0, 0, 50),  S(23, 31, 1000, 0, 0, 200),  // the box corners
      S(-23, -31, 903, 0, 0, 51),                                // with the first: cell (0,0)
      S(0, 0, 950, 0, 0, 100),     S(1, 1, 951, 0, 0, 103),      // cell (16, 12): 2 mm cells
  };
  std::vector<uint8_t> out(1536);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.filled_cells, 3);
  EXPECT_EQ(st.z_min_mm, 902);  // round((900 + 903) / 2) = 901.5 -> 902
  EXPECT_EQ(st.z_max_mm, 1000);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[16 * 24 + 12], 128);       // z 951 (950.5 -> 951): 255 * 49 / 98 = 127.5 -> 128
  EXPECT_EQ(out[31 * 24 + 23], 0);
  EXPECT_EQ(out[768 + 0], 0);              // grays 51 (50.5 -> 51), 102 (101.5 -> 102), 200
  EXPECT_EQ(out[768 + 16 * 24 + 12], 128);  // 255 * 1 / 2 = 127.5 -> 128
  EXPECT_EQ(out[768 + 31 * 24 + 23], 255);
}

TEST(Pattern, NearestCentreTakesTheCentralSample) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.cell_rule = CellRule::kNearestCentre;
  p.depth_trim_per_mille = 0;
  p.min_samples = 1;
  const PatternBuilder b = Builder(p);
  // A 48 x 64 px box (2 px cells): pixel u sits at grid position u / 2, so
  // pixel (1, 1) is the centre of cell (0, 0). Other cells: gray 15 and 30.
  // Equalised: if cell (0, 0) holds gray 10 it reads 0, if 20 it reads 128.
  std::vector<HeadSample> head = {S(0, 0, 1000, 0, 0, 10), S(0, 0, 1000, 1, 1, 20), S(0, 0, 1100, 10, 10, 15),
                                  S(0, 0, 1200, 47, 63, 30)};
  std::vector<uint8_t> out(768);
  ASSERT_EQ(b.Build(head, PatternVariant::kGray, out), Status::kOk);
  EXPECT_EQ(out[0], 128);  // the centre sample (gray 20)
  EXPECT_EQ(out[5 * 24 + 5], 0);
  // (0, 1) and (1, 0) are equally far from the centre: the earlier sample wins.
  head[0].u = 0, head[0].v = 1;
  head[1].u = 1, head[1].v = 0;
  ASSERT_EQ(b.Build(head, PatternVariant::kGray, out), Status::kOk);
  EXPECT_EQ(out[0], 0);  // gray 10
  std::swap(head[0], head[1]);
  ASSERT_EQ(b.Build(head, PatternVariant::kGray, out), Status::kOk);
  EXPECT_EQ(out[0], 128);  // gray 20
}

// Step 3b: a cell between two filled cells (in a row or a column) takes the
// mean of its filled 4-neighbours; a cell with filled neighbours on one side
// of each line only stays empty.
TEST(Pattern, FillsOneCellHoles) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.depth_trim_per_mille = 0;
  p.min_samples = 1;
  const PatternBuilder b = Builder(p);
  // Cells (row v, column u) of a 24 x 32 px box (corners pin the box).
  const std::vector<HeadSample> head = {
      S(0, 0, 1000, 0, 0, 10),    S(0, 0, 1400, 23, 31, 250),  // box corners
      S(0, 0, 1100, 4, 10, 20),   S(0, 0, 1200, 6, 10, 40),    // (10,5) lies between: z 1150, gray 30
      S(0, 0, 1300, 5, 9, 100),                                // and above it: 3 neighbours -> z 1200, gray 53
      S(0, 0, 1000, 12, 20, 60),  S(0, 0, 1300, 12, 22, 80),   // (21,12) between vertically: z 1150, gray 70
      S(0, 0, 1000, 15, 5, 90),   S(0, 0, 1000, 16, 6, 90),    // a diagonal pair: (5,16), (6,15) stay empty
  };
  std::vector<uint8_t> out(1536);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.filled_holes, 2);
  EXPECT_EQ(st.filled_cells, 11);
  // depth = round(255 (1400 - z) / 400)
  EXPECT_EQ(out[10 * 24 + 5], 128);   // z = (1100 + 1200 + 1300) / 3 = 1200: 255 * 200 / 400 = 127.5
  EXPECT_EQ(out[21 * 24 + 12], 159);  // z 1150: 255 * 250 / 400 = 159.4
  // Gray over the 11 filled cells 10 20 40 53 60 70 80 90 90 100 250 (cdf_min 1, N 11):
  EXPECT_EQ(out[768 + 10 * 24 + 5], 77);    // gray round(160 / 3) = 53: 255 * 3 / 10 = 76.5
  EXPECT_EQ(out[768 + 21 * 24 + 12], 128);  // gray 70: 255 * 5 / 10 = 127.5
  EXPECT_EQ(out[5 * 24 + 16], 0);     // empty: filled neighbours on one side of each line
  EXPECT_EQ(out[6 * 24 + 15], 0);
  p.fill_holes = false;
  const PatternBuilder nofill = Builder(p);
  ASSERT_EQ(nofill.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.filled_holes, 0);
  EXPECT_EQ(st.filled_cells, 9);
  EXPECT_EQ(out[10 * 24 + 5], 0);
}

TEST(Pattern, UniformGrayAndFlatDepth) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.min_samples = 1;
  const PatternBuilder b = Builder(p);
  std::vector<HeadSample> head;
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 24; ++u) head.push_back(S(0, 0, 1500, u, v, 77));
  std::vector<uint8_t> out(1536);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.filled_cells, 768);
  EXPECT_EQ(st.z_min_mm, 1500);
  EXPECT_EQ(st.z_max_mm, 1501);
  for (int i = 0; i < 768; ++i) {
    ASSERT_EQ(out[i], 255);
    ASSERT_EQ(out[768 + i], 128);
  }
}

TEST(Pattern, DepthSpanAndTrim) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.min_samples = 1;
  p.depth_trim_per_mille = 0;
  p.depth_span_mm = 100;
  const PatternBuilder b = Builder(p);
  const std::vector<HeadSample> head = {S(0, 0, 1000, 0, 0, 0), S(0, 0, 1050, 23, 31, 0), S(0, 0, 1400, 5, 5, 0)};
  std::vector<uint8_t> out(768);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kDepth, out, &st), Status::kOk);
  EXPECT_EQ(st.z_max_mm, 1100);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[31 * 24 + 23], 128);  // 255 * 50 / 100 = 127.5
  EXPECT_EQ(out[5 * 24 + 5], 0);      // beyond the span: clamped
}

TEST(Pattern, BoxTrimDropsOutliers) {
  PatternParams p;
  p.grid = PatternGrid::kPixels;
  p.min_samples = 1;
  p.box_trim_per_mille = 50;  // 5 % at each end
  const PatternBuilder b = Builder(p);
  std::vector<HeadSample> head;
  for (int v = 100; v < 132; ++v)
    for (int u = 200; u < 224; ++u) head.push_back(S(0, 0, 1500, u, v, 77));
  head.push_back(S(0, 0, 1500, 600, 400, 77));  // one stray pixel far away
  head.push_back(S(0, 0, 1500, 0, 0, 77));
  std::vector<uint8_t> out(768);
  PatternStats st;
  ASSERT_EQ(b.Build(head, PatternVariant::kGray, out, &st), Status::kOk);
  // k = floor(770 * 50 / 1000) = 38 samples at each end of u and of v.
  EXPECT_EQ(st.box_x_lo, 201);  // u 200 has 32 samples (+ the stray 0): the 39th smallest is 201
  EXPECT_EQ(st.box_x_hi, 222);
  EXPECT_EQ(st.box_y_lo, 101);  // 24 samples per row + 1 stray: the 39th smallest is in row 101
  EXPECT_EQ(st.box_y_hi, 130);
  EXPECT_EQ(st.samples, 22 * 30);
}

// ---- the double reference on random clouds -----------------------------------

std::vector<HeadSample> RandomHead(Pcg32& rng, int n, bool wild) {
  std::vector<HeadSample> head;
  const int32_t cx = rng.NextInRange(-500, 500), cy = rng.NextInRange(-400, 400);
  const int32_t cz = rng.NextInRange(800, 3500);
  const int32_t hw = rng.NextInRange(5, 120), hh = rng.NextInRange(5, 160);
  const int32_t cu = rng.NextInRange(0, 639), cv = rng.NextInRange(0, 479);
  const int32_t gray_lo = rng.NextInRange(0, 200), gray_span = rng.NextInRange(0, 255 - gray_lo);
  for (int i = 0; i < n; ++i) {
    const int32_t dx = rng.NextInRange(-hw, hw), dy = rng.NextInRange(-hh, hh);
    HeadSample s = S(cx + dx, cy + dy, cz + rng.NextInRange(-80, 80), cu + dx / 3, cv + dy / 3,
                     gray_lo + rng.NextInRange(0, gray_span));
    if (wild && rng.NextBelow(50) == 0) {  // invalid or extreme samples
      switch (rng.NextBelow(5)) {
        case 0: s.z_mm = 0; break;
        case 1: s.z_mm = rng.NextInRange(-100000, 100000); break;
        case 2: s.x_mm = rng.NextBelow(2) ? INT32_MAX : INT32_MIN; break;
        case 3: s.u = static_cast<int16_t>(rng.NextBelow(2) ? INT16_MAX : -1); break;
        default: s.z_mm = kMaxSampleDepthMm; break;
      }
    }
    head.push_back(s);
  }
  return head;
}

TEST(Pattern, MatchesTheDoubleReferenceOnRandomClouds) {
  Pcg32 rng(2024);
  int built = 0;
  for (int trial = 0; trial < 600; ++trial) {
    PatternParams p;
    p.grid = rng.NextBelow(2) ? PatternGrid::kPixels : PatternGrid::kMillimetres;
    p.cell_rule = rng.NextBelow(2) ? CellRule::kNearestCentre : CellRule::kMean;
    p.box_trim_per_mille = rng.NextBelow(3) == 0 ? 0 : rng.NextInRange(0, 100);
    p.depth_trim_per_mille = rng.NextInRange(0, 200);
    p.depth_span_mm = rng.NextBelow(3) == 0 ? rng.NextInRange(1, 2000) : 0;
    p.min_samples = rng.NextInRange(1, 64);
    p.empty_depth = static_cast<uint8_t>(rng.NextBelow(256));
    p.empty_gray = static_cast<uint8_t>(rng.NextBelow(256));
    p.fill_holes = rng.NextBelow(4) != 0;
    p.fill_spans = rng.NextBelow(2) != 0;
    p.centred_window = p.grid == PatternGrid::kMillimetres && rng.NextBelow(3) == 0;
    const PatternBuilder b = Builder(p);
    const PatternVariant v = static_cast<PatternVariant>(rng.NextBelow(3));
    const int n = trial < 20 ? static_cast<int>(rng.NextInRange(1, 8)) : static_cast<int>(rng.NextInRange(1, 2048));
    const std::vector<HeadSample> head = RandomHead(rng, n, trial % 3 == 0);
    // A centre near the cloud's (its first sample), up to 60 mm off.
    const PointMm centre{head[0].x_mm == INT32_MAX || head[0].x_mm == INT32_MIN ? 0 : head[0].x_mm + rng.NextInRange(-60, 60),
                         head[0].y_mm + rng.NextInRange(-60, 60), head[0].z_mm};
    PatternStats want_st;
    const std::vector<uint8_t> want = Reference(head, p, v, &want_st, &centre);
    // The output span sits between guard bytes that must stay untouched.
    const size_t size = static_cast<size_t>(PatternInputs(v));
    std::vector<uint8_t> buf(size + 64, 0x5A);
    std::span<uint8_t> out(buf.data() + 32, size);
    PatternStats st;
    const Status s = b.Build(head, v, out, &st, &centre);
    for (size_t i = 0; i < 32; ++i) {
      ASSERT_EQ(buf[i], 0x5A);
      ASSERT_EQ(buf[32 + size + i], 0x5A);
    }
    if (want.empty()) {
      ASSERT_EQ(s, Status::kNoData) << trial;
      continue;
    }
    ASSERT_EQ(s, Status::kOk) << trial;
    ++built;
    ASSERT_EQ(std::vector<uint8_t>(out.begin(), out.end()), want) << "trial " << trial;
    EXPECT_EQ(st.samples, want_st.samples);
    EXPECT_EQ(st.filled_cells, want_st.filled_cells);
    EXPECT_EQ(st.filled_holes, want_st.filled_holes);
    EXPECT_EQ(st.z_min_mm, want_st.z_min_mm);
    EXPECT_EQ(st.z_max_mm, want_st.z_max_mm);
  }
  EXPECT_GT(built, 500);
}

TEST(Pattern, VariantsAreTheHalvesOfGrayDepth) {
  Pcg32 rng(7);
  const PatternBuilder b = Builder(PatternParams{});
  const std::vector<HeadSample> head = RandomHead(rng, 1500, false);
  std::vector<uint8_t> both(1536), gray(768), depth(768);
  ASSERT_EQ(b.Build(head, PatternVariant::kGrayDepth, both), Status::kOk);
  ASSERT_EQ(b.Build(head, PatternVariant::kGray, gray), Status::kOk);
  ASSERT_EQ(b.Build(head, PatternVariant::kDepth, depth), Status::kOk);
  EXPECT_TRUE(std::equal(depth.begin(), depth.end(), both.begin()));
  EXPECT_TRUE(std::equal(gray.begin(), gray.end(), both.begin() + 768));
}

TEST(Pattern, NoHeap) {
  Pcg32 rng(11);
  const std::vector<HeadSample> head = RandomHead(rng, 2048, true);
  for (CellRule rule : {CellRule::kMean, CellRule::kNearestCentre}) {
    PatternParams p;
    p.cell_rule = rule;
    p.box_trim_per_mille = 20;
    const PatternBuilder b = Builder(p);
    std::vector<uint8_t> out(1536);
    PatternStats st;
    Status s = Status::kUnsupported;
    const int64_t allocs = test::CountAllocations([&] { s = b.Build(head, PatternVariant::kGrayDepth, out, &st); });
    EXPECT_EQ(s, Status::kOk);
    EXPECT_EQ(allocs, 0);
  }
}

// ---- refusals ---------------------------------------------------------------

TEST(Pattern, RefusesBadParams) {
  PatternBuilder b;
  PatternParams p;
  p.box_trim_per_mille = 101;
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  p = {};
  p.depth_trim_per_mille = -1;
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  p = {};
  p.depth_span_mm = 2001;
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  p = {};
  p.min_samples = 0;
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  p = {};
  p.grid = static_cast<PatternGrid>(2);
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  p = {};
  p.cell_rule = static_cast<CellRule>(9);
  EXPECT_EQ(b.Init(p), Status::kInvalidArgument);
  std::vector<uint8_t> out(1536);
  const std::vector<HeadSample> head(100, S(0, 0, 1000, 1, 1, 1));
  EXPECT_EQ(b.Build(head, PatternVariant::kGray, out), Status::kNotInitialised);
}

TEST(Pattern, RefusesBadInput) {
  PatternParams p;
  p.min_samples = 10;
  const PatternBuilder b = Builder(p);
  std::vector<uint8_t> out(1536, 0x33);
  std::vector<HeadSample> head;
  for (int i = 0; i < 9; ++i) head.push_back(S(i, i, 1000 + i, i, i, i));
  PatternStats st;
  st.samples = -5;
  EXPECT_EQ(b.Build({}, PatternVariant::kGrayDepth, out, &st), Status::kNoData);
  EXPECT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kNoData);  // 9 < 10
  head.push_back(S(0, 0, 0, 0, 0, 0));                                              // invalid: still 9
  EXPECT_EQ(b.Build(head, PatternVariant::kGrayDepth, out, &st), Status::kNoData);
  EXPECT_EQ(st.samples, -5);
  EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](uint8_t x) { return x == 0x33; }));
  head.push_back(S(5, 5, 1000, 5, 5, 5));
  EXPECT_EQ(b.Build(head, PatternVariant::kGrayDepth, std::span<uint8_t>(out.data(), 1535)),
            Status::kCapacityExceeded);
  EXPECT_EQ(b.Build(head, PatternVariant::kGray, std::span<uint8_t>(out.data(), 767)), Status::kCapacityExceeded);
  EXPECT_EQ(b.Build(head, static_cast<PatternVariant>(3), out), Status::kInvalidArgument);
  EXPECT_EQ(b.Build(head, PatternVariant::kGray, std::span<uint8_t>(out.data(), 768)), Status::kOk);
  const std::vector<HeadSample> many(kMaxPatternSamples + 1, S(0, 0, 1000, 0, 0, 0));
  EXPECT_EQ(b.Build(many, PatternVariant::kGray, out), Status::kCapacityExceeded);
}

}  // namespace
}  // namespace hpe::pose
