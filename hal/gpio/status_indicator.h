// What the robot's two GPIO outputs show, from a small state input. Pure
// logic (no OS), called once per frame.
//
//   looking-at-robot line: follows `looking` with hysteresis in time: on once
//     looking has held for on_delay_us, off once it has been false for
//     off_delay_us (a single noisy frame flips nothing).
//   status LED: no person: off; searching: slow blink (on for the first half of
//     every blink_period_us, from the moment searching began); tracking: on.
// Until the pose stage lands the caller may pass `looking = tracking`.
#pragma once

#include <cstdint>

namespace hpe::hal {

enum class TrackStatus : uint8_t { kNoPerson = 0, kSearching = 1, kTracking = 2 };

struct IndicatorInput {
  bool looking = false;
  TrackStatus track = TrackStatus::kNoPerson;
  int64_t time_us = 0;  // monotonic
};

struct IndicatorOutput {
  bool looking_line = false;
  bool led = false;
  friend bool operator==(const IndicatorOutput&, const IndicatorOutput&) = default;
};

struct IndicatorParams {
  int64_t on_delay_us = 200000;
  int64_t off_delay_us = 500000;
  int64_t blink_period_us = 1000000;  // 1 Hz slow blink
};

class StatusIndicator {
 public:
  explicit StatusIndicator(const IndicatorParams& p = {}) : p_(p) {}
  // Validated once: delays >= 0, period >= 2 us.
  bool ParamsValid() const { return p_.on_delay_us >= 0 && p_.off_delay_us >= 0 && p_.blink_period_us >= 2; }
  IndicatorOutput Update(const IndicatorInput& in);

 private:
  IndicatorParams p_;
  bool line_ = false;
  bool have_change_ = false;
  bool raw_ = false;
  int64_t raw_since_us_ = 0;
  TrackStatus last_track_ = TrackStatus::kNoPerson;
  int64_t searching_since_us_ = 0;
};

}  // namespace hpe::hal
