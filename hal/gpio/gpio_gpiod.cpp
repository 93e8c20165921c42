// GpiodOutputs over libgpiod. v1 (Debian 12: 1.6.3) unless HPE_GPIOD_V2 is 1;
// only the v1 header defines GPIOD_API, so a v2 header selects v2 by itself.
#include <gpiod.h>

#include <cerrno>
#include <cstdio>

#include "hal/gpio/gpio.h"

#if !defined(HPE_GPIOD_V2)
#if defined(GPIOD_API)
#define HPE_GPIOD_V2 0
#else
#define HPE_GPIOD_V2 1
#endif
#endif

namespace hpe::hal {

namespace {
GpioStatus FromErrno(int e, GpioStatus fallback) {
  if (e == EBUSY) return GpioStatus::kBusy;
  if (e == EINVAL) return GpioStatus::kNoLine;
  return fallback;
}
}  // namespace

GpioStatus GpiodOutputs::Open(const GpioConfig& cfg) {
  Close();
  if (cfg.chip == nullptr || (cfg.looking_line >= 0 && cfg.looking_line == cfg.led_line) ||
      cfg.looking_line < -1 || cfg.led_line < -1)
    return GpioStatus::kInvalidArgument;
  const int32_t want[2] = {cfg.looking_line, cfg.led_line};
#if HPE_GPIOD_V2 == 0
  gpiod_chip* chip = cfg.chip[0] == '/' ? gpiod_chip_open(cfg.chip) : gpiod_chip_open_lookup(cfg.chip);
  if (chip == nullptr) return GpioStatus::kNoChip;
  chip_ = chip;
  for (int i = 0; i < 2; ++i) {
    if (want[i] < 0) continue;
    if (static_cast<unsigned>(want[i]) >= gpiod_chip_num_lines(chip)) {
      Close();
      return GpioStatus::kNoLine;
    }
    gpiod_line* line = gpiod_chip_get_line(chip, static_cast<unsigned>(want[i]));
    if (line == nullptr) {
      const int e = errno;
      Close();
      return FromErrno(e, GpioStatus::kNoLine);
    }
    gpiod_line_request_config rc{};
    rc.consumer = cfg.consumer;
    rc.request_type = GPIOD_LINE_REQUEST_DIRECTION_OUTPUT;
    rc.flags = cfg.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (gpiod_line_request(line, &rc, 0) != 0) {
      const int e = errno;
      Close();
      return FromErrno(e, GpioStatus::kIoError);
    }
    lines_[i] = line;
    offsets_[i] = static_cast<uint32_t>(want[i]);
  }
  return GpioStatus::kOk;
#else
  // v2 opens paths only: a name ("gpiochip0") is the node of that name in /dev.
  char path[64];
  if (cfg.chip[0] != '/') {
    const int n = std::snprintf(path, sizeof path, "/dev/%s", cfg.chip);
    if (n <= 0 || static_cast<size_t>(n) >= sizeof path) return GpioStatus::kInvalidArgument;
  }
  gpiod_chip* chip = gpiod_chip_open(cfg.chip[0] == '/' ? cfg.chip : path);
  if (chip == nullptr) return GpioStatus::kNoChip;
  chip_ = chip;
  for (int i = 0; i < 2; ++i) {
    if (want[i] < 0) continue;
    const unsigned off = static_cast<unsigned>(want[i]);
    gpiod_line_settings* ls = gpiod_line_settings_new();
    gpiod_line_config* lc = gpiod_line_config_new();
    gpiod_request_config* rc = gpiod_request_config_new();
    gpiod_line_request* req = nullptr;
    if (ls != nullptr && lc != nullptr && rc != nullptr) {
      gpiod_line_settings_set_direction(ls, GPIOD_LINE_DIRECTION_OUTPUT);
      gpiod_line_settings_set_active_low(ls, cfg.active_low);
      gpiod_line_settings_set_output_value(ls, GPIOD_LINE_VALUE_INACTIVE);
      gpiod_request_config_set_consumer(rc, cfg.consumer);
      if (gpiod_line_config_add_line_settings(lc, &off, 1, ls) == 0) req = gpiod_chip_request_lines(chip, rc, lc);
    }
    const int e = errno;
    gpiod_line_settings_free(ls);
    gpiod_line_config_free(lc);
    gpiod_request_config_free(rc);
    if (req == nullptr) {
      Close();
      return FromErrno(e, GpioStatus::kNoLine);
    }
    lines_[i] = req;
    offsets_[i] = off;
  }
  return GpioStatus::kOk;
#endif
}

GpioStatus GpiodOutputs::Set(OutputLine line, bool on) {
  if (chip_ == nullptr) return GpioStatus::kNotOpen;
  const int i = static_cast<int>(line);
  if (lines_[i] == nullptr) return GpioStatus::kOk;
#if HPE_GPIOD_V2 == 0
  return gpiod_line_set_value(static_cast<gpiod_line*>(lines_[i]), on ? 1 : 0) == 0 ? GpioStatus::kOk
                                                                                    : GpioStatus::kIoError;
#else
  return gpiod_line_request_set_value(static_cast<gpiod_line_request*>(lines_[i]), offsets_[i],
                                      on ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) == 0
             ? GpioStatus::kOk
             : GpioStatus::kIoError;
#endif
}

void GpiodOutputs::Close() {
  for (void*& l : lines_) {
    if (l == nullptr) continue;
#if HPE_GPIOD_V2 == 0
    gpiod_line_release(static_cast<gpiod_line*>(l));
#else
    gpiod_line_request_release(static_cast<gpiod_line_request*>(l));
#endif
    l = nullptr;
  }
  if (chip_ != nullptr) gpiod_chip_close(static_cast<gpiod_chip*>(chip_));
  chip_ = nullptr;
}

}  // namespace hpe::hal
