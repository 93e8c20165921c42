#include "tools/train/split.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/core/prng.h"

namespace hpe::train {

std::vector<size_t> Shuffled(size_t n, uint64_t seed) {
  std::vector<size_t> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = i;
  Pcg32 rng(seed, 0x7a11u);
  for (size_t i = n; i > 1; --i) {
    const size_t j = rng.NextBelow(static_cast<uint32_t>(i));
    std::swap(p[i - 1], p[j]);
  }
  return p;
}

namespace {

// Cross-evaluation persons from `rest` (already without the test persons).
void SplitRest(std::vector<int32_t> rest, uint64_t seed, Split* s) {
  const std::vector<size_t> order = Shuffled(rest.size(), seed ^ 0xc505u);
  const size_t n = rest.size();
  const size_t n_cross = n >= 2 ? std::max<size_t>(1, static_cast<size_t>(std::lround(0.1 * static_cast<double>(n)))) : 0;
  for (size_t i = 0; i < n; ++i) (i < n_cross ? s->cross_persons : s->train_persons).push_back(rest[order[i]]);
  std::sort(s->cross_persons.begin(), s->cross_persons.end());
  std::sort(s->train_persons.begin(), s->train_persons.end());
}

}  // namespace

bool MakeSplit(const std::vector<PatternLabel>& labels, SplitMode mode, const std::vector<int32_t>& test_keys,
               uint64_t seed, Split* out, std::string* error) {
  Split s;
  if (mode == SplitMode::kKnown) {
    const std::vector<size_t> order = Shuffled(labels.size(), seed);
    const size_t n = labels.size();
    const size_t n_train = static_cast<size_t>(std::lround(0.8 * static_cast<double>(n)));
    const size_t n_cross = static_cast<size_t>(std::lround(0.1 * static_cast<double>(n)));
    for (size_t i = 0; i < n; ++i) {
      (i < n_train ? s.train : i < n_train + n_cross ? s.cross : s.test).push_back(order[i]);
    }
    s.note = "known users: " + std::to_string(n) + " frames shuffled, 80/10/10 % train/cross/test";
  } else {
    std::set<int32_t> persons;
    for (const PatternLabel& l : labels) persons.insert(l.person_key);
    std::vector<int32_t> all(persons.begin(), persons.end());
    if (mode == SplitMode::kUnknown) {
      if (all.size() < 2) {
        if (error) *error = "--split unknown needs frames of at least two persons (found " +
                            std::to_string(all.size()) + ")";
        return false;
      }
      const std::vector<size_t> order = Shuffled(all.size(), seed);
      const size_t n_test =
          std::max<size_t>(1, static_cast<size_t>(std::lround(0.2 * static_cast<double>(all.size()))));
      std::vector<int32_t> rest;
      for (size_t i = 0; i < all.size(); ++i) (i < n_test ? s.test_persons : rest).push_back(all[order[i]]);
      std::sort(s.test_persons.begin(), s.test_persons.end());
      SplitRest(rest, seed, &s);
    } else {
      for (int32_t k : test_keys) {
        if (!persons.count(k)) {
          if (error) *error = "no frames of test person " + std::to_string(k);
          return false;
        }
      }
      std::set<int32_t> test(test_keys.begin(), test_keys.end());
      s.test_persons.assign(test.begin(), test.end());
      std::vector<int32_t> rest;
      for (int32_t k : all) {
        if (!test.count(k)) rest.push_back(k);
      }
      if (rest.empty()) {
        if (error) *error = "every person is a test person: nobody left to train on";
        return false;
      }
      SplitRest(rest, seed, &s);
    }
    const std::set<int32_t> tr(s.train_persons.begin(), s.train_persons.end());
    const std::set<int32_t> cr(s.cross_persons.begin(), s.cross_persons.end());
    std::vector<size_t> train_frames;
    for (size_t i = 0; i < labels.size(); ++i) {
      const int32_t k = labels[i].person_key;
      if (tr.count(k)) train_frames.push_back(i);
      else if (cr.count(k)) s.cross.push_back(i);
      else s.test.push_back(i);
    }
    if (s.cross_persons.empty()) {
      // One training person: its frames, shuffled, give 10 % to the cross-evaluation.
      const std::vector<size_t> order = Shuffled(train_frames.size(), seed ^ 0xc505u);
      const size_t n_cross = std::max<size_t>(1, train_frames.size() / 10);
      for (size_t i = 0; i < order.size(); ++i) (i < n_cross ? s.cross : s.train).push_back(train_frames[order[i]]);
      std::sort(s.cross.begin(), s.cross.end());
      std::sort(s.train.begin(), s.train.end());
    } else {
      s.train = std::move(train_frames);
    }
    // Runs of consecutive persons as "a-b", so that the note of hundreds of
    // persons fits the model blob's provenance.
    auto list = [](const std::vector<int32_t>& v) {
      std::string t;
      for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        if (!t.empty()) t += ' ';
        t += std::to_string(v[i]);
        if (j > i) {
          t += '-';
          t += std::to_string(v[j]);
        }
        i = j + 1;
      }
      return t;
    };
    s.note = std::string(mode == SplitMode::kUnknown ? "unknown users" : "named test persons") + ": persons train {" +
             list(s.train_persons) + "}, cross {" +
             (s.cross_persons.empty() ? std::string("10 % of the training frames: too few persons") : list(s.cross_persons)) +
             "}, test {" + list(s.test_persons) + "}";
  }
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.cross.begin(), s.cross.end());
  std::sort(s.test.begin(), s.test.end());
  if (s.train.empty() || s.cross.empty() || s.test.empty()) {
    if (error) *error = "too few frames for the split (train " + std::to_string(s.train.size()) + ", cross " +
                        std::to_string(s.cross.size()) + ", test " + std::to_string(s.test.size()) + ")";
    return false;
  }
  *out = std::move(s);
  return true;
}

}  // namespace hpe::train
