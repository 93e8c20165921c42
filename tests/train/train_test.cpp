// hpe train's pieces: the Eigen trainer learns a known function, is
// deterministic and stops early on the cross-evaluation set; the splits keep
// persons apart; the pattern cache round-trips and refuses what is not its own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include "engine/core/prng.h"
#include "engine/pose/pattern.h"
#include "tools/common/float_mlp.h"
#include "tools/train/curve.h"
#include "tools/train/mlp_trainer.h"
#include "tools/train/pattern_set.h"
#include "tools/train/split.h"

namespace hpe::train {
namespace {

// Patterns of 48 random bytes whose angle is a linear function of three of
// them: angle = -60 + 120 (0.5 p5 + 0.3 p17 + 0.2 p40) / 255 degrees.
struct Synthetic {
  std::vector<uint8_t> bytes;
  std::vector<double> deg;
};
constexpr int kInputs = 48;
double TrueAngle(const uint8_t* p) { return -60.0 + 120.0 * (0.5 * p[5] + 0.3 * p[17] + 0.2 * p[40]) / 255.0; }
Synthetic MakeSynthetic(int n, uint64_t seed) {
  Synthetic s;
  Pcg32 rng(seed);
  s.bytes.resize(static_cast<size_t>(n) * kInputs);
  for (uint8_t& b : s.bytes) b = static_cast<uint8_t>(rng.NextU32() >> 24);
  for (int i = 0; i < n; ++i) s.deg.push_back(TrueAngle(s.bytes.data() + static_cast<size_t>(i) * kInputs));
  return s;
}
std::vector<size_t> All(int n) {
  std::vector<size_t> v(static_cast<size_t>(n));
  for (size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

// Mean |error| on the test set through the double oracle of float_mlp.h (not
// the trainer's own Eigen forward pass).
double OracleTestMae(const tools::FloatMlp& net, const Synthetic& test) {
  double e = 0;
  for (size_t i = 0; i < test.deg.size(); ++i) {
    e += std::fabs(tools::OutputToDegrees(tools::FloatMlpOutput(net, test.bytes.data() + i * kInputs)) - test.deg[i]);
  }
  return e / static_cast<double>(test.deg.size());
}

struct Trained {
  TrainResult r;
  double test_mae;
};
Trained TrainSynthetic(TrainMethod m, int epochs, uint64_t seed = 7, double input_dropout = 0,
                       double hidden_dropout = 0, double weight_average = 0) {
  const Synthetic tr = MakeSynthetic(2000, 1), cr = MakeSynthetic(300, 2), te = MakeSynthetic(300, 3);
  TrainOptions o;
  o.weight_average = weight_average;
  o.input_dropout = input_dropout;
  o.hidden_dropout = hidden_dropout;
  o.hidden = 8;
  o.max_epochs = epochs;
  o.patience = epochs;
  o.method = m;
  o.seed = seed;
  o.batch = 16;
  const TrainResult r = TrainMlp(PatternMatrix(tr.bytes.data(), kInputs, All(2000)), tr.deg,
                                 PatternMatrix(cr.bytes.data(), kInputs, All(300)), cr.deg, o, {});
  return {r, OracleTestMae(r.net, te)};
}

TEST(TrainMlp, AdamLearnsALinearFunctionOfThreePixels) {
  const Trained t = TrainSynthetic(TrainMethod::kAdam, 60);
  ASSERT_TRUE(t.r.net.Valid());
  EXPECT_EQ(t.r.net.inputs, kInputs);
  EXPECT_EQ(t.r.net.hidden, 8);
  // Before training the error is that of a constant output (about 17 deg);
  // the target is linear in three inputs: well under 2 degrees.
  EXPECT_GT(t.r.curve.front().cross_mae_deg, 10.0);
  std::printf("adam: test mean |error| %.3f deg (best epoch %d)\n", t.test_mae, t.r.best_epoch);
  EXPECT_LT(t.test_mae, 2.0) << "adam, best epoch " << t.r.best_epoch;
  EXPECT_NEAR(t.r.best_cross_mae_deg, t.test_mae, 1.0);
}

TEST(TrainMlp, RpropAndBackpropLearnItToo) {
  const Trained rp = TrainSynthetic(TrainMethod::kRprop, 300);
  std::printf("rprop: test mean |error| %.3f deg\n", rp.test_mae);
  EXPECT_LT(rp.test_mae, 2.5) << "rprop";
  const Trained bp = TrainSynthetic(TrainMethod::kBackprop, 60);
  std::printf("backprop: test mean |error| %.3f deg\n", bp.test_mae);
  EXPECT_LT(bp.test_mae, 3.0) << "backprop";
}

// Dropout is a training-time noise only: the network still learns the
// function (the oracle forward pass, without dropout, on new patterns), runs
// stay deterministic, and the weights differ from a run without it.
TEST(TrainMlp, DropoutStillLearnsAndStaysDeterministic) {
  // The target hangs on three single inputs and the net has 8 hidden units,
  // so dropout costs accuracy here (measured: 0.83 deg without, 2.95 with
  // hidden 0.2, 1.67 with input 0.02, 5.6 with input 0.1, where one of the
  // three is gone in 27 % of the steps); it must still learn.
  const Trained h = TrainSynthetic(TrainMethod::kAdam, 60, 7, 0, 0.2), in = TrainSynthetic(TrainMethod::kAdam, 60, 7, 0.02, 0);
  std::printf("adam with hidden dropout 0.2: %.3f deg, input dropout 0.02: %.3f deg\n", h.test_mae, in.test_mae);
  EXPECT_LT(h.test_mae, 4.0);
  EXPECT_LT(in.test_mae, 2.5);
  const Trained b = TrainSynthetic(TrainMethod::kAdam, 3, 7, 0.1, 0.2), c = TrainSynthetic(TrainMethod::kAdam, 3, 7, 0.1, 0.2);
  EXPECT_EQ(b.r.net.w1, c.r.net.w1);
  EXPECT_NE(b.r.net.w1, TrainSynthetic(TrainMethod::kAdam, 3, 7).r.net.w1);
  EXPECT_NE(b.r.net.w1, TrainSynthetic(TrainMethod::kAdam, 3, 7, 0.1, 0).r.net.w1);
  EXPECT_NE(TrainSynthetic(TrainMethod::kAdam, 3, 7, 0, 0.2).r.net.w1, TrainSynthetic(TrainMethod::kAdam, 3, 7).r.net.w1);
}

// Polyak averaging: the averaged weights still learn the function (oracle
// forward pass on new patterns), runs stay deterministic and differ from the
// plain run; with D = 0.999999 the averaged weights hardly leave their start
// (375 steps move them by about 0.04 %), so the curve's cross-evaluation error
// stays at epoch 0's while the plain weights' falls.
TEST(TrainMlp, WeightAveragingLearnsAndUsesTheAverage) {
  const Trained a = TrainSynthetic(TrainMethod::kAdam, 60, 7, 0, 0, 0.99);
  std::printf("adam with weight averaging 0.99: test mean |error| %.3f deg\n", a.test_mae);
  EXPECT_LT(a.test_mae, 2.0);
  const Trained b = TrainSynthetic(TrainMethod::kAdam, 3, 7, 0, 0, 0.9), c = TrainSynthetic(TrainMethod::kAdam, 3, 7, 0, 0, 0.9);
  EXPECT_EQ(b.r.net.w1, c.r.net.w1);
  const Trained plain = TrainSynthetic(TrainMethod::kAdam, 3, 7);
  EXPECT_NE(b.r.net.w1, plain.r.net.w1);
  const Trained still = TrainSynthetic(TrainMethod::kAdam, 3, 7, 0, 0, 0.999999);
  ASSERT_EQ(still.r.curve.size(), 4u);
  ASSERT_EQ(plain.r.curve.size(), 4u);
  EXPECT_EQ(still.r.curve[0].cross_mae_deg, plain.r.curve[0].cross_mae_deg);  // the same start
  EXPECT_NEAR(still.r.curve[3].cross_mae_deg, still.r.curve[0].cross_mae_deg, 0.5);
  EXPECT_LT(plain.r.curve[3].cross_mae_deg, plain.r.curve[0].cross_mae_deg - 3.0);
  std::printf("cross-evaluation error after 0 and 3 epochs: plain %.2f -> %.2f, averaged with 0.999999 %.2f -> %.2f deg\n",
              plain.r.curve[0].cross_mae_deg, plain.r.curve[3].cross_mae_deg, still.r.curve[0].cross_mae_deg,
              still.r.curve[3].cross_mae_deg);
}

// The loss of the contract in double, from a flat parameter vector in
// FloatMlp order (w1 row-major, b1, w2, b2): h_j = keep_j s(a_j) (keep = 1
// without dropout), y = s(w2 . h + b2), loss = mean (y - t)^2 / 2.
double OracleLoss(const std::vector<double>& th, int inputs, int hidden, const Eigen::MatrixXf& x,
                  const Eigen::RowVectorXf& t, const Eigen::MatrixXf* keep, double huber = 0) {
  auto sig = [](double a) { return 1.0 / (1.0 + std::exp(-a)); };
  const size_t b1 = static_cast<size_t>(inputs) * static_cast<size_t>(hidden), w2 = b1 + hidden, b2 = w2 + hidden;
  double loss = 0;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    double z = th[b2];
    for (int j = 0; j < hidden; ++j) {
      double a = th[b1 + j];
      for (int i = 0; i < inputs; ++i) a += th[static_cast<size_t>(j) * inputs + i] * x(i, c);
      z += th[w2 + j] * (keep ? (*keep)(j, c) : 1.0) * sig(a);
    }
    const double e = sig(z) - t[c];
    loss += huber > 0 && std::fabs(e) > huber ? huber * (std::fabs(e) - 0.5 * huber) : 0.5 * e * e;
  }
  return loss / static_cast<double>(x.cols());
}

// The trainer's analytic gradient (with and without a hidden-dropout mask)
// against central differences of the double oracle, parameter by parameter.
TEST(TrainMlp, GradientMatchesFiniteDifferencesWithAndWithoutHiddenDropout) {
  constexpr int kIn = 6, kHidden = 5, kCols = 9;
  Pcg32 rng(99);
  auto uniform = [&] { return static_cast<double>(rng.NextU32()) / 4294967296.0; };
  tools::FloatMlp net;
  net.inputs = kIn;
  net.hidden = kHidden;
  for (int k = 0; k < kIn * kHidden; ++k) net.w1.push_back(static_cast<float>(2 * uniform() - 1));
  for (int k = 0; k < kHidden; ++k) net.b1.push_back(static_cast<float>(uniform() - 0.5));
  for (int k = 0; k < kHidden; ++k) net.w2.push_back(static_cast<float>(4 * uniform() - 2));
  net.b2 = 0.25f;
  Eigen::MatrixXf x(kIn, kCols), keep(kHidden, kCols);
  Eigen::RowVectorXf t(kCols);
  for (int c = 0; c < kCols; ++c) {
    for (int i = 0; i < kIn; ++i) x(i, c) = static_cast<float>(uniform());
    for (int j = 0; j < kHidden; ++j) keep(j, c) = uniform() < 0.3 ? 0.0f : static_cast<float>(1.0 / 0.7);
    t[c] = static_cast<float>(uniform());
  }
  std::vector<double> th;
  for (float v : net.w1) th.push_back(v);
  for (float v : net.b1) th.push_back(v);
  for (float v : net.w2) th.push_back(v);
  th.push_back(net.b2);
  const Eigen::MatrixXf* const masks[] = {nullptr, &keep};
  // Squared error, and the Huber loss 0.1 wide (about half the errors here
  // are wider: both of its pieces are checked).
  for (const double huber : {0.0, 0.1}) {
    for (const Eigen::MatrixXf* k : masks) {
      tools::FloatMlp g;
      const double loss = LossAndGradient(net, x, t, k, &g, huber);
      EXPECT_NEAR(loss, OracleLoss(th, kIn, kHidden, x, t, k, huber), 1e-6);
      if (huber > 0) {
        EXPECT_LT(loss, OracleLoss(th, kIn, kHidden, x, t, k)) << "no error beyond the quadratic piece";
      }
      std::vector<double> analytic;
      for (float v : g.w1) analytic.push_back(v);
      for (float v : g.b1) analytic.push_back(v);
      for (float v : g.w2) analytic.push_back(v);
      analytic.push_back(g.b2);
      ASSERT_EQ(analytic.size(), th.size());
      double largest = 0;
      for (size_t p = 0; p < th.size(); ++p) {
        constexpr double kEps = 1e-5;
        std::vector<double> up = th, down = th;
        up[p] += kEps;
        down[p] -= kEps;
        const double fd =
            (OracleLoss(up, kIn, kHidden, x, t, k, huber) - OracleLoss(down, kIn, kHidden, x, t, k, huber)) / (2 * kEps);
        EXPECT_NEAR(analytic[p], fd, 1e-5 + 1e-3 * std::fabs(fd))
            << "parameter " << p << (k ? " with dropout" : "") << " huber " << huber;
        largest = std::max(largest, std::fabs(fd));
      }
      EXPECT_GT(largest, 1e-3) << "the check must see gradients, not zeros";
    }
  }
}

TEST(TrainMlp, EigenForwardPassAgreesWithTheDoubleOracle) {
  const Trained t = TrainSynthetic(TrainMethod::kAdam, 5);
  const Synthetic te = MakeSynthetic(200, 9);
  const std::vector<double> p = PredictDegrees(t.r.net, PatternMatrix(te.bytes.data(), kInputs, All(200)));
  ASSERT_EQ(p.size(), 200u);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p[i], tools::OutputToDegrees(tools::FloatMlpOutput(t.r.net, te.bytes.data() + i * kInputs)), 1e-3);
  }
}

TEST(TrainMlp, SameSeedSameWeightsBitForBit) {
  for (TrainMethod m : {TrainMethod::kAdam, TrainMethod::kRprop, TrainMethod::kBackprop}) {
    const Trained a = TrainSynthetic(m, 4, 11), b = TrainSynthetic(m, 4, 11), c = TrainSynthetic(m, 4, 12);
    ASSERT_EQ(a.r.net.w1.size(), b.r.net.w1.size());
    EXPECT_EQ(0, std::memcmp(a.r.net.w1.data(), b.r.net.w1.data(), a.r.net.w1.size() * sizeof(float)))
        << TrainMethodName(m);
    EXPECT_EQ(a.r.net.w2, b.r.net.w2);
    EXPECT_EQ(a.r.net.b1, b.r.net.b1);
    EXPECT_EQ(a.r.net.b2, b.r.net.b2);
    EXPECT_NE(a.r.net.w1, c.r.net.w1) << "another seed, other weights";
  }
}

TEST(TrainMlp, KeepsTheBestCrossEvaluationEpochAndStopsAfterPatience) {
  // Few training patterns, many hidden units: it overfits, cross error rises.
  const Synthetic tr = MakeSynthetic(60, 21), cr = MakeSynthetic(200, 22);
  TrainOptions o;
  o.hidden = 40;
  o.max_epochs = 400;
  o.patience = 15;
  o.method = TrainMethod::kAdam;
  o.learning_rate = 0.01;
  o.batch = 8;
  int calls = 0;
  const TrainResult r = TrainMlp(PatternMatrix(tr.bytes.data(), kInputs, All(60)), tr.deg,
                                 PatternMatrix(cr.bytes.data(), kInputs, All(200)), cr.deg, o,
                                 [&](const EpochError&) { ++calls; });
  ASSERT_FALSE(r.curve.empty());
  EXPECT_EQ(calls, static_cast<int>(r.curve.size()));
  double best = 1e9;
  int best_epoch = -1;
  for (const EpochError& e : r.curve) {
    if (e.cross_mse < best) {
      best = e.cross_mse;
      best_epoch = e.epoch;
    }
  }
  EXPECT_EQ(r.best_epoch, best_epoch);
  EXPECT_LT(r.curve.back().epoch, o.max_epochs) << "early stopping never fired";
  EXPECT_EQ(r.curve.back().epoch, r.best_epoch + o.patience);
  // The kept weights give the best epoch's cross error (oracle forward pass).
  double mae = 0;
  for (size_t i = 0; i < cr.deg.size(); ++i) {
    mae += std::fabs(tools::OutputToDegrees(tools::FloatMlpOutput(r.net, cr.bytes.data() + i * kInputs)) - cr.deg[i]);
  }
  EXPECT_NEAR(mae / 200.0, r.best_cross_mae_deg, 1e-3);
}

TEST(TrainMlp, WeightDecayShrinksTheWeights) {
  const Synthetic tr = MakeSynthetic(500, 31), cr = MakeSynthetic(100, 32);
  double norm[2];
  for (int k = 0; k < 2; ++k) {
    TrainOptions o;
    o.hidden = 8;
    o.max_epochs = 20;
    o.patience = 20;
    o.weight_decay = k == 0 ? 0.0 : 0.05;
    const TrainResult r = TrainMlp(PatternMatrix(tr.bytes.data(), kInputs, All(500)), tr.deg,
                                   PatternMatrix(cr.bytes.data(), kInputs, All(100)), cr.deg, o, {});
    norm[k] = 0;
    for (float w : r.net.w1) norm[k] += static_cast<double>(w) * w;
  }
  EXPECT_LT(norm[1], 0.8 * norm[0]);
}

std::vector<PatternLabel> Labels(int persons, int frames_each) {
  std::vector<PatternLabel> v;
  for (int p = 0; p < persons; ++p) {
    for (int f = 0; f < frames_each; ++f) {
      PatternLabel l;
      l.person = p;
      l.person_key = p;
      l.frame = f;
      v.push_back(l);
    }
  }
  return v;
}

TEST(Split, KnownUsersIs80_10_10OfTheFramesAndCoversEachOnce) {
  const auto labels = Labels(3, 100);
  Split s;
  std::string err;
  ASSERT_TRUE(MakeSplit(labels, SplitMode::kKnown, {}, 5, &s, &err)) << err;
  EXPECT_EQ(s.train.size(), 240u);
  EXPECT_EQ(s.cross.size(), 30u);
  EXPECT_EQ(s.test.size(), 30u);
  std::set<size_t> all(s.train.begin(), s.train.end());
  all.insert(s.cross.begin(), s.cross.end());
  all.insert(s.test.begin(), s.test.end());
  EXPECT_EQ(all.size(), 300u);
  Split t;
  ASSERT_TRUE(MakeSplit(labels, SplitMode::kKnown, {}, 5, &t, &err));
  EXPECT_EQ(s.test, t.test) << "same seed, same sets";
  ASSERT_TRUE(MakeSplit(labels, SplitMode::kKnown, {}, 6, &t, &err));
  EXPECT_NE(s.test, t.test);
}

TEST(Split, UnknownUsersNeverShareAPersonBetweenSets) {
  for (int persons : {3, 5, 10}) {
    const auto labels = Labels(persons, 20);
    Split s;
    std::string err;
    ASSERT_TRUE(MakeSplit(labels, SplitMode::kUnknown, {}, 3, &s, &err)) << err;
    auto persons_of = [&](const std::vector<size_t>& idx) {
      std::set<int32_t> p;
      for (size_t i : idx) p.insert(labels[i].person_key);
      return p;
    };
    const auto a = persons_of(s.train), b = persons_of(s.cross), c = persons_of(s.test);
    for (int32_t p : a) EXPECT_TRUE(!b.count(p) && !c.count(p)) << persons << " persons: " << s.note;
    for (int32_t p : b) EXPECT_FALSE(c.count(p));
    EXPECT_EQ(a.size() + b.size() + c.size(), static_cast<size_t>(persons));
    EXPECT_GE(b.size(), 1u);
    EXPECT_GE(c.size(), 1u);
    EXPECT_EQ(c.size(), static_cast<size_t>(std::max(1L, std::lround(0.2 * persons))));
    EXPECT_EQ(s.train.size() + s.cross.size() + s.test.size(), labels.size());
  }
}

TEST(Split, TwoPersonsCrossEvaluateOnTheTrainingPersonsFrames) {
  const auto labels = Labels(2, 50);
  Split s;
  std::string err;
  ASSERT_TRUE(MakeSplit(labels, SplitMode::kUnknown, {}, 3, &s, &err)) << err;
  EXPECT_EQ(s.test.size(), 50u);
  EXPECT_EQ(s.cross.size(), 5u);
  EXPECT_EQ(s.train.size(), 45u);
  const int32_t test_person = labels[s.test[0]].person_key;
  for (size_t i : s.train) EXPECT_NE(labels[i].person_key, test_person);
  for (size_t i : s.cross) EXPECT_NE(labels[i].person_key, test_person);
}

TEST(Split, NamedTestPersonsAreTheTestSet) {
  const auto labels = Labels(6, 10);
  Split s;
  std::string err;
  ASSERT_TRUE(MakeSplit(labels, SplitMode::kPersons, {4, 1}, 3, &s, &err)) << err;
  EXPECT_EQ(s.test_persons, (std::vector<int32_t>{1, 4}));
  for (size_t i : s.test) EXPECT_TRUE(labels[i].person_key == 1 || labels[i].person_key == 4);
  EXPECT_EQ(s.test.size(), 20u);
  EXPECT_EQ(s.cross_persons.size(), 1u);
  // The note (in the model's provenance) writes runs of persons as ranges.
  std::string train_list;
  for (size_t k = 0; k < s.train_persons.size(); ++k) {
    if (k) train_list += ' ';
    train_list += std::to_string(s.train_persons[k]);
  }
  const std::string want_train = s.cross_persons[0] == 0   ? "2-3 5"
                                 : s.cross_persons[0] == 2 ? "0 3 5"
                                 : s.cross_persons[0] == 3 ? "0 2 5"
                                                           : "0 2-3";
  EXPECT_NE(s.note.find("persons train {" + want_train + "}, cross {" + std::to_string(s.cross_persons[0]) +
                        "}, test {1 4}"),
            std::string::npos)
      << s.note << " (train " << train_list << ")";
  Split many;
  ASSERT_TRUE(MakeSplit(Labels(40, 2), SplitMode::kPersons, {10, 11, 12, 20}, 3, &many, &err)) << err;
  EXPECT_NE(many.note.find("test {10-12 20}"), std::string::npos) << many.note;
  EXPECT_FALSE(MakeSplit(labels, SplitMode::kPersons, {9}, 3, &s, &err));
  EXPECT_FALSE(MakeSplit(labels, SplitMode::kPersons, {0, 1, 2, 3, 4, 5}, 3, &s, &err));
  EXPECT_FALSE(MakeSplit(Labels(1, 10), SplitMode::kUnknown, {}, 3, &s, &err));
}

TEST(PatternCache, RoundTripsAndRefusesAnotherKeyOrACorruptByte) {
  PatternSet set;
  set.inputs = 5;
  PatternLabel l;
  l.angle_deg[0] = 12.5;
  l.angle_deg[1] = -3.25;
  l.angle_deg[2] = 7;
  l.person = 3;
  l.lamp = 1;
  l.frame = 41;
  l.time_us = 123456789;
  l.head_mm[0] = -812;
  l.head_mm[1] = 95;
  l.head_mm[2] = 2417;
  const uint8_t p1[5] = {1, 2, 3, 4, 5}, p2[5] = {250, 0, 7, 8, 9};
  set.Add(p1, l);
  l.frame = 42;
  set.Add(p2, l);
  ExtractStats st;
  st.frames = 10;
  st.patterns = 2;
  st.off_true_head = 1;
  std::vector<uint8_t> file = SerializePatternSet("key A", set, st);
  PatternSet back;
  ExtractStats st2;
  std::string err;
  ASSERT_TRUE(ParsePatternSet(file, "key A", &back, &st2, &err)) << err;
  EXPECT_EQ(back.bytes, set.bytes);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.labels[1].frame, 42);
  EXPECT_EQ(back.labels[0].angle_deg[1], -3.25);
  EXPECT_EQ(back.labels[0].lamp, 1);
  EXPECT_EQ(back.labels[0].time_us, 123456789);
  EXPECT_EQ(back.labels[1].head_mm[0], -812);
  EXPECT_EQ(back.labels[1].head_mm[1], 95);
  EXPECT_EQ(back.labels[1].head_mm[2], 2417);
  EXPECT_EQ(st2.off_true_head, 1);
  EXPECT_EQ(st2.frames, 10);
  EXPECT_FALSE(ParsePatternSet(file, "key B", &back, &st2, &err));
  file[file.size() / 2] ^= 1;
  EXPECT_FALSE(ParsePatternSet(file, "key A", &back, &st2, &err));
  file.resize(10);
  EXPECT_FALSE(ParsePatternSet(file, "key A", &back, &st2, &err));
}

TEST(Curve, CsvAndPng) {
  CurveSeries c{"pan", {}, 2};
  for (int e = 0; e < 5; ++e) c.epochs.push_back(EpochError{e, 0.01 / (e + 1), 0.02 / (e + 1), 20.0 / (e + 1), 25.0 - e});
  const std::string csv = CurveCsv({c});
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "angle,epoch,train_mse,cross_mse,train_mae_deg,cross_mae_deg,kept");
  EXPECT_NE(csv.find("pan,2,0.00333333,0.00666667,6.6667,23.0000,1"), std::string::npos) << csv;
  const std::vector<uint8_t> png = CurvePng({c, c}, "test");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(0, std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8));
}

TEST(PatternSet, MirrorReversesColumnsAndNegatesPanAndRoll) {
  PatternSet set;
  set.inputs = 1536;
  std::vector<uint8_t> p(1536);
  for (int i = 0; i < 1536; ++i) p[static_cast<size_t>(i)] = static_cast<uint8_t>((i * 7 + i / 768) & 255);
  PatternLabel l;
  l.angle_deg[0] = 30;
  l.angle_deg[1] = -12;
  l.angle_deg[2] = 5;
  l.person = 4;
  l.head_mm[0] = 400;
  l.head_mm[1] = -90;
  l.head_mm[2] = 1800;
  set.Add(p.data(), l);
  AddMirrored(&set);
  ASSERT_EQ(set.size(), 2u);
  const uint8_t* m = set.pattern(1);
  for (int half = 0; half < 2; ++half) {
    for (int r = 0; r < 32; ++r) {
      for (int c = 0; c < 24; ++c) {
        ASSERT_EQ(m[half * 768 + r * 24 + c], p[static_cast<size_t>(half * 768 + r * 24 + 23 - c)]);
      }
    }
  }
  EXPECT_EQ(set.labels[1].angle_deg[0], -30);
  EXPECT_EQ(set.labels[1].angle_deg[1], -12);
  EXPECT_EQ(set.labels[1].angle_deg[2], -5);
  EXPECT_EQ(set.labels[1].person, 4);
  EXPECT_EQ(set.labels[1].head_mm[0], -400);  // the mirrored head is on the other side
  EXPECT_EQ(set.labels[1].head_mm[1], -90);
  EXPECT_EQ(set.labels[1].head_mm[2], 1800);
  AddMirrored(&set);  // mirrored twice = the original
  EXPECT_EQ(0, std::memcmp(set.pattern(3), p.data(), 1536));
  const PatternSet gray = SliceInputs(set, 768, 768);
  EXPECT_EQ(gray.inputs, 768);
  EXPECT_EQ(0, std::memcmp(gray.pattern(0), p.data() + 768, 768));
}

// The labels relative to the line of sight: the engine's own LineOfSightOf
// added to pan and tilt; a mirrored head relative to its line of sight is the
// mirror image of the original's relative angles.
TEST(PatternSet, LineOfSightLabelsAddTheHeadsDirection) {
  PatternSet set;
  set.inputs = 768;
  std::vector<uint8_t> p(768, 9);
  PatternLabel l;
  l.angle_deg[0] = 10;
  l.angle_deg[1] = -5;
  l.angle_deg[2] = 3;
  l.head_mm[0] = 700;   // image right
  l.head_mm[1] = -300;  // above the axis
  l.head_mm[2] = 2000;
  set.Add(p.data(), l);
  AddMirrored(&set);
  ToLineOfSight(&set);
  const double pan = std::atan2(700.0, 2000.0) * 180 / 3.14159265358979323846;
  const double tilt = std::atan2(300.0, std::hypot(700.0, 2000.0)) * 180 / 3.14159265358979323846;
  EXPECT_NEAR(set.labels[0].angle_deg[0], 10 + pan, 0.003);
  EXPECT_NEAR(set.labels[0].angle_deg[1], -5 + tilt, 0.003);
  EXPECT_EQ(set.labels[0].angle_deg[2], 3);
  EXPECT_EQ(set.labels[1].angle_deg[0], -set.labels[0].angle_deg[0]);
  EXPECT_EQ(set.labels[1].angle_deg[1], set.labels[0].angle_deg[1]);
  EXPECT_EQ(set.labels[1].angle_deg[2], -3);
}

// Shift augmentation: four copies moved by 2 cells (left, right, up, down),
// zeros moved in, labels kept; checked cell by cell against the definition.
TEST(PatternSet, ShiftedCopiesMoveEachBlockAndFillWithZero) {
  PatternSet set;
  set.inputs = 1536;
  std::vector<uint8_t> p(1536);
  for (size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>(1 + (i * 7) % 250);
  PatternLabel l;
  l.angle_deg[0] = 30;
  l.person = 4;
  set.Add(p.data(), l);
  AddShifted(&set, 2);
  ASSERT_EQ(set.size(), 5u);
  const int dc[4] = {-2, 2, 0, 0}, dr[4] = {0, 0, -2, 2};
  for (int k = 0; k < 4; ++k) {
    const uint8_t* m = set.pattern(static_cast<size_t>(k + 1));
    for (int half = 0; half < 2; ++half) {
      for (int r = 0; r < 32; ++r) {
        for (int c = 0; c < 24; ++c) {
          const int sr = r - dr[k], sc = c - dc[k];
          const int want = sr < 0 || sr >= 32 || sc < 0 || sc >= 24 ? 0 : p[static_cast<size_t>(half * 768 + sr * 24 + sc)];
          ASSERT_EQ(m[half * 768 + r * 24 + c], want) << k << " " << r << " " << c;
        }
      }
    }
    EXPECT_EQ(set.labels[static_cast<size_t>(k + 1)].angle_deg[0], 30);
    EXPECT_EQ(set.labels[static_cast<size_t>(k + 1)].person, 4);
  }
  // Shift left by 2: column 0 holds the original column 2; the last two columns are empty.
  EXPECT_EQ(set.pattern(1)[0], p[2]);
  EXPECT_EQ(set.pattern(1)[23], 0);
  EXPECT_EQ(0, std::memcmp(set.pattern(0), p.data(), 1536));
}

// Stretch augmentation by 10 %: four copies (wider, narrower, taller,
// shorter) of the first pattern only; expected cells worked out by hand from
// the rule x' = 12 + (x - 12) * s on cell centres (24 columns, 32 rows).
TEST(PatternSet, StretchedCopiesResampleAboutTheCentre) {
  PatternSet set;
  set.inputs = 1536;
  std::vector<uint8_t> p(1536), q(1536, 9);
  for (size_t i = 0; i < p.size(); ++i) p[i] = static_cast<uint8_t>(1 + (i * 7) % 250);
  PatternLabel l;
  l.angle_deg[0] = -40;
  set.Add(p.data(), l);
  set.Add(q.data(), l);
  AddStretched(&set, 10, 1);
  ASSERT_EQ(set.size(), 6u);
  auto at = [&](size_t k, int half, int r, int c) { return set.pattern(k)[half * 768 + r * 24 + c]; };
  auto src = [&](int half, int r, int c) { return p[static_cast<size_t>(half * 768 + r * 24 + c)]; };
  for (int half = 0; half < 2; ++half) {
    // Wider: column 0 <- 1 ((0.5 - 12) / 1.1 + 12 = 1.55), 23 <- 22, 12 <- 12; rows kept.
    EXPECT_EQ(at(2, half, 5, 0), src(half, 5, 1));
    EXPECT_EQ(at(2, half, 5, 23), src(half, 5, 22));
    EXPECT_EQ(at(2, half, 31, 12), src(half, 31, 12));
    // Narrower: column 0 and 23 fall outside (-0.78, 24.78) and are empty; 1 <- 0, 22 <- 23.
    EXPECT_EQ(at(3, half, 7, 0), 0);
    EXPECT_EQ(at(3, half, 7, 23), 0);
    EXPECT_EQ(at(3, half, 7, 1), src(half, 7, 0));
    EXPECT_EQ(at(3, half, 7, 22), src(half, 7, 23));
    // Taller: row 0 <- 1 ((0.5 - 16) / 1.1 + 16 = 1.91), 31 <- 30; columns kept.
    EXPECT_EQ(at(4, half, 0, 3), src(half, 1, 3));
    EXPECT_EQ(at(4, half, 31, 3), src(half, 30, 3));
    // Shorter: rows 0, 1, 30 and 31 empty (-1.22, -0.11, 32.11, 33.22), row 3 <- 2 (2.11), 28 <- 29 (29.89).
    for (int r : {0, 1, 30, 31}) EXPECT_EQ(at(5, half, r, 3), 0) << r;
    EXPECT_EQ(at(5, half, 3, 3), src(half, 2, 3));
    EXPECT_EQ(at(5, half, 28, 3), src(half, 29, 3));
  }
  for (size_t k = 2; k < 6; ++k) EXPECT_EQ(set.labels[k].angle_deg[0], -40);
  EXPECT_EQ(0, std::memcmp(set.pattern(1), q.data(), 1536));  // the second pattern is not copied
  // 0 % copies the pattern unchanged.
  PatternSet same;
  same.inputs = 1536;
  same.Add(p.data(), l);
  AddStretched(&same, 0, 1);
  for (size_t k = 1; k < 5; ++k) EXPECT_EQ(0, std::memcmp(same.pattern(k), p.data(), 1536)) << k;
}

// Bins of |pan| with 6, 3 and 1 patterns (0-10, 30-40 and 80-90 degrees,
// either sign): at most 3 copies give 6, 6 and 3; each copy equals its
// original, pattern and label, and follows the originals.
TEST(PatternSet, PanBalancedRepeatsTheRarerPanRanges) {
  PatternSet set;
  set.inputs = 4;
  const double pans[] = {0, 5, -9.5, 2, -1, 8, 31, -35, 39, 85};
  for (int i = 0; i < 10; ++i) {
    PatternLabel l;
    l.angle_deg[0] = pans[i];
    l.frame = i;
    const uint8_t p[4] = {static_cast<uint8_t>(i), 1, 2, 3};
    set.Add(p, l);
  }
  AddPanBalanced(&set, 3);
  ASSERT_EQ(set.size(), 15u);  // 6 + 2 * 3 + 3 * 1
  int per_frame[10] = {};
  for (size_t i = 0; i < set.size(); ++i) {
    const int f = static_cast<int>(set.labels[i].frame);
    ++per_frame[f];
    EXPECT_EQ(set.pattern(i)[0], f);
    EXPECT_EQ(set.labels[i].angle_deg[0], pans[f]);
    if (i < 10) {
      EXPECT_EQ(f, static_cast<int>(i));
    }
  }
  for (int f = 0; f < 10; ++f) EXPECT_EQ(per_frame[f], f < 6 ? 1 : f < 9 ? 2 : 3) << f;
  PatternSet once = set;
  AddPanBalanced(&once, 1);  // 1 = no copies
  EXPECT_EQ(once.size(), set.size());
}

// The pattern cache keeps only gray+depth patterns and cuts the gray and
// depth variants out of them: the builder's own variants must be those halves.
TEST(PatternSet, GrayAndDepthVariantsAreTheHalvesOfGrayDepth) {
  pose::PatternBuilder b;
  ASSERT_EQ(b.Init(pose::PatternParams{}), Status::kOk);
  Pcg32 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<HeadSample> head;
    const int n = 200 + static_cast<int>(rng.NextBelow(1800));
    for (int i = 0; i < n; ++i) {
      HeadSample s;
      s.x_mm = -90 + static_cast<int32_t>(rng.NextBelow(180));
      s.y_mm = -120 + static_cast<int32_t>(rng.NextBelow(240));
      s.z_mm = 1500 + static_cast<int32_t>(rng.NextBelow(150));
      s.u = static_cast<int16_t>(300 + s.x_mm / 4);
      s.v = static_cast<int16_t>(200 + s.y_mm / 4);
      s.gray = static_cast<uint8_t>(rng.NextU32() >> 24);
      head.push_back(s);
    }
    std::vector<uint8_t> both(1536), gray(768), depth(768);
    ASSERT_EQ(b.Build(head, pose::PatternVariant::kGrayDepth, both), Status::kOk);
    ASSERT_EQ(b.Build(head, pose::PatternVariant::kGray, gray), Status::kOk);
    ASSERT_EQ(b.Build(head, pose::PatternVariant::kDepth, depth), Status::kOk);
    EXPECT_EQ(0, std::memcmp(both.data(), depth.data(), 768)) << "trial " << trial;
    EXPECT_EQ(0, std::memcmp(both.data() + 768, gray.data(), 768)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace hpe::train
