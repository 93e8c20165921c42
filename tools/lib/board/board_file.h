// A board's configuration file (/etc/hpe/hpe.conf in the package): where
// the robot's devices and files are, so `hpe run --config FILE` (or
// --board FILE) needs no other option. Text, one `key = value` per line, `#`
// comments, blank lines ignored; every key optional, each at most once:
//
//   source          = usb | usb:VID:PID        the camera (hpe run --source)
//   usb_swap        = 0 | 1                     --usb-swap
//   usb_bayer       = 0 | 1                     --usb-bayer
//   usb_device      = /dev/bus/usb/BBB/DDD      --usb-device
//   usb_size        = WxH                       --usb-size
//   grab_timeout_ms = 10..60000                 --grab-timeout-ms
//   gpio_chip       = gpiochip0 | /dev/gpiochipN --gpio-chip
//   looking_line    = 0..4095                   --looking-line
//   led_line        = 0..4095                   --led-line
//   active_low      = 0 | 1                     --gpio-active-low
//   calib           = FILE                      --calib
//   model           = FILE                      --model
//   cascade         = FILE                      --cascade
//   state_dir       = DIR                       --state-dir (hpe install's slots)
//   near_mm         = 100..20000                --near-mm
//   far_mm          = 200..20000                --far-mm
//   min_neighbors   = 1..100                    --min-neighbors
//   status_every    = 0..3600                   --status-every (seconds)
//
// Options given on the command line win over the file.
#pragma once

#include <optional>
#include <string>

namespace hpe::tools {

struct BoardFile {
  std::optional<std::string> source, usb_device, usb_size, gpio_chip, calib, model, cascade, state_dir;
  std::optional<bool> usb_swap, usb_bayer, active_low;
  std::optional<int> looking_line, led_line, grab_timeout_ms, near_mm, far_mm, min_neighbors, status_every;
};

// Parses the text; false with "line N: ..." (unknown key, repeated key, bad
// value, a value out of its range, a line without '=') in *error. `name`
// prefixes the message.
bool ParseBoardFile(const std::string& text, const std::string& name, BoardFile* out, std::string* error);

}  // namespace hpe::tools
