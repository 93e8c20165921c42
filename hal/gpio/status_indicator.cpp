#include "hal/gpio/status_indicator.h"

namespace hpe::hal {

IndicatorOutput StatusIndicator::Update(const IndicatorInput& in) {
  if (!have_change_ || in.looking != raw_) {
    raw_ = in.looking;
    raw_since_us_ = in.time_us;
    have_change_ = true;
  }
  const int64_t held = in.time_us - raw_since_us_;
  if (raw_ && !line_ && held >= p_.on_delay_us) line_ = true;
  if (!raw_ && line_ && held >= p_.off_delay_us) line_ = false;

  if (in.track == TrackStatus::kSearching && last_track_ != TrackStatus::kSearching) searching_since_us_ = in.time_us;
  last_track_ = in.track;
  IndicatorOutput out;
  out.looking_line = line_;
  switch (in.track) {
    case TrackStatus::kNoPerson: out.led = false; break;
    case TrackStatus::kTracking: out.led = true; break;
    case TrackStatus::kSearching: {
      int64_t t = (in.time_us - searching_since_us_) % p_.blink_period_us;
      if (t < 0) t += p_.blink_period_us;
      out.led = t < p_.blink_period_us / 2;
      break;
    }
  }
  return out;
}

}  // namespace hpe::hal
