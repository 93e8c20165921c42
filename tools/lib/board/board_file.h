// A board file: where the robot's devices are, so `hpe run --board FILE`
// needs no device options. Text, one `key = value` per line, `#` comments,
// blank lines ignored; every key optional, each at most once:
//
//   source        = usb | usb:VID:PID        the camera (hpe run --source)
//   usb_swap      = 0 | 1                     --usb-swap
//   usb_bayer     = 0 | 1                     --usb-bayer
//   usb_device    = /dev/bus/usb/BBB/DDD      --usb-device
//   gpio_chip     = gpiochip0 | /dev/gpiochipN --gpio-chip
//   looking_line  = 0..4095                   --looking-line
//   led_line      = 0..4095                   --led-line
//   active_low    = 0 | 1                     --gpio-active-low
//
// Options given on the command line win over the file.
#pragma once

#include <optional>
#include <string>

namespace hpe::tools {

struct BoardFile {
  std::optional<std::string> source, usb_device, gpio_chip;
  std::optional<bool> usb_swap, usb_bayer, active_low;
  std::optional<int> looking_line, led_line;
};

// Parses the text; false with "line N: ..." (unknown key, repeated key, bad
// value, a line without '=') in *error. `name` prefixes the message.
bool ParseBoardFile(const std::string& text, const std::string& name, BoardFile* out, std::string* error);

}  // namespace hpe::tools
