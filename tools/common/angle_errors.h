// Angle errors (degrees) summed for the pose figures `hpe train` and `hpe
// eval` report: mean |error| and direction recognition within 10 and 20
// degrees (thesis 3.1). The sums and counts only; each caller scales them.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace hpe::tools {

struct AngleErrorSums {
  size_t n = 0;            // errors counted
  double abs_sum = 0;      // sum of |error|
  size_t within10 = 0;     // |error| <= 10
  size_t within20 = 0;     // |error| <= 20
};

inline AngleErrorSums SumAngleErrors(const std::vector<double>& errors) {
  AngleErrorSums s;
  for (double e : errors) {
    const double a = std::fabs(e);
    s.abs_sum += a;
    s.within10 += a <= 10.0;
    s.within20 += a <= 20.0;
  }
  s.n = errors.size();
  return s;
}

}  // namespace hpe::tools
