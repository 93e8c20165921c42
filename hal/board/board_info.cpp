#include "hal/board/board_info.h"

#include <gpiod.h>
#include <libusb.h>

#include <cstdio>

namespace hpe::hal {

DeviceLibraries QueryDeviceLibraries() {
  DeviceLibraries d{};
  const libusb_version* v = libusb_get_version();
  std::snprintf(d.libusb, sizeof d.libusb, "%u.%u.%u.%u", v->major, v->minor, v->micro, v->nano);
  std::snprintf(d.libgpiod, sizeof d.libgpiod, "%s", gpiod_version_string());
  return d;
}

}  // namespace hpe::hal
