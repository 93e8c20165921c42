// hpe bench pose: one int8 inference of each network shape against an Eigen
// float forward pass of the same shape (MatrixXf * VectorXf + sigmoid, single
// thread), in the same run, and the pattern builder on a 2048-sample head.
//   hpe bench pose [--quick]      (= build/host/bin/hpe-bench-pose)
// Prints, per shape, the time of each int8 kernel (scalar, the SSE2 / NEON
// twin, AVX2 where the CPU has it) and of Eigen, and ratio= (int8 with the
// kernel the engine picks on this CPU / Eigen). Times are the best of several
// repetitions of a loop over 64 different patterns, int8 and float runs
// interleaved (the machine is shared: the best time is the least disturbed).
// For instruction counts: valgrind --tool=callgrind build/host/bin/hpe-bench-pose --quick
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "engine/pose/mlp.h"
#include "engine/pose/mlp_kernels.h"
#include "engine/pose/pattern.h"
#include "tests/bench/pose_bench_eigen.h"
#include "tests/pose/pose_test_util.h"
#include "tools/common/pose_model.h"

namespace {

using Clock = std::chrono::steady_clock;

double TimeInt8(const hpe::pose::QuantisedMlp& net, const std::vector<std::vector<uint8_t>>& patterns,
                const hpe::pose::kernels::MlpKernelSet& k, int iterations, int repeats, int64_t* sink) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    for (int it = 0; it < iterations; ++it) {
      int32_t y = 0;
      if (hpe::pose::RunMlp(net, patterns[static_cast<size_t>(it) % patterns.size()], k, &y, nullptr) !=
          hpe::Status::kOk) {
        std::abort();
      }
      *sink += y;
    }
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() / iterations);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf("usage: hpe bench pose [--quick]\n\nOne int8 inference of each network shape (768/1536 inputs x "
                "60/70/80 hidden) against an Eigen float forward pass of the same shape, single thread, in one run; "
                "prints the times and ratio= (int8 / float), and the pattern builder's time for a 2048-sample "
                "head. --quick: one short round (for valgrind --tool=callgrind).\n");
    return 0;
  }
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  if (argc > 2 || (argc == 2 && !quick)) {
    std::fprintf(stderr, "hpe bench pose: unknown option '%s' (see --help)\n", argv[argc - 1]);
    return 2;
  }
  const int iterations = quick ? 50 : 1000, repeats = quick ? 1 : 3, rounds = quick ? 1 : 6;
  namespace pose = hpe::pose;
  namespace kernels = hpe::pose::kernels;
  std::vector<const kernels::MlpKernelSet*> ks = {&kernels::ScalarMlpKernels(), &kernels::Sse2OrNeonMlpKernels()};
  const kernels::MlpKernelSet& picked = kernels::SimdMlpKernels();
  if (std::strcmp(picked.name, ks.back()->name) != 0) ks.push_back(&picked);
  std::printf("pose bench: int8 network (engine/pose) vs Eigen float, single thread; engine kernel on this CPU: %s\n",
              picked.name);
  int64_t isink = 0;
  double fsink = 0;
  struct Shape {
    int inputs, hidden;
  };
  const Shape shapes[] = {{768, 70}, {1536, 70}, {768, 60}, {1536, 60}, {768, 80}, {1536, 80}};
  for (const Shape& s : shapes) {
    const pose::PatternVariant v = s.inputs == 768 ? pose::PatternVariant::kGray : pose::PatternVariant::kGrayDepth;
    const std::vector<std::vector<uint8_t>> patterns = pose::test::MakePatterns(v, 64, 7);
    const hpe::tools::FloatMlp f = pose::test::RandomFloatMlp(s.inputs, s.hidden, 4, 6, 11);
    hpe::tools::OwnedQuantisedMlp q;
    std::string err;
    if (!hpe::tools::QuantiseMlp(f, {}, &q, &err)) return 1;
    const pose::QuantisedMlp net = q.View();
    std::vector<std::vector<float>> fx;
    for (const auto& p : patterns) {
      std::vector<float> x(p.size());
      for (size_t i = 0; i < p.size(); ++i) x[i] = p[i] / 255.0f;
      fx.push_back(x);
    }
    hpe::bench::EigenNet* en = hpe::bench::MakeEigenNet(s.inputs, s.hidden, f.w1, f.b1, f.w2, f.b2);
    // Interleave int8 and float runs so both see the same machine load.
    std::vector<double> t_int8(ks.size(), 1e30);
    double t_float = 1e30, t_picked = 1e30;
    for (int round = 0; round < rounds; ++round) {
      for (size_t i = 0; i < ks.size(); ++i) {
        const int n = i == 0 ? iterations / 10 + 1 : iterations;  // the scalar reference is slow
        t_int8[i] = std::min(t_int8[i], TimeInt8(net, patterns, *ks[i], n, repeats, &isink));
      }
      t_picked = std::min(t_picked, TimeInt8(net, patterns, picked, iterations, repeats, &isink));
      t_float = std::min(t_float, hpe::bench::TimeEigenForward(en, fx, iterations, repeats, &fsink));
    }
    hpe::bench::FreeEigenNet(en);
    std::printf("%4d x %3d: ", s.inputs, s.hidden);
    for (size_t i = 0; i < ks.size(); ++i) std::printf("int8 %s %.2f us, ", ks[i]->name, t_int8[i] * 1e6);
    std::printf("eigen float %.2f us; ratio=%.3f (int8 %s / float)", t_float * 1e6, t_picked / t_float, picked.name);
    if (std::strcmp(picked.name, ks[1]->name) != 0) std::printf(", %s/float %.3f", ks[1]->name, t_int8[1] / t_float);
    std::printf("\n");
  }
  // The pattern builder on a 2048-sample head.
  hpe::Pcg32 rng(3);
  const std::vector<hpe::HeadSample> head = pose::test::MakeHead(20, -10, 1800, 6, 2048, rng);
  for (const pose::CellRule rule : {pose::CellRule::kMean, pose::CellRule::kNearestCentre}) {
    for (const int trim : {0, 20}) {
      pose::PatternParams p;
      p.cell_rule = rule;
      p.box_trim_per_mille = trim;
      pose::PatternBuilder b;
      if (b.Init(p) != hpe::Status::kOk) return 1;
      std::vector<uint8_t> out(1536);
      double best = 1e30;
      for (int r = 0; r < repeats * 3; ++r) {
        const auto t0 = Clock::now();
        for (int it = 0; it < iterations / 4 + 1; ++it) {
          if (b.Build(head, pose::PatternVariant::kGrayDepth, out) != hpe::Status::kOk) return 1;
          isink += out[static_cast<size_t>(it) % out.size()];
        }
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() / (iterations / 4 + 1));
      }
      std::printf("pattern builder, %zu samples, %s cells, box trim %d per mille: %.2f us\n", head.size(),
                  rule == pose::CellRule::kMean ? "mean" : "nearest-centre", trim, best * 1e6);
    }
  }
  std::printf("(checksums %lld %.3f)\n", static_cast<long long>(isink), fsink);
  return 0;
}
