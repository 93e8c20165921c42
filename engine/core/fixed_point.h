// Fixed-point numbers with an explicit Q format.
//
// Fixed<F, S> stores real value v as the integer raw = v * 2^F in storage type
// S (int16_t, int32_t or int64_t). Names follow the ARM convention Qm.n where m
// counts the sign bit: Q1.15 = Fixed<15, int16_t> holds [-1, 1 - 2^-15].
//
// Every operation saturates to [Min(), Max()] and rounds with the engine's one
// rule (core/rounding.h: nearest, ties away from zero). Nothing here uses
// floating point; constants are written as FromRatio(num, den) or FromRaw().
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "engine/core/rounding.h"

namespace hpe {

template <int F, typename S>
class Fixed {
  static_assert(std::is_same_v<S, int16_t> || std::is_same_v<S, int32_t> ||
                    std::is_same_v<S, int64_t>,
                "storage must be int16_t, int32_t or int64_t");
  static_assert(F >= 0 && F <= std::numeric_limits<S>::digits, "fraction bits must fit the storage");

 public:
  using Storage = S;
  static constexpr int kFracBits = F;
  static constexpr int kIntBits = std::numeric_limits<S>::digits - F;  // excluding the sign bit

  constexpr Fixed() = default;

  static constexpr Fixed FromRaw(S raw) { return Fixed(raw); }
  static constexpr Fixed Max() { return Fixed(std::numeric_limits<S>::max()); }
  static constexpr Fixed Min() { return Fixed(std::numeric_limits<S>::min()); }
  static constexpr Fixed Epsilon() { return Fixed(S{1}); }

  // n, saturated when n is outside the range.
  static constexpr Fixed FromInt(int64_t n) {
    if (n > (Max().raw_ >> F)) return Max();
    if (n < (Min().raw_ >> F)) return Min();
    return Fixed(static_cast<S>(n * (int64_t{1} << F)));
  }

  // num / den rounded to the nearest step (ties away from zero), saturated.
  // |num| must be below 2^(63 - F); den != 0 (0 saturates by sign).
  static constexpr Fixed FromRatio(int64_t num, int64_t den) {
    return Fixed(SaturateCast<S>(RoundedDiv(SatMulPow2(num, F), den)));
  }

  constexpr S raw() const { return raw_; }

  // Integer part, rounded by the engine's rule / floored.
  constexpr int64_t RoundToInt() const { return RoundingShiftRight(raw_, F); }
  constexpr int64_t FloorToInt() const { return static_cast<int64_t>(raw_) >> F; }

  // To another Q format: rounded when fraction bits drop, saturated always.
  template <typename To>
  constexpr To As() const {
    constexpr int kTo = To::kFracBits;
    using ToS = typename To::Storage;
    if constexpr (kTo >= F) {
      return To::FromRaw(SaturateCast<ToS>(SatMulPow2(raw_, kTo - F)));
    } else {
      return To::FromRaw(SaturateCast<ToS>(RoundingShiftRight(raw_, F - kTo)));
    }
  }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return Fixed(SatAddS(a.raw_, b.raw_)); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return Fixed(SatSubS(a.raw_, b.raw_)); }
  friend constexpr Fixed operator-(Fixed a) { return Fixed(SatSubS(S{0}, a.raw_)); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    if constexpr (std::is_same_v<S, int64_t>) {
      return Fixed(MulShiftRound64(a.raw_, b.raw_, F));
    } else {
      const int64_t p = static_cast<int64_t>(a.raw_) * b.raw_;
      return Fixed(SaturateCast<S>(RoundingShiftRight(p, F)));
    }
  }
  // a / b rounded, saturated; b == 0 saturates toward the sign of a.
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    static_assert(!std::is_same_v<S, int64_t> || F <= 30, "int64 division supports F <= 30");
    return Fixed(SaturateCast<S>(RoundedDiv(SatMulPow2(a.raw_, F), b.raw_)));
  }
  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr auto operator<=>(Fixed a, Fixed b) { return a.raw_ <=> b.raw_; }

 private:
  constexpr explicit Fixed(S raw) : raw_(raw) {}

  static constexpr int64_t SatMulPow2(int64_t v, int k) {
    if (k <= 0) return v;
    if (v > (INT64_MAX >> k)) return INT64_MAX;
    if (v < (INT64_MIN >> k)) return INT64_MIN;
    return v * (int64_t{1} << k);
  }
  static constexpr S SatAddS(S a, S b) {
    if constexpr (std::is_same_v<S, int64_t>) return SatAdd64(a, b);
    else return SaturateCast<S>(static_cast<int64_t>(a) + b);
  }
  static constexpr S SatSubS(S a, S b) {
    if constexpr (std::is_same_v<S, int64_t>) return SatSub64(a, b);
    else return SaturateCast<S>(static_cast<int64_t>(a) - b);
  }

  S raw_ = 0;
};

// Product of two different formats, delivered in a third: (a * b) rounded to
// R's fraction bits and saturated.
template <typename R, typename A, typename B>
constexpr R MulAs(A a, B b) {
  constexpr int kShift = A::kFracBits + B::kFracBits - R::kFracBits;
  static_assert(kShift >= 0, "result has more fraction bits than the product");
  const int64_t p = MulShiftRound64(a.raw(), b.raw(), kShift);
  return R::FromRaw(SaturateCast<typename R::Storage>(p));
}

using Q1_15 = Fixed<15, int16_t>;   // [-1, 1)          step 2^-15
using Q8_8 = Fixed<8, int16_t>;     // [-128, 128)      step 1/256
using Q1_31 = Fixed<31, int32_t>;   // [-1, 1)          step 2^-31
using Q16_16 = Fixed<16, int32_t>;  // [-32768, 32768)  step 2^-16
using Q32_32 = Fixed<32, int64_t>;  // [-2^31, 2^31)    step 2^-32

// Angles everywhere in the engine, the tools and the datasets' integer forms:
// degrees in Q8.8 (step 1/256 deg, range [-128, 128) deg). Convention (the one
// of README "Angle convention", the same as AFLW's yaw/pitch): pan = 0, tilt = 0
// is a face looking straight into the camera; pan > 0 = the face turned toward
// image right (+x, the person's own left); tilt > 0 = looking up (-y);
// roll > 0 = the top of the head tilted toward image right (clockwise as seen).
using AngleQ8 = Q8_8;

}  // namespace hpe
