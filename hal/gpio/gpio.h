// The robot's GPIO outputs: the looking-at-robot line and the status LED.
//
// GpioOutputs: Open requests both lines once (at start-up: libgpiod allocates
// there); Set only writes a value (one ioctl), never requests or allocates.
// Backends: GpiodOutputs (libgpiod; v1 API of Debian 12's 1.6 by default, v2
// when built with HPE_GPIOD_V2=1 or when the v1 header is absent) and
// FakeGpioOutputs (records every write, for tests and boards without GPIO).
// IndicatorDriver ties a StatusIndicator to outputs and writes a line only
// when its value changes.
#pragma once

#include <cstdint>

#include "hal/gpio/status_indicator.h"

namespace hpe::hal {

enum class GpioStatus : uint8_t {
  kOk = 0,
  kInvalidArgument,  // bad chip path or line offset (negative, both lines equal)
  kNoChip,           // the chip cannot be opened (missing, not a gpiochip, permissions)
  kNoLine,           // the chip has no such line
  kBusy,             // the line is requested by another consumer
  kIoError,          // a value write failed
  kNotOpen,
};
const char* GpioStatusName(GpioStatus s);

enum class OutputLine : uint8_t { kLooking = 0, kLed = 1 };

struct GpioConfig {
  const char* chip = "/dev/gpiochip0";  // path, or a name such as "gpiochip0"
  int32_t looking_line = -1;            // offsets on that chip; -1: not used
  int32_t led_line = -1;
  bool active_low = false;
  const char* consumer = "hpe";
};

class GpioOutputs {
 public:
  virtual ~GpioOutputs() = default;
  virtual GpioStatus Open(const GpioConfig& cfg) = 0;
  virtual GpioStatus Set(OutputLine line, bool on) = 0;  // unused line: kOk, nothing written
  virtual void Close() = 0;
};

class FakeGpioOutputs final : public GpioOutputs {
 public:
  GpioStatus Open(const GpioConfig& cfg) override;
  GpioStatus Set(OutputLine line, bool on) override;
  void Close() override { open_ = false; }
  bool value(OutputLine l) const { return values_[static_cast<int>(l)]; }
  int64_t writes(OutputLine l) const { return writes_[static_cast<int>(l)]; }

 private:
  bool open_ = false;
  bool used_[2] = {};
  bool values_[2] = {};
  int64_t writes_[2] = {};
};

// libgpiod. Objects are opaque here so this header does not need gpiod.h.
class GpiodOutputs final : public GpioOutputs {
 public:
  ~GpiodOutputs() override { Close(); }
  GpioStatus Open(const GpioConfig& cfg) override;
  GpioStatus Set(OutputLine line, bool on) override;
  void Close() override;

 private:
  void* chip_ = nullptr;
  void* lines_[2] = {};     // v1: gpiod_line*; v2: gpiod_line_request*
  uint32_t offsets_[2] = {};
};

class IndicatorDriver {
 public:
  IndicatorDriver(GpioOutputs* out, const IndicatorParams& p) : out_(out), ind_(p) {}
  // Computes the outputs and writes the lines that changed (both on the first call).
  GpioStatus Update(const IndicatorInput& in);
  IndicatorOutput last() const { return last_; }

 private:
  GpioOutputs* out_;
  StatusIndicator ind_;
  IndicatorOutput last_;
  bool first_ = true;
};

}  // namespace hpe::hal
