// The device libraries this build of the board program talks to, as reported
// by the libraries themselves at run time (not the headers it was built with).
#pragma once

namespace hpe::hal {

struct DeviceLibraries {
  char libusb[32];   // "1.0.26.11724"
  char libgpiod[32]; // "1.6.3"
};

DeviceLibraries QueryDeviceLibraries();

}  // namespace hpe::hal
