#include "hal/gpio/gpio.h"

namespace hpe::hal {

const char* GpioStatusName(GpioStatus s) {
  switch (s) {
    case GpioStatus::kOk: return "ok";
    case GpioStatus::kInvalidArgument: return "invalid_argument";
    case GpioStatus::kNoChip: return "no_chip";
    case GpioStatus::kNoLine: return "no_line";
    case GpioStatus::kBusy: return "busy";
    case GpioStatus::kIoError: return "io_error";
    case GpioStatus::kNotOpen: return "not_open";
  }
  return "unknown";
}

GpioStatus FakeGpioOutputs::Open(const GpioConfig& cfg) {
  if (cfg.looking_line >= 0 && cfg.looking_line == cfg.led_line) return GpioStatus::kInvalidArgument;
  used_[0] = cfg.looking_line >= 0;
  used_[1] = cfg.led_line >= 0;
  open_ = true;
  return GpioStatus::kOk;
}

GpioStatus FakeGpioOutputs::Set(OutputLine line, bool on) {
  if (!open_) return GpioStatus::kNotOpen;
  const int i = static_cast<int>(line);
  if (!used_[i]) return GpioStatus::kOk;
  values_[i] = on;
  ++writes_[i];
  return GpioStatus::kOk;
}

GpioStatus IndicatorDriver::Update(const IndicatorInput& in) {
  const IndicatorOutput o = ind_.Update(in);
  GpioStatus s = GpioStatus::kOk;
  if (first_ || o.looking_line != last_.looking_line) {
    const GpioStatus r = out_->Set(OutputLine::kLooking, o.looking_line);
    if (r != GpioStatus::kOk) s = r;
  }
  if (first_ || o.led != last_.led) {
    const GpioStatus r = out_->Set(OutputLine::kLed, o.led);
    if (r != GpioStatus::kOk) s = r;
  }
  first_ = false;
  last_ = o;
  return s;
}

}  // namespace hpe::hal
