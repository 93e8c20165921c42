#include <time.h>

#include "hal/clock/clock.h"

namespace hpe::hal {

int64_t ClockPosix::NowMicros() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

}  // namespace hpe::hal
