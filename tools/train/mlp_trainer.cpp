#include "tools/train/mlp_trainer.h"

#include <algorithm>
#include <cmath>

#include "engine/core/prng.h"
#include "tools/train/split.h"

namespace hpe::train {
namespace {

using Eigen::ArrayXXf;
using Eigen::MatrixXf;
using Eigen::RowVectorXf;
using Eigen::VectorXf;

// One flat parameter vector: W1 (hidden x inputs, column-major), b1, w2, b2.
struct Layout {
  int inputs, hidden;
  Eigen::Index w1() const { return 0; }
  Eigen::Index b1() const { return static_cast<Eigen::Index>(inputs) * hidden; }
  Eigen::Index w2() const { return b1() + hidden; }
  Eigen::Index b2() const { return w2() + hidden; }
  Eigen::Index size() const { return b2() + 1; }
};

struct Net {
  Layout l;
  VectorXf theta;
  Eigen::Map<const MatrixXf> W1() const { return {theta.data() + l.w1(), l.hidden, l.inputs}; }
  Eigen::Map<const VectorXf> B1() const { return {theta.data() + l.b1(), l.hidden}; }
  Eigen::Map<const VectorXf> W2() const { return {theta.data() + l.w2(), l.hidden}; }
  float B2() const { return theta[l.b2()]; }
};

ArrayXXf Sigmoid(const ArrayXXf& a) { return (1.0f + (-a).exp()).inverse(); }

// Forward pass of columns [begin, begin + n): hidden activations and output.
void Forward(const Net& net, const Eigen::Ref<const MatrixXf>& x, MatrixXf* h, RowVectorXf* y) {
  MatrixXf a = net.W1() * x;
  a.colwise() += net.B1();
  *h = Sigmoid(a.array()).matrix();
  RowVectorXf z = net.W2().transpose() * *h;
  z.array() += net.B2();
  *y = Sigmoid(z.array()).matrix();
}

// Loss and gradient over the columns of x (targets t), mean over them. With
// `keep` (hidden x columns, each 0 or 1 / (1 - p)), the hidden activations are
// multiplied by it (inverted dropout: the network is used without it).
// huber (> 0, on the 0..1 output): the Huber loss, quadratic within
// +-huber of the target and linear beyond (the gradient's error clamped);
// 0: (y - t)^2 / 2.
double PointLoss(double e, double huber) {
  const double a = std::fabs(e);
  return huber <= 0 || a <= huber ? 0.5 * e * e : huber * (a - 0.5 * huber);
}

double Gradient(const Net& net, const Eigen::Ref<const MatrixXf>& x, const Eigen::Ref<const RowVectorXf>& t,
                VectorXf* g, const MatrixXf* keep = nullptr, double huber = 0) {
  MatrixXf h;
  RowVectorXf y;
  Forward(net, x, &h, &y);
  if (keep != nullptr) {
    h.array() *= keep->leftCols(x.cols()).array();
    RowVectorXf z = net.W2().transpose() * h;
    z.array() += net.B2();
    y = Sigmoid(z.array()).matrix();
  }
  const float m = static_cast<float>(x.cols());
  RowVectorXf e = y - t;
  double loss = 0;
  for (Eigen::Index i = 0; i < e.size(); ++i) loss += PointLoss(e[i], huber);
  loss /= static_cast<double>(m);
  if (huber > 0) {
    const float d = static_cast<float>(huber);
    e = e.array().min(d).max(-d).matrix();
  }
  const RowVectorXf dz = (e.array() * y.array() * (1.0f - y.array())).matrix() / m;
  const Layout& l = net.l;
  g->resize(l.size());
  g->segment(l.w2(), l.hidden) = h * dz.transpose();
  (*g)[l.b2()] = dz.sum();
  MatrixXf da;
  if (keep != nullptr) {
    // h here is keep * s(a): d/da = keep * s (1 - s), with s = h / keep where keep > 0.
    const ArrayXXf k = keep->leftCols(x.cols()).array();
    const ArrayXXf sa = (k > 0).select(h.array() / k, 0.0f);
    da = ((net.W2() * dz).array() * k * sa * (1.0f - sa)).matrix();
  } else {
    da = ((net.W2() * dz).array() * h.array() * (1.0f - h.array())).matrix();
  }
  Eigen::Map<MatrixXf>(g->data() + l.w1(), l.hidden, l.inputs).noalias() = da * x.transpose();
  g->segment(l.b1(), l.hidden) = da.rowwise().sum();
  return loss;
}

// Mean loss and mean |angle error| of the columns of x, in blocks.
void Evaluate(const Net& net, const MatrixXf& x, const RowVectorXf& t, double* mse, double* mae_deg, double huber = 0) {
  constexpr Eigen::Index kBlock = 2048;
  double se = 0, ae = 0;
  MatrixXf h;
  RowVectorXf y;
  for (Eigen::Index b = 0; b < x.cols(); b += kBlock) {
    const Eigen::Index n = std::min(kBlock, x.cols() - b);
    Forward(net, x.middleCols(b, n), &h, &y);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double e = static_cast<double>(y[i]) - static_cast<double>(t[b + i]);
      se += PointLoss(e, huber);
      ae += std::fabs(e);
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(x.cols()));
  *mse = se / n;
  *mae_deg = tools::kAngleSpanDeg * ae / n;
}

RowVectorXf Targets(const std::vector<double>& deg) {
  RowVectorXf t(static_cast<Eigen::Index>(deg.size()));
  for (size_t i = 0; i < deg.size(); ++i) {
    t[static_cast<Eigen::Index>(i)] = static_cast<float>(std::clamp(tools::DegreesToOutput(deg[i]), 0.0, 1.0));
  }
  return t;
}

// Uniform in [-1, 1) from the top 24 bits of a PCG32 word (exact in float).
float Uniform(Pcg32* rng) { return static_cast<float>(static_cast<int32_t>(rng->NextU32() >> 8) - (1 << 23)) / 8388608.0f; }

tools::FloatMlp ToFloatMlp(const Net& net) {
  tools::FloatMlp f;
  f.inputs = net.l.inputs;
  f.hidden = net.l.hidden;
  f.w1.resize(static_cast<size_t>(f.inputs) * static_cast<size_t>(f.hidden));
  const auto w1 = net.W1();
  for (int j = 0; j < f.hidden; ++j) {
    for (int i = 0; i < f.inputs; ++i) f.w1[static_cast<size_t>(j) * static_cast<size_t>(f.inputs) + i] = w1(j, i);
  }
  f.b1.assign(net.B1().data(), net.B1().data() + f.hidden);
  f.w2.assign(net.W2().data(), net.W2().data() + f.hidden);
  f.b2 = net.B2();
  return f;
}

Net FromFloatMlp(const tools::FloatMlp& f) {
  Net net{{f.inputs, f.hidden}, VectorXf()};
  net.theta.resize(net.l.size());
  Eigen::Map<MatrixXf> w1(net.theta.data(), f.hidden, f.inputs);
  for (int j = 0; j < f.hidden; ++j) {
    for (int i = 0; i < f.inputs; ++i) w1(j, i) = f.w1[static_cast<size_t>(j) * static_cast<size_t>(f.inputs) + i];
  }
  for (int j = 0; j < f.hidden; ++j) {
    net.theta[net.l.b1() + j] = f.b1[static_cast<size_t>(j)];
    net.theta[net.l.w2() + j] = f.w2[static_cast<size_t>(j)];
  }
  net.theta[net.l.b2()] = f.b2;
  return net;
}

}  // namespace

const char* TrainMethodName(TrainMethod m) {
  switch (m) {
    case TrainMethod::kBackprop: return "backprop";
    case TrainMethod::kRprop: return "rprop";
    case TrainMethod::kAdam: return "adam";
  }
  return "?";
}

bool ParseTrainMethod(const std::string& s, TrainMethod* m) {
  for (TrainMethod c : {TrainMethod::kBackprop, TrainMethod::kRprop, TrainMethod::kAdam}) {
    if (s == TrainMethodName(c)) {
      *m = c;
      return true;
    }
  }
  return false;
}

void FixEigenBlocking() { Eigen::setCpuCacheSizes(32 * 1024, 256 * 1024, 2 * 1024 * 1024); }

MatrixXf PatternMatrix(const uint8_t* bytes, int inputs, const std::vector<size_t>& rows) {
  MatrixXf x(inputs, static_cast<Eigen::Index>(rows.size()));
  for (size_t c = 0; c < rows.size(); ++c) {
    const uint8_t* p = bytes + rows[c] * static_cast<size_t>(inputs);
    for (int i = 0; i < inputs; ++i) x(i, static_cast<Eigen::Index>(c)) = static_cast<float>(p[i]) / 255.0f;
  }
  return x;
}

double LossAndGradient(const tools::FloatMlp& net, const Eigen::MatrixXf& x, const Eigen::RowVectorXf& t,
                       const Eigen::MatrixXf* keep, tools::FloatMlp* gradient, double huber) {
  const Net n = FromFloatMlp(net);
  Net g{n.l, VectorXf()};
  const double loss = Gradient(n, x, t, &g.theta, keep, huber);
  *gradient = ToFloatMlp(g);
  return loss;
}

std::vector<double> PredictDegrees(const tools::FloatMlp& f, const MatrixXf& x) {
  const Net net = FromFloatMlp(f);
  std::vector<double> out;
  out.reserve(static_cast<size_t>(x.cols()));
  MatrixXf h;
  RowVectorXf y;
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index b = 0; b < x.cols(); b += kBlock) {
    const Eigen::Index n = std::min(kBlock, x.cols() - b);
    Forward(net, x.middleCols(b, n), &h, &y);
    for (Eigen::Index i = 0; i < n; ++i) out.push_back(tools::OutputToDegrees(y[i]));
  }
  return out;
}

TrainResult TrainMlp(const MatrixXf& train_x, const std::vector<double>& train_deg, const MatrixXf& cross_x,
                     const std::vector<double>& cross_deg, const TrainOptions& o,
                     const std::function<void(const EpochError&)>& on_epoch) {
  const int inputs = static_cast<int>(train_x.rows());
  const double huber = o.huber_deg / tools::kAngleSpanDeg;
  Net net{{inputs, o.hidden}, VectorXf()};
  const Layout& l = net.l;
  net.theta.resize(l.size());
  Pcg32 rng(o.seed, 0x3e1u);
  const float r1 = std::sqrt(3.0f / static_cast<float>(inputs)), r2 = std::sqrt(3.0f / static_cast<float>(o.hidden));
  for (Eigen::Index i = 0; i < l.b1(); ++i) net.theta[i] = r1 * Uniform(&rng);
  for (Eigen::Index i = l.b1(); i < l.w2(); ++i) net.theta[i] = 0.0f;
  for (Eigen::Index i = l.w2(); i < l.b2(); ++i) net.theta[i] = r2 * Uniform(&rng);
  net.theta[l.b2()] = 0.0f;

  const RowVectorXf t_train = Targets(train_deg), t_cross = Targets(cross_deg);
  // The training error of the curve is measured on at most 4096 training
  // patterns (every k-th), so that it costs little next to an epoch.
  const Eigen::Index n = train_x.cols();
  const Eigen::Index stride = std::max<Eigen::Index>(1, (n + 4095) / 4096);
  MatrixXf train_probe(inputs, (n + stride - 1) / stride);
  RowVectorXf t_probe(train_probe.cols());
  for (Eigen::Index c = 0, k = 0; c < n; c += stride, ++k) {
    train_probe.col(k) = train_x.col(c);
    t_probe[k] = t_train[c];
  }

  TrainResult res;
  // The weights the curve, early stopping and the result see: the weights
  // themselves, or with weight_average their running (Polyak) average.
  const bool averaging = o.weight_average > 0;
  const float keep_avg = static_cast<float>(o.weight_average);
  Net avg{l, net.theta};
  auto seen = [&]() -> const Net& { return averaging ? avg : net; };
  auto average = [&] {
    if (averaging) avg.theta = keep_avg * avg.theta + (1.0f - keep_avg) * net.theta;
  };
  auto record = [&](int epoch) {
    EpochError e;
    e.epoch = epoch;
    Evaluate(seen(), train_probe, t_probe, &e.train_mse, &e.train_mae_deg, huber);
    Evaluate(seen(), cross_x, t_cross, &e.cross_mse, &e.cross_mae_deg, huber);
    res.curve.push_back(e);
    if (on_epoch) on_epoch(e);
    return e;
  };
  EpochError e0 = record(0);
  double best = e0.cross_mse;
  res.net = ToFloatMlp(seen());
  res.best_epoch = 0;
  res.best_cross_mae_deg = e0.cross_mae_deg;

  const Eigen::Index P = l.size();
  VectorXf g(P), s1 = VectorXf::Zero(P), s2 = VectorXf::Zero(P), step;
  const double lr = o.learning_rate > 0 ? o.learning_rate
                    : o.method == TrainMethod::kBackprop ? 0.05
                    : o.method == TrainMethod::kAdam     ? 0.001
                                                         : 0.01;
  if (o.method == TrainMethod::kRprop) step = VectorXf::Constant(P, static_cast<float>(lr));
  int64_t adam_t = 0;
  const Eigen::Index batch = std::max(1, o.batch);
  MatrixXf xb(inputs, batch);
  const float wd = static_cast<float>(o.weight_decay);
  auto decay = [&](VectorXf* grad) {
    if (wd == 0.0f) return;
    grad->segment(l.w1(), l.b1()) += wd * net.theta.segment(l.w1(), l.b1());
    grad->segment(l.w2(), l.hidden) += wd * net.theta.segment(l.w2(), l.hidden);
  };
  RowVectorXf tb(batch);
  // Dropout (adam and backprop): inputs set to 0 (an empty cell) and hidden
  // units silenced at random, the rest scaled by 1 / (1 - p); its own PCG32
  // stream, so the runs stay deterministic.
  Pcg32 drop_rng(o.seed, 0xd20bu);
  const float pin = static_cast<float>(o.input_dropout), phid = static_cast<float>(o.hidden_dropout);
  const uint32_t in_cut = static_cast<uint32_t>(static_cast<double>(pin) * 4294967296.0);
  const uint32_t hid_cut = static_cast<uint32_t>(static_cast<double>(phid) * 4294967296.0);
  MatrixXf keep(o.hidden, batch);
  for (int epoch = 1; epoch <= o.max_epochs; ++epoch) {
    if (o.method == TrainMethod::kRprop) {
      // iRprop-: step sizes grow by 1.2 while the gradient keeps its sign,
      // shrink by 0.5 when it flips (and that weight then rests one epoch).
      Gradient(net, train_x, t_train, &g, nullptr, huber);
      decay(&g);
      for (Eigen::Index i = 0; i < P; ++i) {
        const float prod = g[i] * s1[i];
        if (prod > 0) {
          step[i] = std::min(step[i] * 1.2f, 1.0f);
        } else if (prod < 0) {
          step[i] = std::max(step[i] * 0.5f, 1e-7f);
          g[i] = 0;
        }
        net.theta[i] -= (g[i] > 0 ? step[i] : g[i] < 0 ? -step[i] : 0.0f);
        s1[i] = g[i];
      }
      average();
    } else {
      const std::vector<size_t> order =
          Shuffled(static_cast<size_t>(n), o.seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(epoch));
      for (Eigen::Index b = 0; b < n; b += batch) {
        const Eigen::Index m = std::min(batch, n - b);
        for (Eigen::Index k = 0; k < m; ++k) {
          const Eigen::Index c = static_cast<Eigen::Index>(order[static_cast<size_t>(b + k)]);
          xb.col(k) = train_x.col(c);
          tb[k] = t_train[c];
        }
        if (pin > 0) {
          const float scale = 1.0f / (1.0f - pin);
          for (Eigen::Index k = 0; k < m; ++k) {
            for (Eigen::Index i = 0; i < inputs; ++i) xb(i, k) = drop_rng.NextU32() < in_cut ? 0.0f : xb(i, k) * scale;
          }
        }
        if (phid > 0) {
          const float scale = 1.0f / (1.0f - phid);
          for (Eigen::Index k = 0; k < m; ++k) {
            for (Eigen::Index j = 0; j < o.hidden; ++j) keep(j, k) = drop_rng.NextU32() < hid_cut ? 0.0f : scale;
          }
        }
        Gradient(net, xb.leftCols(m), tb.leftCols(m), &g, phid > 0 ? &keep : nullptr, huber);
        decay(&g);
        if (o.method == TrainMethod::kBackprop) {
          s1 = static_cast<float>(o.momentum) * s1 - static_cast<float>(lr) * g;
          net.theta += s1;
        } else {
          ++adam_t;
          constexpr float b1 = 0.9f, b2 = 0.999f, eps = 1e-8f;
          s1 = b1 * s1 + (1 - b1) * g;
          s2 = b2 * s2 + (1 - b2) * g.cwiseProduct(g);
          const float c1 = 1.0f - std::pow(b1, static_cast<float>(adam_t));
          const float c2 = 1.0f - std::pow(b2, static_cast<float>(adam_t));
          net.theta.array() -= static_cast<float>(lr) * (s1.array() / c1) / ((s2.array() / c2).sqrt() + eps);
        }
        average();
      }
    }
    const EpochError e = record(epoch);
    if (e.cross_mse < best) {
      best = e.cross_mse;
      res.net = ToFloatMlp(seen());
      res.best_epoch = epoch;
      res.best_cross_mae_deg = e.cross_mae_deg;
    } else if (epoch - res.best_epoch >= o.patience) {
      break;
    }
  }
  return res;
}

}  // namespace hpe::train
