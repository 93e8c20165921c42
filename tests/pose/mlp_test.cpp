// The int8 network: the sigmoid table against exp, every SIMD kernel against
// the scalar one bit for bit, and the quantised network against the float
// oracle (tools/common/float_mlp.h FloatMlpOutput) on engine-built patterns.
#include "engine/pose/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <vector>

#include "engine/core/prng.h"
#include "engine/pose/mlp_kernels.h"
#include "engine/pose/sigmoid_table.h"
#include "tests/pose/pose_test_util.h"
#include "tests/support/heap_guard.h"
#include "tools/common/float_mlp.h"
#include "tools/common/pose_model.h"

namespace hpe::pose {
namespace {

using kernels::MlpKernelSet;

// Under qemu (cross builds) the stand-in training runs fewer epochs on fewer
// shapes (the host runs them all; the int8 arithmetic is the same everywhere,
// which the golden test checks).
#if defined(HPE_POSE_FEW_EPOCHS)
constexpr int kTrainEpochs = 8;
constexpr size_t kMaxCases = 2;
#else
constexpr int kTrainEpochs = 20;
constexpr size_t kMaxCases = 100;
#endif

TEST(Mlp, SigmoidTableIsTheLogistic) {
  for (int i = 0; i < kSigmoidTableSize; ++i) {
    const double x = (i - kSigmoidTableCentre) / static_cast<double>(kSigmoidStepsPerUnit);
    ASSERT_EQ(kSigmoidQ15[i], static_cast<uint16_t>(std::lround(32768.0 / (1.0 + std::exp(-x))))) << i;
  }
}

TEST(Mlp, SigmoidQ15IsWithinTwoStepsOfExp) {
  int worst = 0;
  for (int32_t z = -80000; z <= 80000; z += 7) {
    const double want = 32768.0 / (1.0 + std::exp(-z / 4096.0));
    const int err = static_cast<int>(std::lround(std::fabs(SigmoidQ15(z) - want)));
    worst = std::max(worst, err);
  }
  EXPECT_LE(worst, 2);  // 6e-5
  EXPECT_EQ(SigmoidQ15(0), 16384);
  EXPECT_EQ(SigmoidQ15(INT32_MIN), 0);
  EXPECT_EQ(SigmoidQ15(INT32_MAX), 32768);
  EXPECT_EQ(SigmoidQ15(65536), 32768);
  EXPECT_EQ(SigmoidQ15(-65536), 0);
  // Odd symmetry of the table: s(-z) = 32768 - s(z) at the entries.
  for (int i = 0; i < kSigmoidTableSize; ++i) ASSERT_EQ(kSigmoidQ15[i] + kSigmoidQ15[512 - i], 32768);
}

TEST(MlpKernels, Names) {
  EXPECT_STREQ(kernels::ScalarMlpKernels().name, "scalar");
#if defined(__SSE2__)
  EXPECT_STREQ(kernels::Sse2OrNeonMlpKernels().name, "sse2");
#elif defined(__ARM_NEON)
  EXPECT_STREQ(kernels::Sse2OrNeonMlpKernels().name, "neon");
#else
  FAIL() << "no SIMD networks on this target";
#endif
  std::printf("SimdMlpKernels() on this CPU: %s\n", kernels::SimdMlpKernels().name);
  // The one chosen is a SIMD set, AVX2 where this CPU has it.
  EXPECT_STRNE(kernels::SimdMlpKernels().name, "scalar");
#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
  if (kernels::Avx2Usable()) EXPECT_STREQ(kernels::SimdMlpKernels().name, "avx2");
#endif
}

std::vector<const MlpKernelSet*> Twins() {
  std::vector<const MlpKernelSet*> v = {&kernels::Sse2OrNeonMlpKernels()};
#if defined(HPE_POSE_HAVE_AVX2_KERNEL)
  static const MlpKernelSet avx2{"avx2", kernels::avx2::DotRows};
  if (kernels::Avx2Usable()) v.push_back(&avx2);
#endif
  return v;
}

TEST(MlpKernels, TwinsAgreeBitForBitOnRandomAndExtremeInput) {
  Pcg32 rng(77);
  const int sizes[] = {1, 7, 15, 16, 17, 31, 32, 33, 100, 768, 1000, 1535, 1536};
  for (const MlpKernelSet* twin : Twins()) {
    for (int n : sizes) {
      for (int mode = 0; mode < 5; ++mode) {
        const int rows = mode == 4 ? 128 : static_cast<int>(rng.NextInRange(1, 80));
        // An offset start checks that no alignment is assumed.
        std::vector<uint8_t> xb(static_cast<size_t>(n) + 3);
        std::vector<int8_t> wb(static_cast<size_t>(n) * rows + 5);
        uint8_t* x = xb.data() + 3;
        int8_t* w = wb.data() + 5;
        for (int i = 0; i < n; ++i) {
          x[i] = mode == 1 ? 255 : mode == 2 ? 0 : static_cast<uint8_t>(rng.NextBelow(256));
        }
        for (int i = 0; i < n * rows; ++i) {
          w[i] = mode == 1 ? -128 : mode == 3 ? 127 : static_cast<int8_t>(rng.NextInRange(-128, 127));
        }
        std::vector<int32_t> a(static_cast<size_t>(rows)), b(static_cast<size_t>(rows), 12345);
        kernels::ScalarMlpKernels().dot_rows(x, n, w, rows, a.data());
        twin->dot_rows(x, n, w, rows, b.data());
        ASSERT_EQ(a, b) << twin->name << " n=" << n << " mode=" << mode;
        // And the scalar kernel against a direct 64-bit sum.
        for (int j = 0; j < rows; ++j) {
          int64_t s = 0;
          for (int i = 0; i < n; ++i) s += static_cast<int64_t>(w[static_cast<size_t>(j) * n + i]) * x[i];
          ASSERT_EQ(a[static_cast<size_t>(j)], s);
        }
      }
    }
  }
}

// ---- the quantised network against the float oracle --------------------------

struct Agreement {
  double mean_abs_deg = 0, max_abs_deg = 0, spread_deg = 0;
};

Agreement Compare(const tools::FloatMlp& f, const std::vector<std::vector<uint8_t>>& patterns,
                  const std::vector<double>& mean) {
  tools::OwnedQuantisedMlp q;
  std::string err;
  EXPECT_TRUE(tools::QuantiseMlp(f, mean, &q, &err)) << err;
  const QuantisedMlp net = q.View();
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kOk);
  Agreement a;
  double lo = 1e9, hi = -1e9;
  for (const auto& p : patterns) {
    int32_t y = 0;
    AngleQ8 angle;
    EXPECT_EQ(RunMlp(net, p, kernels::ScalarMlpKernels(), &y, &angle), Status::kOk);
    const double want = tools::OutputToDegrees(tools::FloatMlpOutput(f, p.data()));
    const double d = std::fabs(angle.raw() / 256.0 - want);
    a.mean_abs_deg += d;
    a.max_abs_deg = std::max(a.max_abs_deg, d);
    lo = std::min(lo, want);
    hi = std::max(hi, want);
  }
  a.mean_abs_deg /= static_cast<double>(patterns.size());
  a.spread_deg = hi - lo;
  return a;
}

// Networks trained on engine-built patterns of synthetic heads (the shapes of
// thesis 2.5): the must-show figure, mean |int8 - float| <= 0.3 degrees on
// patterns the networks were not trained on.
TEST(MlpQuantised, TrainedInt8AgreesWithTheFloatNetwork) {
  struct Case {
    PatternVariant v;
    int hidden;
  };
  const Case cases[] = {{PatternVariant::kGrayDepth, 70}, {PatternVariant::kGrayDepth, 60},
                        {PatternVariant::kGrayDepth, 80}, {PatternVariant::kGray, 70}, {PatternVariant::kDepth, 70}};
  uint64_t seed = 1;
  for (size_t ci = 0; ci < std::size(cases) && ci < kMaxCases; ++ci) {
    const Case& c = cases[ci];
    std::vector<double> pans, test_pans;
    const std::vector<std::vector<uint8_t>> train = test::MakePatterns(c.v, 200, 1000 + seed, &pans);
    const std::vector<std::vector<uint8_t>> patterns = test::MakePatterns(c.v, 200, 2000 + seed, &test_pans);
    double rms = 0;
    const tools::FloatMlp f = test::TrainFloatMlp(train, pans, c.hidden, kTrainEpochs, seed++, &rms);
    const Agreement plain = Compare(f, patterns, {});
    const Agreement corrected = Compare(f, patterns, tools::MeanPattern(train));
    std::printf("%-10s %4d x %3d (float rms error %.1f deg in training): float angles over %.1f deg; "
                "|int8 - float| mean %.3f max %.3f deg; bias corrected with the mean training pattern: "
                "mean %.3f max %.3f deg\n",
                PatternVariantName(c.v), PatternInputs(c.v), c.hidden, rms, plain.spread_deg, plain.mean_abs_deg,
                plain.max_abs_deg, corrected.mean_abs_deg, corrected.max_abs_deg);
    EXPECT_GT(plain.spread_deg, 60.0);  // the network does use its range
    EXPECT_LE(plain.mean_abs_deg, 0.3);
    EXPECT_LE(corrected.mean_abs_deg, 0.3);
  }
}

// Random networks, steeper than trained ones: the int8 error grows with the
// steepness; reported, and bounded loosely.
TEST(MlpQuantised, RandomInt8AgreesWithTheFloatNetwork) {
  struct Case {
    PatternVariant v;
    int hidden;
    double s1, s2;
  };
  const Case cases[] = {{PatternVariant::kGrayDepth, 70, 4, 6}, {PatternVariant::kGrayDepth, 60, 8, 10},
                        {PatternVariant::kGray, 70, 4, 6},      {PatternVariant::kDepth, 70, 6, 8},
                        {PatternVariant::kGrayDepth, 128, 4, 16}, {PatternVariant::kGray, 1, 8, 3}};
  uint64_t seed = 1;
  for (size_t ci = 0; ci < std::size(cases) && ci < kMaxCases; ++ci) {
    const Case& c = cases[ci];
    const std::vector<std::vector<uint8_t>> train = test::MakePatterns(c.v, 100, 1000 + seed);
    const std::vector<std::vector<uint8_t>> patterns = test::MakePatterns(c.v, 200, 2000 + seed);
    const tools::FloatMlp f = test::RandomFloatMlp(PatternInputs(c.v), c.hidden, c.s1, c.s2, seed++);
    const Agreement plain = Compare(f, patterns, {});
    const Agreement corrected = Compare(f, patterns, tools::MeanPattern(train));
    std::printf("%-10s %4d x %3d random (%.0f, %.0f): float angles over %.1f deg; |int8 - float| mean %.3f max "
                "%.3f deg; bias corrected: mean %.3f max %.3f deg\n",
                PatternVariantName(c.v), PatternInputs(c.v), c.hidden, c.s1, c.s2, plain.spread_deg,
                plain.mean_abs_deg, plain.max_abs_deg, corrected.mean_abs_deg, corrected.max_abs_deg);
    EXPECT_LE(corrected.mean_abs_deg, 0.6);
  }
}

TEST(MlpQuantised, SimdForwardPassEqualsScalarAndDoesNotAllocate) {
  const std::vector<std::vector<uint8_t>> patterns = test::MakePatterns(PatternVariant::kGrayDepth, 50, 5);
  const tools::FloatMlp f = test::RandomFloatMlp(1536, 70, 4, 6, 9);
  tools::OwnedQuantisedMlp q;
  std::string err;
  ASSERT_TRUE(tools::QuantiseMlp(f, {}, &q, &err));
  const QuantisedMlp net = q.View();
  for (const auto& p : patterns) {
    int32_t ys = 0, yv = 0;
    AngleQ8 as, av;
    ASSERT_EQ(RunMlp(net, p, kernels::ScalarMlpKernels(), &ys, &as), Status::kOk);
    int64_t allocs = 0;
    {
      hpe::test::HeapGuard g;
      ASSERT_EQ(RunMlp(net, p, kernels::SimdMlpKernels(), &yv, &av), Status::kOk);
      allocs = g.allocations();
    }
    EXPECT_EQ(allocs, 0);
    ASSERT_EQ(ys, yv);
    ASSERT_EQ(as, av);
  }
  EXPECT_EQ(RunMlp(net, std::span<const uint8_t>(patterns[0].data(), 1535), kernels::ScalarMlpKernels(), nullptr,
                   nullptr),
            Status::kCapacityExceeded);
}

// Extreme integer networks: no overflow (UBSan), outputs stay in range.
TEST(MlpQuantised, ExtremeNetworksSaturate) {
  Pcg32 rng(3);
  std::vector<int8_t> w1(1536 * 128);
  std::vector<uint8_t> p(1536);
  for (int trial = 0; trial < 40; ++trial) {
    QuantisedMlp net;
    net.inputs = trial % 2 ? 1536 : 768;
    net.hidden = trial % 3 ? 128 : 1;
    for (auto& w : w1) w = trial % 4 == 0 ? -128 : trial % 4 == 1 ? 127 : static_cast<int8_t>(rng.NextInRange(-128, 127));
    for (auto& x : p) x = trial % 5 == 0 ? 255 : static_cast<uint8_t>(rng.NextBelow(256));
    net.w1 = w1.data();
    for (int j = 0; j < net.hidden; ++j) {
      net.b1[j] = trial % 2 ? INT32_MAX : INT32_MIN + static_cast<int32_t>(rng.NextBelow(5));
      net.m1[j] = trial % 6 == 0 ? INT32_MAX : static_cast<int32_t>(rng.NextU32() >> 1);
      net.s1[j] = static_cast<int8_t>(rng.NextInRange(-31, 30));
      net.w2[j] = static_cast<int16_t>(trial % 2 ? 32767 : -32768);
    }
    net.b2 = trial % 2 ? INT32_MIN : INT32_MAX;
    net.m2 = INT32_MAX;
    net.s2 = static_cast<int8_t>(rng.NextInRange(-31, 30));
    net.angle_at_0_q8 = INT16_MIN;
    net.angle_at_1_q8 = INT16_MAX;
    ASSERT_EQ(ValidateQuantisedMlp(net), Status::kOk);
    int32_t ys = 0, yv = 0;
    AngleQ8 as, av;
    ASSERT_EQ(RunMlp(net, p, kernels::ScalarMlpKernels(), &ys, &as), Status::kOk);
    ASSERT_EQ(RunMlp(net, p, kernels::SimdMlpKernels(), &yv, &av), Status::kOk);
    ASSERT_EQ(ys, yv);
    ASSERT_EQ(as, av);
    ASSERT_GE(ys, 0);
    ASSERT_LE(ys, 32768);
  }
}

TEST(MlpQuantised, OutputToAngleAndValidation) {
  QuantisedMlp net;
  EXPECT_EQ(OutputToAngle(net, 0).raw(), -23040);
  EXPECT_EQ(OutputToAngle(net, 32768).raw(), 23040);
  EXPECT_EQ(OutputToAngle(net, 16384).raw(), 0);
  EXPECT_EQ(OutputToAngle(net, 1).raw(), -23039);  // 46080 / 32768 = 1.41 -> 1
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kInvalidArgument);  // no inputs, no w1
  int8_t w = 0;
  net.inputs = 768;
  net.hidden = 3;
  net.w1 = &w;
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kOk);
  net.s1[2] = 31;
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kInvalidArgument);
  net.s1[2] = 0;
  net.m2 = -1;
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kInvalidArgument);
  net.m2 = 0;
  net.hidden = 129;
  EXPECT_EQ(ValidateQuantisedMlp(net), Status::kInvalidArgument);
}

TEST(MlpQuantised, QuantizeMultiplier) {
  int32_t m = 0, s = 0;
  tools::QuantizeMultiplier(1.0, &m, &s);
  EXPECT_EQ(m, 1 << 30);
  EXPECT_EQ(s, 1);
  tools::QuantizeMultiplier(0.75, &m, &s);
  EXPECT_EQ(m, 3 << 29);
  EXPECT_EQ(s, 0);
  tools::QuantizeMultiplier(std::ldexp(1.0, -40), &m, &s);  // denormalised
  EXPECT_EQ(s, -31);
  EXPECT_EQ(m, 1 << 22);  // 2^22 * 2^(-31 - 31) = 2^-40
  tools::QuantizeMultiplier(0.0, &m, &s);
  EXPECT_EQ(m, 0);
  // Applied with the engine's helper, r * x for a few x.
  for (double r : {0.001, 0.3, 1.7, 123.4}) {
    tools::QuantizeMultiplier(r, &m, &s);
    for (int32_t x : {1000, -777, 123456}) {
      EXPECT_NEAR(MultiplyByQuantizedMultiplier(x, m, s), r * x, 0.5 + 1e-6 * std::fabs(r * x)) << r << " " << x;
    }
  }
}

}  // namespace
}  // namespace hpe::pose
