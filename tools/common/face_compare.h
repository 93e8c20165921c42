// Host helpers shared by the detection benchmark and the OpenCV agreement
// tests: intersection over union and one-to-one matching of face boxes.
#pragma once

#include <algorithm>
#include <vector>

namespace hpe::tools {

struct Box {
  int x = 0, y = 0, w = 0, h = 0;
};

inline double IoU(const Box& a, const Box& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.w, b.x + b.w), y1 = std::min(a.y + a.h, b.y + b.h);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const double inter = static_cast<double>(x1 - x0) * (y1 - y0);
  return inter / (static_cast<double>(a.w) * a.h + static_cast<double>(b.w) * b.h - inter);
}

struct MatchCount {
  int reference = 0;  // boxes of the reference (OpenCV)
  int test = 0;       // boxes of the engine
  int matched = 0;    // reference boxes matched by a distinct test box with IoU >= threshold
  int extra() const { return test - matched; }
};

// Greedy one-to-one matching, best IoU first.
inline MatchCount MatchBoxes(const std::vector<Box>& ref, const std::vector<Box>& test, double threshold = 0.5) {
  MatchCount m;
  m.reference = static_cast<int>(ref.size());
  m.test = static_cast<int>(test.size());
  struct Pair {
    double iou;
    size_t r, t;
  };
  std::vector<Pair> pairs;
  for (size_t r = 0; r < ref.size(); ++r)
    for (size_t t = 0; t < test.size(); ++t) {
      const double v = IoU(ref[r], test[t]);
      if (v >= threshold) pairs.push_back({v, r, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::vector<bool> ur(ref.size()), ut(test.size());
  for (const Pair& p : pairs) {
    if (ur[p.r] || ut[p.t]) continue;
    ur[p.r] = ut[p.t] = true;
    ++m.matched;
  }
  return m;
}

}  // namespace hpe::tools
