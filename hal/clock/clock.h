// Monotonic time source for frame timestamps and per-stage timing.
// Units: microseconds since an arbitrary origin, never decreasing.
#pragma once

#include <cstdint>

namespace hpe::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t NowMicros() = 0;
};

// CLOCK_MONOTONIC.
class ClockPosix final : public Clock {
 public:
  int64_t NowMicros() override;
};

// Manual time for tests and replay: starts at `start_us`, moves only by Advance().
class ClockFake final : public Clock {
 public:
  explicit ClockFake(int64_t start_us = 0) : now_us_(start_us) {}
  int64_t NowMicros() override { return now_us_; }
  void Advance(int64_t us) { now_us_ += us > 0 ? us : 0; }

 private:
  int64_t now_us_;
};

}  // namespace hpe::hal
