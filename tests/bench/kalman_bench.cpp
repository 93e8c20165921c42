// The fixed-point Kalman filter (engine/filter) against the same filter in
// Eigen float (fixed-size 2x2 matrices, the textbook equations), one angle,
// over the same 10 000-frame sequence with gaps, in one run. Prints the time
// per frame of each and ratio= (fixed / Eigen). Speed is reported, never
// asserted.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "engine/core/prng.h"
#include "engine/filter/kalman.h"

namespace {

struct Frame {
  int64_t t_us;
  bool measured;
  int16_t z_raw;
};

const std::vector<Frame>& Sequence() {
  static const std::vector<Frame> seq = [] {
    std::vector<Frame> s;
    hpe::Pcg32 rng(7);
    int64_t t = 0;
    int gap = 0;
    for (int i = 0; i < 10'000; ++i) {
      t += 66'667 + rng.NextInRange(-2000, 2000);
      const double truth = 60.0 * std::sin(i * 0.01);
      const int32_t z = static_cast<int32_t>(std::lround(truth * 256)) + rng.NextInRange(-2000, 2000);
      if (gap == 0 && rng.NextBelow(50) == 0) gap = rng.NextInRange(1, 8);
      s.push_back({t, gap == 0, static_cast<int16_t>(z)});
      if (gap > 0) --gap;
    }
    return s;
  }();
  return seq;
}

hpe::filter::KalmanParams Params() {
  hpe::filter::KalmanParams p;
  p.q_q8 = 3000u * 256u;
  p.r_q8 = 64u * 256u;
  return p;
}

void BM_KalmanFixed(benchmark::State& state) {
  const std::vector<Frame>& seq = Sequence();
  hpe::filter::AngleKalman k;
  if (k.Init(Params()) != hpe::Status::kOk) state.SkipWithError("init");
  for (auto _ : state) {
    k.Reset();
    int32_t sum = 0;
    for (const Frame& f : seq) {
      const hpe::Status s = f.measured ? k.Update(f.t_us, hpe::AngleQ8::FromRaw(f.z_raw)) : k.Predict(f.t_us);
      benchmark::DoNotOptimize(s);
      sum += k.angle().raw();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(seq.size()));
}
BENCHMARK(BM_KalmanFixed);

// The same filter (same rules for gaps) in Eigen float.
class EigenKalman {
 public:
  explicit EigenKalman(const hpe::filter::KalmanParams& p)
      : q_(p.q_q8 / 256.0f), r_(p.r_q8 / 256.0f), reset_(p.reset_after_frames) {}
  void Reset() { valid_ = false; }
  void Update(int64_t t_us, float z) {
    if (!valid_) {
      x_ << z, 0.0f;
      P_ << r_, 0.0f, 0.0f, 10000.0f;
      t_ = t_us;
      valid_ = true;
      missed_ = 0;
      return;
    }
    Propagate(t_us);
    missed_ = 0;
    const Eigen::RowVector2f H(1.0f, 0.0f);
    const float s = (H * P_ * H.transpose())(0, 0) + r_;
    const Eigen::Vector2f K = P_ * H.transpose() / s;
    x_ += K * (z - H * x_);
    P_ = (Eigen::Matrix2f::Identity() - K * H) * P_;
  }
  void Predict(int64_t t_us) {
    if (!valid_) return;
    if (++missed_ >= reset_) {
      valid_ = false;
      return;
    }
    Propagate(t_us);
  }
  float angle() const { return valid_ ? x_(0) : 0.0f; }

 private:
  void Propagate(int64_t t_us) {
    const float dt = static_cast<float>(t_us - t_) * 1e-6f;
    t_ = t_us;
    Eigen::Matrix2f A;
    A << 1.0f, dt, 0.0f, 1.0f;
    Eigen::Matrix2f Q;
    Q << q_ * dt * dt * dt / 3, q_ * dt * dt / 2, q_ * dt * dt / 2, q_ * dt;
    x_ = A * x_;
    P_ = A * P_ * A.transpose() + Q;
  }
  float q_, r_;
  uint32_t reset_;
  bool valid_ = false;
  uint32_t missed_ = 0;
  int64_t t_ = 0;
  Eigen::Vector2f x_;
  Eigen::Matrix2f P_;
};

void BM_KalmanEigenFloat(benchmark::State& state) {
  const std::vector<Frame>& seq = Sequence();
  EigenKalman k(Params());
  for (auto _ : state) {
    k.Reset();
    float sum = 0;
    for (const Frame& f : seq) {
      if (f.measured) {
        k.Update(f.t_us, f.z_raw / 256.0f);
      } else {
        k.Predict(f.t_us);
      }
      sum += k.angle();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(seq.size()));
}
BENCHMARK(BM_KalmanEigenFloat);

// Console output plus the CPU ns per frame of each benchmark, for the ratio
// (CPU time: the machine may be shared).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.iterations > 0) ns_per_frame[r.benchmark_name()] = r.GetAdjustedCPUTime() / 10'000.0;
    }
  }
  std::map<std::string, double> ns_per_frame;
};

}  // namespace

// One pass of each filter over the sequence, outside Google Benchmark, for
// instruction counts:  valgrind --tool=callgrind --toggle-collect='*OnePass*'
//                      build/host/bin/hpe-bench-kalman --one-pass
static __attribute__((noinline)) int32_t FixedOnePass(const std::vector<Frame>& seq) {
  hpe::filter::AngleKalman k;
  if (k.Init(Params()) != hpe::Status::kOk) return 0;
  int32_t sum = 0;
  for (const Frame& f : seq) {
    const hpe::Status s = f.measured ? k.Update(f.t_us, hpe::AngleQ8::FromRaw(f.z_raw)) : k.Predict(f.t_us);
    if (s != hpe::Status::kOk) return 0;
    sum += k.angle().raw();
  }
  return sum;
}

static __attribute__((noinline)) float EigenOnePass(const std::vector<Frame>& seq) {
  EigenKalman k(Params());
  float sum = 0;
  for (const Frame& f : seq) {
    if (f.measured) {
      k.Update(f.t_us, f.z_raw / 256.0f);
    } else {
      k.Predict(f.t_us);
    }
    sum += k.angle();
  }
  return sum;
}

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--one-pass") {
    const std::vector<Frame>& seq = Sequence();
    std::printf("one pass over %zu frames: fixed sum %d, eigen sum %.1f\n", seq.size(), FixedOnePass(seq),
                static_cast<double>(EigenOnePass(seq)));
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto f = reporter.ns_per_frame.find("BM_KalmanFixed");
  const auto e = reporter.ns_per_frame.find("BM_KalmanEigenFloat");
  if (f != reporter.ns_per_frame.end() && e != reporter.ns_per_frame.end()) {
    std::printf("kalman fixed_ns_per_frame=%.2f eigen_float_ns_per_frame=%.2f ratio=%.3f\n", f->second, e->second,
                f->second / e->second);
  }
  benchmark::Shutdown();
  return 0;
}
