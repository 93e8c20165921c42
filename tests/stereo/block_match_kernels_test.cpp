// Every SIMD kernel against its scalar twin, bit for bit, on random input; the
// whole matcher on real pairs is compared in stereo_quality_test.cpp.
#include "engine/stereo/block_match_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "engine/core/prng.h"
#include "engine/stereo/stereo_matcher.h"

namespace hpe::stereo::kernels {
namespace {

const KernelSet& S() { return ScalarKernels(); }
const KernelSet& V() { return SimdKernels(); }

// One row of winner-take-all results (RowWta's arrays) owned by a test.
struct WtaRow {
  explicit WtaRow(int n) : best(n), c1(n), c2(n), cm(n), cp(n) {}
  RowWta view() { return {best.data(), c1.data(), c2.data(), cm.data(), cp.data()}; }
  std::vector<int16_t> best, c1, c2, cm, cp;
};

// The SIMD twins of this build and CPU: on x86-64 SSE2 and, where the CPU
// has it, AVX2 (SimdKernels() picks one; both are checked).
std::vector<const KernelSet*> Twins() {
#if defined(__SSE2__)
  std::vector<const KernelSet*> t{&Sse2Kernels()};
#if defined(HPE_STEREO_HAVE_AVX2_KERNELS)
  if (Avx2Usable()) t.push_back(&Avx2Kernels());
#endif
  return t;
#else
  return {&SimdKernels()};
#endif
}

// Every target the product is built for has a SIMD path, and it is the one
// SimdKernels() gives (no silent fallback to the scalar twins).
TEST(StereoKernels, SimdPathIsNamed) {
  EXPECT_STREQ(S().name, "scalar");
#if defined(__SSE2__)
#if defined(HPE_STEREO_HAVE_AVX2_KERNELS)
  EXPECT_STREQ(V().name, Avx2Usable() ? "avx2" : "sse2");
  RecordProperty("avx2_usable", Avx2Usable() ? 1 : 0);
#else
  EXPECT_STREQ(V().name, "sse2");
#endif
#elif defined(__ARM_NEON)
  EXPECT_STREQ(V().name, "neon");
#else
  FAIL() << "no SIMD kernels on this target: SimdKernels() is " << V().name;
#endif
  EXPECT_STRNE(V().name, "scalar");
}

TEST(StereoKernels, PopcountMatchesBitLoop) {
  Pcg32 rng(9);
  for (int i = 0; i < 1000; ++i) {
    const uint32_t v = rng.NextU32();
    int n = 0;
    for (int b = 0; b < 32; ++b) n += static_cast<int>((v >> b) & 1u);
    ASSERT_EQ(scalar::Popcount32(v), n);
  }
  EXPECT_EQ(scalar::Popcount32(~0u), 32);
}

struct TwinCase {
  int nd;  // disparities
  const KernelSet* set;
};

class KernelTwins : public ::testing::TestWithParam<TwinCase> {
 protected:
  const KernelSet& T() const { return *GetParam().set; }
};

TEST_P(KernelTwins, ColumnUpdateSadAndCensus) {
  const int nd = GetParam().nd;
  const int w = 97;
  Pcg32 rng(static_cast<uint64_t>(nd));
  std::vector<uint8_t> la(w), ls(w), ra(w + nd), rs(w + nd);
  std::vector<uint32_t> la64(w), ls64(w), ra64(w + nd), rs64(w + nd);
  for (auto* v : {&la, &ls, &ra, &rs}) for (auto& x : *v) x = static_cast<uint8_t>(rng.NextBelow(63));
  for (auto* v : {&la64, &ls64, &ra64, &rs64}) {
    for (auto& x : *v) x = rng.NextU32();
  }
  std::vector<int16_t> a(static_cast<size_t>(w) * nd), b;
  for (auto& x : a) x = static_cast<int16_t>(rng.NextBelow(1200) + 64);
  b = a;
  S().column_update_sad(la.data(), ra.data(), ls.data(), rs.data(), 3, w - 2, w, nd, a.data());
  T().column_update_sad(la.data(), ra.data(), ls.data(), rs.data(), 3, w - 2, w, nd, b.data());
  ASSERT_EQ(a, b);
  S().column_update_census(la64.data(), ra64.data(), ls64.data(), rs64.data(), 0, w, w, nd, a.data());
  T().column_update_census(la64.data(), ra64.data(), ls64.data(), rs64.data(), 0, w, w, nd, b.data());
  ASSERT_EQ(a, b);
  // The largest costs the matcher can meet: prefiltered values 0 against 2 * 31
  // (SAD 62 a pixel), census codes of 32 opposite bits, column sums at the
  // window's maximum (kMaxWindowCost) before the update.
  for (size_t i = 0; i < la.size(); ++i) la[i] = i % 2 ? 62 : 0;
  for (size_t i = 0; i < ra.size(); ++i) ra[i] = i % 2 ? 0 : 62;
  for (auto& x : ls) x = 31;
  for (auto& x : rs) x = 31;
  for (size_t i = 0; i < la64.size(); ++i) la64[i] = i % 2 ? ~0u : 0;
  for (size_t i = 0; i < ra64.size(); ++i) ra64[i] = i % 2 ? 0 : ~0u;
  for (auto& x : ls64) x = 0;
  for (auto& x : rs64) x = 0;
  for (auto& x : a) x = static_cast<int16_t>(kMaxWindowCost - 62);
  b = a;
  S().column_update_sad(la.data(), ra.data(), ls.data(), rs.data(), 0, w, w, nd, a.data());
  T().column_update_sad(la.data(), ra.data(), ls.data(), rs.data(), 0, w, w, nd, b.data());
  ASSERT_EQ(a, b);
  for (auto& x : a) x = static_cast<int16_t>(kMaxWindowCost - 32);
  b = a;
  S().column_update_census(la64.data(), ra64.data(), ls64.data(), rs64.data(), 0, w, w, nd, a.data());
  T().column_update_census(la64.data(), ra64.data(), ls64.data(), rs64.data(), 0, w, w, nd, b.data());
  ASSERT_EQ(a, b);
  EXPECT_EQ(*std::max_element(a.begin(), a.end()), kMaxWindowCost);
}

// The ring update over a column of rows equals the update that recomputes
// the leaving row's costs (the scalar ColumnUpdateCensus), in every twin.
TEST_P(KernelTwins, ColumnUpdateCensusRing) {
  const int nd = GetParam().nd;
  const int w = 61, x0 = 3, x1 = w - 2, rows = 12, block = 5;
  Pcg32 rng(700u + static_cast<uint64_t>(nd));
  std::vector<std::vector<uint32_t>> l(rows, std::vector<uint32_t>(w)), rr(rows, std::vector<uint32_t>(w + nd));
  for (int y = 0; y < rows; ++y) {
    for (auto& x : l[y]) x = rng.NextU32();
    for (auto& x : rr[y]) x = y % 5 == 4 ? ~l[y][0] : rng.NextU32();  // some rows at the largest cost, 32
  }
  const size_t row_bytes = static_cast<size_t>(x1 - x0) * nd;
  std::vector<int16_t> want(static_cast<size_t>(w) * nd, 0), got_s = want, got_t = want;
  std::vector<uint8_t> ring_s(row_bytes * block, 0xee), ring_t = ring_s;
  const std::vector<uint32_t> zero(w + nd, 0);
  for (int y = 0; y < rows; ++y) {
    const bool sub = y >= block;
    const int ys = y - block;
    // Reference: the leaving row's costs recomputed (ys < 0: subtract popcount(0 ^ 0) = 0).
    S().column_update_census(l[y].data(), rr[y].data(), sub ? l[ys].data() : zero.data(),
                             sub ? rr[ys].data() : zero.data(), x0, x1, w, nd, want.data());
    uint8_t* ss = ring_s.data() + static_cast<size_t>(y % block) * row_bytes;
    uint8_t* st = ring_t.data() + static_cast<size_t>(y % block) * row_bytes;
    S().column_update_census_ring(l[y].data(), rr[y].data(), ss, sub, x0, x1, w, nd, got_s.data());
    T().column_update_census_ring(l[y].data(), rr[y].data(), st, sub, x0, x1, w, nd, got_t.data());
    ASSERT_EQ(want, got_s) << "row " << y;
    ASSERT_EQ(want, got_t) << "row " << y;
    ASSERT_EQ(ring_s, ring_t) << "row " << y;
  }
}

TEST_P(KernelTwins, AggregateArgMinSecondRightBest) {
  const int nd = GetParam().nd;
  Pcg32 rng(100u + static_cast<uint64_t>(nd));
  for (int round = 0; round < 400; ++round) {
    std::vector<int16_t> sums(nd), add(nd), sub(nd);
    // Few distinct values in some rounds so that ties are common.
    const uint32_t spread = round % 3 == 0 ? 4 : 20000;
    for (int k = 0; k < nd; ++k) {
      sums[k] = static_cast<int16_t>(rng.NextBelow(spread) + 1300);
      add[k] = static_cast<int16_t>(round % 3 == 0 ? 0 : rng.NextBelow(1300));
      sub[k] = static_cast<int16_t>(round % 3 == 0 ? 0 : rng.NextBelow(1300));
    }
    std::vector<int16_t> c1(nd), k1(nd);
    for (int k = 0; k < nd; ++k) {
      c1[k] = static_cast<int16_t>(rng.NextBelow(spread) + 1300);
      k1[k] = static_cast<int16_t>(rng.NextBelow(128));
    }
    std::vector<int16_t> s1 = sums, s2 = sums, c2 = c1, k2 = k1;
    const bool with_rb = round % 2 == 0;
    int16_t m1 = 0, m2 = 0, u1 = 0, u2 = 0;
    const int32_t b1 = S().aggregate_arg_min(s1.data(), add.data(), sub.data(), nd, with_rb ? c1.data() : nullptr,
                                             with_rb ? k1.data() : nullptr, &m1, &u1);
    const int32_t b2 = T().aggregate_arg_min(s2.data(), add.data(), sub.data(), nd, with_rb ? c2.data() : nullptr,
                                             with_rb ? k2.data() : nullptr, &m2, &u2);
    ASSERT_EQ(u1, u2);
    ASSERT_EQ(b1, b2);
    ASSERT_EQ(m1, m2);
    ASSERT_EQ(s1, s2);
    ASSERT_EQ(c1, c2);
    ASSERT_EQ(k1, k2);
    // The reference itself, by brute force.
    int32_t bb = 0;
    for (int k = 1; k < nd; ++k) bb = s1[k] < s1[bb] ? k : bb;
    int16_t second = INT16_MAX;
    for (int k = 0; k < nd; ++k) second = (k < bb - 1 || k > bb + 1) && s1[k] < second ? s1[k] : second;
    ASSERT_EQ(b1, bb);
    ASSERT_EQ(u1, second);
  }
}

TEST(StereoKernels, SmoothRowTwinsAtEveryLength) {
  Pcg32 rng(515);
  const int w = 120;
  std::vector<uint8_t> a(w), b(w), c(w);
  for (int round = 0; round < 6; ++round) {
    for (int i = 0; i < w; ++i) {
      a[static_cast<size_t>(i)] = static_cast<uint8_t>(round == 0 ? 255 : rng.NextBelow(256));
      b[static_cast<size_t>(i)] = static_cast<uint8_t>(round == 0 ? 255 : rng.NextBelow(256));
      c[static_cast<size_t>(i)] = static_cast<uint8_t>(round == 0 ? 255 : rng.NextBelow(256));
    }
    for (int x0 : {1, 2, 17}) {
      for (int n = 1; n <= 80 && x0 + n <= w - 1; ++n) {
        std::vector<uint8_t> ref(w, 0xAB);
        S().smooth_row(a.data(), b.data(), c.data(), x0, x0 + n, ref.data());
        for (int x = 0; x < w; ++x) {
          auto v = [&](int i) { return a[static_cast<size_t>(i)] + 2 * b[static_cast<size_t>(i)] + c[static_cast<size_t>(i)]; };
          const int want = x >= x0 && x < x0 + n ? (v(x - 1) + 2 * v(x) + v(x + 1) + 8) / 16 : 0xAB;
          ASSERT_EQ(ref[static_cast<size_t>(x)], want) << x;
        }
        for (const KernelSet* k : Twins()) {
          std::vector<uint8_t> out(w, 0xAB);
          k->smooth_row(a.data(), b.data(), c.data(), x0, x0 + n, out.data());
          ASSERT_EQ(out, ref) << k->name << " x0 " << x0 << " n " << n;
        }
      }
    }
  }
}

TEST(StereoKernels, CensusRowTwinsAndBitOrder) {
  Pcg32 rng(77);
  const int w = 151;
  std::vector<uint8_t> img(static_cast<size_t>(w) * 7);
  for (int round = 0; round < 20; ++round) {
    for (auto& v : img) v = static_cast<uint8_t>(round % 2 ? rng.NextBelow(256) : 100 + rng.NextBelow(3));
    const uint8_t* rows[7];
    for (int i = 0; i < 7; ++i) rows[i] = img.data() + static_cast<size_t>(i) * w;
    for (const KernelSet* v : Twins()) {
      std::vector<uint32_t> a(w, 0), b(w, 0);
      S().census_row(rows, 4, w - 4, a.data());
      v->census_row(rows, 4, w - 4, b.data());
      ASSERT_EQ(a, b) << v->name;
      S().census_row(rows, 9, 30, a.data());
      v->census_row(rows, 9, 30, b.data());
      ASSERT_EQ(a, b) << v->name;
      S().census_row(rows, 4, 4 + 32 + 31, a.data());  // one 32-pixel step of AVX2, SSE2's and the scalar tail
      v->census_row(rows, 4, 4 + 32 + 31, b.data());
      ASSERT_EQ(a, b) << v->name;
    }
  }
  // Every length from 1 to 80 pixels at three starts: the SIMD twins end with
  // a group that overlaps the one before it; nothing outside [x0, x1) is written.
  for (int x0 : {4, 5, 19}) {
    for (int n = 1; n <= 80 && x0 + n <= w - 4; ++n) {
      const uint8_t* rows[7];
      for (int i = 0; i < 7; ++i) rows[i] = img.data() + static_cast<size_t>(i) * w;
      for (const KernelSet* v : Twins()) {
        std::vector<uint32_t> a(w, 0xDEADBEEFu), b(w, 0xDEADBEEFu);
        S().census_row(rows, x0, x0 + n, a.data());
        v->census_row(rows, x0, x0 + n, b.data());
        ASSERT_EQ(a, b) << v->name << " x0 " << x0 << " n " << n;
        ASSERT_EQ(b[static_cast<size_t>(x0 - 1)], 0xDEADBEEFu);
        ASSERT_EQ(b[static_cast<size_t>(x0 + n)], 0xDEADBEEFu);
      }
    }
  }
  // Bit order: only the first neighbour (top-left) darker -> bit 31; only the
  // last (bottom-right) -> bit 0; (1, 3), the second of row 1 -> bit 31 - 6;
  // a neighbour off the checkerboard (i + j odd) -> no bit.
  std::vector<uint8_t> flat(9 * 7, 50);
  const uint8_t* rows[7];
  for (int i = 0; i < 7; ++i) rows[i] = flat.data() + 9 * i;
  uint32_t code[9] = {};
  flat[0] = 10;
  S().census_row(rows, 4, 5, code);
  EXPECT_EQ(code[4], uint32_t{1} << 31);
  flat[0] = 50;
  flat[9 * 6 + 8] = 10;
  S().census_row(rows, 4, 5, code);
  EXPECT_EQ(code[4], uint32_t{1});
  flat[9 * 6 + 8] = 50;
  flat[9 * 1 + 3] = 10;  // (1, 3): row 0 has 5 (j = 0, 2, .., 8), row 1 starts at j = 1
  S().census_row(rows, 4, 5, code);
  EXPECT_EQ(code[4], uint32_t{1} << (31 - 6));
  flat[9 * 1 + 3] = 50;
  flat[9 * 1 + 2] = 10;  // (1, 2): off the checkerboard
  S().census_row(rows, 4, 5, code);
  EXPECT_EQ(code[4], 0u);
}

TEST_P(KernelTwins, AggregateRow) {
  const int nd = GetParam().nd;
  const int w = 70, r = 4;
  Pcg32 rng(300u + static_cast<uint64_t>(nd));
  std::vector<int16_t> colsum(static_cast<size_t>(w) * nd);
  for (int round = 0; round < 6; ++round) {
    // Rounds 4 and 5: column sums at the largest a window can hold (the row's
    // window sums then reach kMaxWindowCost).
    const int32_t top = kMaxWindowCost / (2 * r + 1);
    for (auto& v : colsum) {
      v = static_cast<int16_t>(round >= 4 ? top - static_cast<int32_t>(rng.NextBelow(round == 4 ? 1 : 40))
                                          : (round % 2 ? rng.NextBelow(1300) : rng.NextBelow(3)));
    }
    for (bool rb : {false, true}) {
      std::vector<int16_t> s1(nd), s2(nd), c1(w + nd, INT16_MAX), k1(w + nd, 0);
      std::vector<int16_t> c2 = c1, k2 = k1;
      WtaRow o1(w), o2(w);
      S().aggregate_row(colsum.data(), nd, r, r, w - r, w, s1.data(), rb ? c1.data() : nullptr,
                        rb ? k1.data() : nullptr, o1.view());
      T().aggregate_row(colsum.data(), nd, r, r, w - r, w, s2.data(), rb ? c2.data() : nullptr,
                        rb ? k2.data() : nullptr, o2.view());
      for (int x = r; x < w - r; ++x) {
        ASSERT_EQ(o1.best[x], o2.best[x]) << x;
        ASSERT_EQ(o1.c1[x], o2.c1[x]) << x;
        ASSERT_EQ(o1.c2[x], o2.c2[x]) << x;
        ASSERT_EQ(o1.cm[x], o2.cm[x]) << x;
        ASSERT_EQ(o1.cp[x], o2.cp[x]) << x;
      }
      ASSERT_EQ(c1, c2);
      ASSERT_EQ(k1, k2);
    }
  }
}

// Random winner-take-all rows as the aggregation makes them (c1 <= cm, cp,
// c2; c2 = INT16_MAX when nothing lies more than one index away), with the
// edge cases mixed in: all-zero costs, flat triples, the largest window cost,
// texture sums at the threshold; every parameter combination and odd ranges
// (the SIMD tails).
TEST_P(KernelTwins, FinishRow) {
  const int nd = GetParam().nd;
  const int w = 83;
  Pcg32 rng(500u + static_cast<uint64_t>(nd));
  WtaRow wta(w);
  std::vector<int16_t> tex(w);
  for (int round = 0; round < 40; ++round) {
    const int32_t top = round % 4 == 3 ? kMaxWindowCost : 1 + static_cast<int32_t>(rng.NextBelow(3000));
    for (int x = 0; x < w; ++x) {
      const int kind = static_cast<int>(rng.NextBelow(8));
      const int32_t c1 = kind == 0 ? 0 : static_cast<int32_t>(rng.NextBelow(static_cast<uint32_t>(top) + 1));
      auto above = [&](int32_t spread) {
        return static_cast<int16_t>(std::min(kMaxWindowCost, c1 + static_cast<int32_t>(rng.NextBelow(static_cast<uint32_t>(spread) + 1))));
      };
      wta.best[x] = static_cast<int16_t>(kind == 1 ? 0 : kind == 2 ? nd - 1 : static_cast<int32_t>(rng.NextBelow(static_cast<uint32_t>(nd))));
      wta.c1[x] = static_cast<int16_t>(c1);
      wta.c2[x] = kind == 3 ? int16_t{INT16_MAX} : kind == 0 ? int16_t{0} : above(c1 / 8 + 3);
      wta.cm[x] = kind == 4 || kind == 0 ? static_cast<int16_t>(c1) : above(top / 4 + 1);
      wta.cp[x] = kind == 4 || kind == 0 ? static_cast<int16_t>(c1) : above(top / 4 + 1);
      if (wta.best[x] == 0) wta.cm[x] = 0;
      if (wta.best[x] == nd - 1) wta.cp[x] = 0;
      tex[x] = static_cast<int16_t>(rng.NextBelow(13672));
    }
    FinishParams p{};
    p.min_disparity = round % 3 == 0 ? -128 : round % 3 == 1 ? 0 : 256;
    p.num_disp = nd;
    p.texture_threshold = round % 5 == 0 ? tex[7] : static_cast<int32_t>(rng.NextBelow(6000));
    p.uniqueness_ratio = round % 4 == 0 ? 0 : round % 4 == 1 ? 5 : round % 4 == 2 ? 15 : 100;
    p.subpixel = round % 8 != 5;
    p.equiangular = round % 2 == 1;
    p.want_conf = round % 7 != 2;
    const bool with_tex = round % 3 != 1;
    const int x0 = static_cast<int>(rng.NextBelow(5)), x1 = w - static_cast<int>(rng.NextBelow(6));
    std::vector<int16_t> d1(w, 7), d2(w, 7);
    std::vector<uint8_t> f1(w, 7), f2(w, 7);
    S().finish_row(wta.view(), with_tex ? tex.data() : nullptr, p, x0, x1, d1.data(), f1.data());
    T().finish_row(wta.view(), with_tex ? tex.data() : nullptr, p, x0, x1, d2.data(), f2.data());
    ASSERT_EQ(d1, d2) << "round " << round;
    ASSERT_EQ(f1, f2) << "round " << round;
  }
}

// The reference's outputs on hand-worked pixels.
TEST(StereoKernels, FinishRowReferenceValues) {
  WtaRow wta(4);
  // x0: c1 100, c2 200: 100 (c2 - c1) = 10000 > 500 passes ratio 5; conf
  // round(255 * 100 / 200) = 128 (127.5 away from zero); parabola offset
  // round(8 (130 - 110) / (130 + 110 - 200)) = round(4) = 4.
  // x1: c2 - c1 = 2 <= floor(100 * 5 / 100) = 5: not unique.
  // x2: texture 99 < 100: invalid. x3: all costs 0: not unique (0 <= 0);
  // without the uniqueness test conf 1 (c2 = 0), offset 0.
  const int16_t best[4] = {10, 3, 5, 0}, c1[4] = {100, 100, 10, 0}, c2[4] = {200, 102, 30, 0};
  const int16_t cm[4] = {130, 120, 20, 0}, cp[4] = {110, 120, 20, 0};
  const int16_t tex[4] = {100, 500, 99, 100};
  for (int x = 0; x < 4; ++x) {
    wta.best[x] = best[x], wta.c1[x] = c1[x], wta.c2[x] = c2[x], wta.cm[x] = cm[x], wta.cp[x] = cp[x];
  }
  FinishParams p{2, 64, 100, 5, true, false, true};
  int16_t d[4];
  uint8_t f[4];
  ScalarKernels().finish_row(wta.view(), tex, p, 0, 4, d, f);
  EXPECT_EQ(d[0], (2 + 10) * 16 + 4);
  EXPECT_EQ(f[0], 128);
  EXPECT_EQ(d[1], INT16_MIN);
  EXPECT_EQ(f[1], 0);
  EXPECT_EQ(d[2], INT16_MIN);
  EXPECT_EQ(d[3], INT16_MIN);
  p.uniqueness_ratio = 0;
  ScalarKernels().finish_row(wta.view(), tex, p, 0, 4, d, f);
  EXPECT_EQ(d[1], (2 + 3) * 16);
  EXPECT_EQ(f[1], 5);  // round(255 * 2 / 102)
  EXPECT_EQ(d[3], 2 * 16);
  EXPECT_EQ(f[3], 1);
  // The V fit: round(8 * 20 / (130 - 100)) = round(5.33) = 5.
  p.equiangular = true;
  ScalarKernels().finish_row(wta.view(), tex, p, 0, 1, d, f);
  EXPECT_EQ(d[0], (2 + 10) * 16 + 5);
}

// Every disparity count the matcher takes (16..128 in steps of 16): the SIMD
// kernels have unrolled cases for each; for every twin.
std::vector<TwinCase> Cases() {
  std::vector<TwinCase> c;
  for (const KernelSet* v : Twins())
    for (int nd : {16, 32, 48, 64, 80, 96, 112, 128}) c.push_back({nd, v});
  return c;
}
INSTANTIATE_TEST_SUITE_P(Stereo, KernelTwins, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<TwinCase>& i) {
                           return std::string(i.param.set->name) + "_" + std::to_string(i.param.nd);
                         });

}  // namespace
}  // namespace hpe::stereo::kernels
