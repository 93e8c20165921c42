// Integer trigonometry in degrees (the looking-at-robot decision,
// engine/filter/looking.h, uses it): sine and
// cosine of a Q24.8 angle in Q2.30, and atan2 of two integers in Q16.16
// degrees. Small tables built at compile time by exact integer series (no
// floating point anywhere, not even in constexpr), then linear
// interpolation, so every architecture gives the same bits.
//
// Accuracy (checked against std::sin / std::atan2 in tests/filter):
//   SinDegQ30, CosDegQ30: table every 1/2 degree, |error| <= 1.2e-5 (about
//                         0.0007 degrees of direction);
//   Atan2DegQ16:          table every 1/128 of tan in [0, 1], |error| <=
//                         0.0004 degrees.
// Symmetry: SinDegQ30(-a) == -SinDegQ30(a), CosDegQ30(-a) == CosDegQ30(a),
// Atan2DegQ16(-y, x) == -Atan2DegQ16(y, x) exactly.
#pragma once

#include <cstdint>

#include "engine/core/int_math.h"
#include "engine/core/rounding.h"

namespace hpe {

// pi in Q2.61 (a fact, rounded to nearest).
inline constexpr int64_t kPiQ61 = 0x6487ED5110B4611A;

namespace detail {

// floor(num * 2^bits / den) for 0 <= num, 0 < den < 2^62, by long division.
constexpr uint64_t DivFloorBits(uint64_t num, uint64_t den, int bits) {
  uint64_t q = num / den;
  uint64_t rem = num % den;
  for (int i = 0; i < bits; ++i) {
    rem <<= 1;
    q <<= 1;
    if (rem >= den) {
      rem -= den;
      q |= 1u;
    }
  }
  return q;
}

// sin(k / 2 degrees) in Q2.30 for k = 0..180 (0 .. 90 degrees), by the Taylor
// series in Q2.61.
struct SinTable {
  int32_t v[181];
  constexpr SinTable() : v{} {
    const int64_t rad_per_half_deg = RoundedDiv(kPiQ61, 360);  // Q61
    for (int k = 0; k <= 180; ++k) {
      const int64_t x = rad_per_half_deg * k;                  // <= pi/2 in Q61
      const int64_t x2 = MulShiftRound64(x, x, 61);
      int64_t term = x, sum = x;
      for (int n = 1; n < 40 && term != 0; ++n) {
        term = -RoundedDiv(MulShiftRound64(term, x2, 61), int64_t{2 * n} * (2 * n + 1));
        sum += term;
      }
      v[k] = static_cast<int32_t>(RoundingShiftRight(sum, 31));
    }
  }
};
inline constexpr SinTable kSinHalfDeg{};

// atan(j / 128) in degrees Q16.16 for j = 0..128, by one half-angle
// reduction atan(r) = 2 atan(r / (1 + sqrt(1 + r^2))) and the alternating
// series in Q2.61.
struct AtanTable {
  int32_t v[129];
  constexpr AtanTable() : v{} {
    const int64_t pi_q36 = RoundingShiftRight(kPiQ61, 25);
    for (int j = 0; j <= 128; ++j) {
      const uint64_t r_q30 = static_cast<uint64_t>(j) << 23;        // j / 128 in Q30
      const uint64_t s_q30 = Isqrt64((uint64_t{1} << 60) + r_q30 * r_q30);  // sqrt(1 + r^2)
      const uint64_t y = DivFloorBits(r_q30, (uint64_t{1} << 30) + s_q30, 61);  // Q61, <= 0.415
      const int64_t yq = static_cast<int64_t>(y);
      const int64_t y2 = MulShiftRound64(yq, yq, 61);
      int64_t p = yq, sum = 0;
      for (int n = 0; n < 60 && p != 0; ++n) {
        const int64_t t = RoundedDiv(p, 2 * n + 1);
        sum += (n & 1) ? -t : t;
        p = MulShiftRound64(p, y2, 61);
      }
      const int64_t rad_q36 = RoundingShiftRight(2 * sum, 25);
      v[j] = static_cast<int32_t>(RoundedDiv(rad_q36 * 180 * 65536, pi_q36));
    }
  }
};
inline constexpr AtanTable kAtan{};

}  // namespace detail

// sin(deg_q8 / 256 degrees) in Q2.30 (1.0 = 2^30), any int32 angle (reduced
// modulo 360 degrees).
constexpr int32_t SinDegQ30(int32_t deg_q8) {
  constexpr int32_t k180 = 180 * 256, k90 = 90 * 256;
  int32_t a = deg_q8 % (2 * k180);  // (-360, 360)
  if (a < 0) a += 2 * k180;         // [0, 360)
  bool neg = false;
  if (a >= k180) {
    neg = true;
    a -= k180;
  }
  if (a > k90) a = k180 - a;  // [0, 90]
  const int32_t k = a >> 7;   // half degrees
  const int32_t f = a & 127;
  int32_t s = detail::kSinHalfDeg.v[k];
  if (f != 0) {
    const int64_t d = static_cast<int64_t>(detail::kSinHalfDeg.v[k + 1]) - s;
    s += static_cast<int32_t>(RoundingShiftRight(d * f, 7));
  }
  return neg ? -s : s;
}

constexpr int32_t CosDegQ30(int32_t deg_q8) {
  // cos(a) = sin(90 - |a|): |a| keeps the result even in a bit for bit.
  const int64_t m = deg_q8 < 0 ? -static_cast<int64_t>(deg_q8) : deg_q8;
  const int64_t reduced = m % (360 * 256);
  return SinDegQ30(static_cast<int32_t>(90 * 256 - reduced));
}

// atan2(y, x) in degrees Q16.16, in [-180, 180] (atan2(0, 0) = 0; y == 0 with
// x < 0 gives +180). |x|, |y| < 2^62.
constexpr int32_t Atan2DegQ16(int64_t y, int64_t x) {
  const uint64_t ay = y < 0 ? 0u - static_cast<uint64_t>(y) : static_cast<uint64_t>(y);
  const uint64_t ax = x < 0 ? 0u - static_cast<uint64_t>(x) : static_cast<uint64_t>(x);
  if (ax == 0 && ay == 0) return 0;
  const bool swap = ay > ax;
  const uint64_t num = swap ? ax : ay;
  const uint64_t den = swap ? ay : ax;
  // t = num / den in Q25 (0..1), rounded half up from one extra bit.
  const uint64_t t = (detail::DivFloorBits(num, den, 26) + 1u) >> 1;
  const uint32_t idx = static_cast<uint32_t>(t >> 18);  // 1/128 steps
  const int64_t frac = static_cast<int64_t>(t & ((uint64_t{1} << 18) - 1u));
  int64_t a = detail::kAtan.v[idx];
  if (frac != 0) a += RoundingShiftRight((detail::kAtan.v[idx + 1] - a) * frac, 18);
  constexpr int64_t k90 = int64_t{90} << 16, k180 = int64_t{180} << 16;
  if (swap) a = k90 - a;
  if (x < 0) a = k180 - a;
  return static_cast<int32_t>(y < 0 ? -a : a);
}

}  // namespace hpe
